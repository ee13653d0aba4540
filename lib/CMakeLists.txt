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

# lib/common: small shared utilities (no Simbody).
add_library(ehtm_common common/piecewise_linear.cpp)
target_include_directories(ehtm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_common PRIVATE ehtm_warnings)
target_link_libraries(ehtm_muscle PUBLIC ehtm_common)

# lib/sim: the thin Simbody layer (forces with state, schedules, running).
add_library(ehtm_sim
  sim/ehtm_muscle_force.cpp
  sim/integrator_settings.cpp
  sim/run_simulation.cpp
  sim/schedule_clock.cpp
  sim/single_muscle.cpp
  sim/stimulation_source.cpp
)
target_include_directories(ehtm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_sim PUBLIC ehtm_muscle ehtm_common ehtm_simbody PRIVATE ehtm_warnings)
