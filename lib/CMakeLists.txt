# lib/muscle: the EHTM as pure functions, no Simbody.
add_library(ehtm_muscle
  muscle/activation_dynamics.cpp
  muscle/contraction_dynamics.cpp
  muscle/hill3_muscle.cpp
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
add_library(ehtm_common
  common/csv_table.cpp
  common/field_table.cpp
  common/input_file.cpp
  common/motion_file.cpp
  common/output_file.cpp
  common/piecewise_linear.cpp
  common/time_series.cpp
)
target_include_directories(ehtm_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_common PUBLIC nlohmann_json::nlohmann_json PRIVATE ehtm_warnings)
target_link_libraries(ehtm_muscle PUBLIC ehtm_common)

# lib/model: models as data (plain structs, no Simbody): OpenSim's functions
# of a coordinate, the multibody model, and the .osim reader (which parses
# with SimTKcommon's Xml, privately: the structs stay free of it).
add_library(ehtm_model model/coordinate_function.cpp model/wrap_surface.cpp model/osim_reader.cpp model/osim_writer.cpp model/model_muscles.cpp
  model/model_summary.cpp)
target_include_directories(ehtm_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_model PUBLIC ehtm_common ehtm_muscle Eigen3::Eigen PRIVATE ehtm_simbody ehtm_warnings)

# lib/control: the controllers inside the muscle, and a muscle with its
# controller, pure functions (no Simbody).
add_library(ehtm_control control/controlled_muscle.cpp control/controller.cpp control/delay_line.cpp
  control/muscle_columns.cpp)
target_include_directories(ehtm_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_control PUBLIC ehtm_muscle ehtm_common PRIVATE ehtm_warnings)

# lib/ode: integration methods as pure maths (Eigen, no Simbody).
add_library(ehtm_ode ode/dormand_prince.cpp ode/ode_method.cpp ode/rosenbrock_w.cpp)
target_include_directories(ehtm_ode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_ode PUBLIC Eigen3::Eigen PRIVATE ehtm_warnings)

# lib/multibody: the Simbody system of a multibody model (model/).
add_library(ehtm_multibody multibody/simbody_model.cpp multibody/model_path.cpp
  multibody/model_protocol.cpp multibody/model_run.cpp multibody/model_geometry.cpp
  multibody/elbow_model.cpp multibody/model_file.cpp multibody/osim_export.cpp)
target_include_directories(ehtm_multibody PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_multibody PUBLIC ehtm_model ehtm_sim ehtm_arm ehtm_common ehtm_simbody PRIVATE ehtm_warnings)

# lib/sim: the thin Simbody layer (forces with state, schedules, running).
add_library(ehtm_sim
  sim/muscle_force.cpp
  sim/integrator_settings.cpp
  sim/run_simulation.cpp
  sim/schedule_clock.cpp
  sim/single_muscle.cpp
)
target_include_directories(ehtm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_sim PUBLIC ehtm_muscle ehtm_control ehtm_common ehtm_simbody PRIVATE ehtm_ode ehtm_warnings)


# lib/arm: the elbow model (file format, no Simbody) and its Simbody system.
add_library(ehtm_arm
  arm/arm_dynamics.cpp
  arm/arm_figure.cpp
  arm/arm_model.cpp
  arm/arm_outputs.cpp
  arm/arm_protocol.cpp
  arm/arm_system.cpp
  arm/calibration.cpp
  arm/cylinder_wrap.cpp
  arm/elbow_kinematics.cpp
  arm/torque_angle.cpp
  arm/via_point_path.cpp
)
target_include_directories(ehtm_arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_arm PUBLIC ehtm_sim Eigen3::Eigen PRIVATE ehtm_warnings)

# lib/optimise: equilibrium points by NLopt, lambda targets, transfer between arms.
find_package(Threads REQUIRED)
add_library(ehtm_optimise
  optimise/eps_file.cpp
  optimise/equilibrium_search.cpp
  optimise/model_equilibrium.cpp
  optimise/multi_start.cpp
  optimise/static_arm.cpp
  optimise/static_model.cpp
  optimise/transfer.cpp
)
target_include_directories(ehtm_optimise PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_optimise PUBLIC ehtm_arm ehtm_multibody NLopt::nlopt Threads::Threads PRIVATE ehtm_warnings)

# lib/lsdyna: umat41 material cards for LS-DYNA, written and read (keyword
# fields, decks with includes and parameters, umat41's constants), no Simbody.
add_library(ehtm_lsdyna
  lsdyna/import_deck.cpp
  lsdyna/keyword_deck.cpp
  lsdyna/keyword_field.cpp
  lsdyna/umat41_card.cpp
  lsdyna/umat41_deck.cpp
  lsdyna/unit_system.cpp
)
target_include_directories(ehtm_lsdyna PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_lsdyna PUBLIC ehtm_control ehtm_muscle ehtm_common PRIVATE ehtm_warnings)

# lib/experiment: the Kistemaker (2006) study, its reference and its scores.
# lib/report: report pages (one self-contained HTML file: the page's script,
# plotly.js from Debian's python3-plotly minified by esbuild, the document).
find_program(EHTM_ESBUILD esbuild REQUIRED)
set(EHTM_PLOTLY_SOURCE /usr/share/python3-plotly/plotly.js CACHE FILEPATH
    "plotly.js as python3-plotly ships it")
set(EHTM_PLOTLY_JS ${CMAKE_BINARY_DIR}/share/plotly.min.js)
add_custom_command(OUTPUT ${EHTM_PLOTLY_JS}
  COMMAND ${EHTM_ESBUILD} ${EHTM_PLOTLY_SOURCE} --minify --log-level=warning
          "--banner:js=/* plotly.js (MIT licence, Plotly, Inc.), minified from Debian's python3-plotly */"
          --outfile=${EHTM_PLOTLY_JS}
  DEPENDS ${EHTM_PLOTLY_SOURCE}
  COMMENT "Minifying plotly.js for the report pages" VERBATIM)
add_custom_target(ehtm_plotly ALL DEPENDS ${EHTM_PLOTLY_JS})
set(EHTM_PAGE_TEXT ${CMAKE_CURRENT_BINARY_DIR}/report/report_page_text.cpp)
add_custom_command(OUTPUT ${EHTM_PAGE_TEXT}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EHTM_PAGE_TEXT}
          -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/report/report_page.html
          -DJS=${CMAKE_CURRENT_SOURCE_DIR}/report/report_page.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_page.cmake
  DEPENDS report/report_page.html report/report_page.js report/embed_page.cmake)
add_library(ehtm_report report/arm_report.cpp report/report_page.cpp ${EHTM_PAGE_TEXT})
target_include_directories(ehtm_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ehtm_report PRIVATE EHTM_PLOTLY_JS="${EHTM_PLOTLY_JS}")
target_link_libraries(ehtm_report PUBLIC ehtm_arm ehtm_common PRIVATE ehtm_warnings)
add_dependencies(ehtm_report ehtm_plotly)

add_library(ehtm_experiment
  experiment/command_schedule.cpp
  experiment/formats.cpp
  experiment/isometric_study.cpp
  experiment/kistemaker_page.cpp
  experiment/kistemaker_protocol.cpp
  experiment/kistemaker_report.cpp
  experiment/kistemaker_run.cpp
  experiment/kistemaker_study.cpp
  experiment/minimum_jerk.cpp
  experiment/reach_protocol.cpp
  experiment/reach_study.cpp
  experiment/reflex_study.cpp
  experiment/scores.cpp
  experiment/tuning.cpp
  experiment/tuning_settings.cpp
)
target_include_directories(ehtm_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm_experiment PUBLIC ehtm_optimise ehtm_multibody ehtm_report PRIVATE ehtm_lsdyna ehtm_warnings)

# An arm's rows as umat41 cards (lsdyna/export_arm.h), above the study.
add_library(ehtm_lsdyna_arm lsdyna/export_arm.cpp)
target_link_libraries(ehtm_lsdyna_arm PUBLIC ehtm_lsdyna ehtm_experiment PRIVATE ehtm_warnings)

# Build time (docs/performance.md, "The first result"): the simulation core
# optimised across its files at link time (CMakeLists.txt:
# ehtm_link_time_optimise), and each library compiled in batches of up to
# eight files (a unity build), so that the headers' inline code
# (nlohmann-json, Simbody, Eigen) is generated once a batch, not once a file.
# lib/ode stays file by file: its methods share constant names.
ehtm_link_time_optimise(ehtm_muscle ehtm_control ehtm_ode ehtm_sim ehtm_arm)
foreach(t ehtm_common ehtm_muscle ehtm_model ehtm_control ehtm_multibody ehtm_sim
          ehtm_arm ehtm_optimise ehtm_lsdyna ehtm_report ehtm_experiment)
  set_target_properties(${t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endforeach()
# Files whose file-local names are another file's in the same target.
set_source_files_properties(optimise/model_equilibrium.cpp PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON)
