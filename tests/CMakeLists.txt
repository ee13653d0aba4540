find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# One test binary per library, mirroring lib/.
function(ehtm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                             ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main ehtm_warnings)
  target_compile_definitions(${name} PRIVATE EHTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ehtm_link_plain(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
  # One precompiled header for the test programs that see Simbody (built
  # with the first of them, sim_tests), GoogleTest's alone for the others.
  set(simbody OFF)
  foreach(lib ${T_LIBS})
    if(lib MATCHES "^ehtm_(sim|arm|multibody|optimise|experiment|report|lsdyna_arm)$")
      set(simbody ON)
    endif()
  endforeach()
  if(simbody AND TARGET sim_tests AND NOT name STREQUAL "sim_tests")
    target_precompile_headers(${name} REUSE_FROM sim_tests)
  elseif(simbody)
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Simbody.h>)
  else()
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h>)
  endif()
endfunction()

ehtm_test(common_tests SOURCES common/cubic_hermite_test.cpp common/quartic_extension_test.cpp
          common/piecewise_linear_test.cpp
          common/csv_table_test.cpp common/unit_vector_test.cpp common/motion_file_test.cpp
          LIBS ehtm_common)

ehtm_test(muscle_tests
  SOURCES
    muscle/activation_dynamics_test.cpp
    muscle/contraction_dynamics_test.cpp
    muscle/force_elements_test.cpp
    muscle/hill3_muscle_test.cpp
    muscle/initial_equilibrium_test.cpp
    muscle/muscle_file_test.cpp
    muscle/table1_power_test.cpp
  LIBS ehtm_muscle)

ehtm_test(ode_tests SOURCES ode/dormand_prince_test.cpp ode/rosenbrock_w_test.cpp LIBS ehtm_ode)

ehtm_test(sim_tests SOURCES sim/single_muscle_test.cpp sim/run_simulation_test.cpp LIBS ehtm_sim)

ehtm_test(cli_tests SOURCES apps/ehtm_cli_test.cpp apps/hostile_input_test.cpp apps/lsdyna_cli_test.cpp
          apps/bounds_test.cpp apps/report_cli_test.cpp apps/model_cli_test.cpp
          apps/reach_cli_test.cpp
          LIBS ehtm_common)
target_compile_definitions(cli_tests PRIVATE EHTM_BINARY="$<TARGET_FILE:ehtm>")
add_dependencies(cli_tests ehtm)

ehtm_test(arm_tests
  SOURCES arm/arm_controllers_test.cpp arm/arm_dynamics_test.cpp arm/arm_model_test.cpp
  arm/arm_setup_test.cpp
          arm/arm_system_test.cpp
          arm/calibration_test.cpp
          arm/cylinder_wrap_test.cpp arm/arm_figure_test.cpp
  LIBS ehtm_arm)

ehtm_test(control_tests
  SOURCES control/controller_test.cpp control/delay_line_test.cpp
  LIBS ehtm_control)

ehtm_test(optimise_tests SOURCES optimise/equilibrium_search_test.cpp optimise/static_arm_test.cpp
  optimise/static_model_test.cpp
          LIBS ehtm_optimise)

ehtm_test(experiment_tests
  SOURCES experiment/minimum_jerk_test.cpp experiment/scores_test.cpp
          experiment/stability_test.cpp experiment/integrator_accuracy_test.cpp
          experiment/kistemaker_study_test.cpp experiment/formats_test.cpp
          experiment/loader_fuzz_test.cpp experiment/tuning_test.cpp
          experiment/reach_study_test.cpp
  LIBS ehtm_experiment)

# The main job's outputs, bit for bit, against the reference run.
add_test(NAME MainJob.TableAndTimeSeriesAreBitIdenticalToTheReferenceRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/main_job_identity.sh $<TARGET_FILE:ehtm>
                 ${PROJECT_SOURCE_DIR})

# The Python package, by Debian's pytest on Debian's Python.
add_test(NAME Python.Package
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(Python.Package PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EHTM_BINARY=$<TARGET_FILE:ehtm>"
  TIMEOUT 300)

ehtm_test(model_tests SOURCES model/coordinate_function_test.cpp model/osim_reader_test.cpp
  model/wrap_surface_test.cpp
  model/model_muscles_test.cpp
  LIBS ehtm_model)
ehtm_test(multibody_tests SOURCES multibody/simbody_model_test.cpp multibody/model_path_test.cpp
  multibody/model_run_test.cpp
  multibody/muscles_on_a_model_test.cpp
  multibody/elbow_model_test.cpp
  multibody/osim_export_test.cpp
  LIBS ehtm_multibody)
ehtm_test(report_tests SOURCES report/arm_report_test.cpp LIBS ehtm_report)

# The documentation site (docs/, Sphinx): warnings, broken links between
# pages and bad docstrings fail it.
add_test(NAME Docs.BuildWithoutWarnings
         COMMAND /usr/bin/python3 -m sphinx -W --keep-going -n -q -E -a -b html
                 ${PROJECT_SOURCE_DIR}/docs ${CMAKE_BINARY_DIR}/docs)
set_tests_properties(Docs.BuildWithoutWarnings PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python" TIMEOUT 300)

# Report pages in a real browser (Debian's headless chromium, DevTools protocol).
add_test(NAME Report.PageInABrowser
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/report)
set_tests_properties(Report.PageInABrowser PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EHTM_BINARY=$<TARGET_FILE:ehtm>"
  TIMEOUT 300)

ehtm_test(lsdyna_tests
  SOURCES lsdyna/keyword_field_test.cpp lsdyna/keyword_deck_test.cpp
          lsdyna/umat41_card_test.cpp lsdyna/export_arm_test.cpp
  LIBS ehtm_lsdyna_arm)
