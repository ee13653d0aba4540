# lib/muscle: the EHTM as pure functions, no Simbody.
add_library(ehtm_muscle
  muscle/activation_dynamics.cpp
  muscle/contraction_dynamics.cpp
  muscle/initial_equilibrium.cpp
  muscle/muscle_file.cpp
  muscle/muscle_model.cpp
  muscle/muscle_parameters.cpp
)
target_include_directories(ehtm_muscle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_muscle
  PUBLIC nlohmann_json::nlohmann_json Boost::headers
  PRIVATE ehtm_warnings)
