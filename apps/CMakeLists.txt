add_executable(ehtm
  ehtm/main.cpp
  ehtm/muscle_command.cpp
  ehtm/arm_commands.cpp
  ehtm/calibrate_command.cpp
  ehtm/optimise_command.cpp
  ehtm/transfer_command.cpp
  ehtm/kistemaker_command.cpp
  ehtm/reach_command.cpp
  ehtm/tune_command.cpp
  ehtm/stability_commands.cpp
  ehtm/formats_command.cpp
  ehtm/lsdyna_commands.cpp
  ehtm/report_command.cpp
  ehtm/model_command.cpp
  ehtm/options.cpp
)
target_include_directories(ehtm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ehtm PRIVATE ehtm_experiment ehtm_lsdyna_arm ehtm_multibody CLI11::CLI11
  ehtm_warnings)
# Build time: CLI11 is header-only, and each command's file compiled alone
# generated its code again (6 of a file's 10 s); two batches of the commands'
# files generate it twice.
set_target_properties(ehtm PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
ehtm_link_optimised(ehtm)

add_executable(ehtm_bench ehtm_bench/main.cpp ehtm_bench/stiffness.cpp)
target_link_libraries(ehtm_bench PRIVATE ehtm_multibody ehtm_experiment ehtm_lsdyna_arm CLI11::CLI11 ehtm_warnings)
ehtm_link_optimised(ehtm_bench)

# The tuner's algorithms against pagmo's CMA-ES (scripts/bench.sh installs
# libpagmo-dev); only a benchmark, so only where pagmo is found.
find_package(pagmo QUIET CONFIG)
if(pagmo_FOUND)
  add_executable(ehtm_bench_tuning ehtm_bench/tuning_peers.cpp)
  target_link_libraries(ehtm_bench_tuning PRIVATE ehtm_experiment Pagmo::pagmo ehtm_warnings)
  ehtm_link_optimised(ehtm_bench_tuning)
endif()

# ehtm-arm beside MuJoCo on the same elbow (scripts/bench.sh installs
# libmujoco-dev); only a benchmark, so only where MuJoCo is found. Found by
# header and library: Debian 12's mujocoConfig.cmake names include paths of
# packages it does not depend on (libqhull_r), and fails without them.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(ehtm_bench_mujoco ehtm_bench/mujoco_peer.cpp)
  target_include_directories(ehtm_bench_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(ehtm_bench_mujoco PRIVATE ehtm_experiment ehtm_multibody CLI11::CLI11 ${MUJOCO_LIBRARY} ehtm_warnings)
  ehtm_link_optimised(ehtm_bench_mujoco)
endif()
