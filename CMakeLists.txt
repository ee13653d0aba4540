cmake_minimum_required(VERSION 3.16)
project(ehtm_arm VERSION 0.1.0 LANGUAGES CXX)

# Debian's Simbody 3.7 headers do not compile under C++20 (simbody#710).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are linked into the Python module too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Speed for the optimised builds: -O3 and link-time optimisation, which
# inlines the small functions of the muscle, controller and arm libraries
# into the direct right-hand side across their files (docs/performance.md: 11.3 to
# 10.0 ms on the delayed Kistemaker run). Floating point stays IEEE (no
# fast-math, no FMA on the x86-64 baseline): the results are those of -O2 bit
# for bit (the MainJob test's checksums).
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
include(CheckIPOSupported)
check_ipo_supported(RESULT ehtm_lto OUTPUT ehtm_lto_why LANGUAGES CXX)
if(ehtm_lto)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
else()
  message(STATUS "no link-time optimisation: ${ehtm_lto_why}")
endif()

find_package(Simbody 3.7 REQUIRED CONFIG)   # SimTKcommon SimTKmath SimTKsimbody
find_package(NLopt REQUIRED CONFIG)         # NLopt::nlopt
find_package(Eigen3 3.3 REQUIRED NO_MODULE) # Eigen3::Eigen
find_package(nlohmann_json 3 REQUIRED)      # nlohmann_json::nlohmann_json
find_package(CLI11 REQUIRED CONFIG)         # CLI11::CLI11
find_package(Boost 1.74 REQUIRED)           # header-only Boost.Math root finders

# Warnings for our own targets only.
add_library(ehtm_warnings INTERFACE)
target_compile_options(ehtm_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Debian built Simbody without NDEBUG and SimTK::StateImpl changes layout under
# it (segfault in realizeTopology); every target that sees Simbody gets -UNDEBUG.
add_library(ehtm_simbody INTERFACE)
target_link_libraries(ehtm_simbody INTERFACE SimTKsimbody SimTKmath SimTKcommon)
target_compile_options(ehtm_simbody INTERFACE -UNDEBUG)

add_subdirectory(lib)
add_subdirectory(apps)
add_subdirectory(python)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
