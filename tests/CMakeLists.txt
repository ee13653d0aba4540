find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

add_executable(muscle_tests
  muscle/activation_dynamics_test.cpp
  muscle/contraction_dynamics_test.cpp
  muscle/force_elements_test.cpp
  muscle/initial_equilibrium_test.cpp
  muscle/muscle_file_test.cpp
)
target_link_libraries(muscle_tests PRIVATE ehtm_muscle GTest::gtest_main ehtm_warnings)
target_include_directories(muscle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(muscle_tests PRIVATE
  EHTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(muscle_tests)
