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

# Speed for the optimised builds: -O3, and link-time optimisation of the
# simulation core (muscle, control, ode, sim, arm: lib/CMakeLists.txt), which
# inlines their small functions into the direct right-hand side across files
# (docs/performance.md: 11.3 to 10.0 ms on the delayed Kistemaker run). The
# rest (files, studies, the command line) is compiled as usual: link-time
# optimisation of the whole program took 61 s of one core at the first build's
# link (the core alone: 15 s) and bought no measurable speed
# (docs/performance.md, "The first result"). Floating point
# stays IEEE (no fast-math, no FMA on the x86-64 baseline): the results are
# those of -O2 bit for bit (the MainJob test's checksums).
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
include(CheckIPOSupported)
check_ipo_supported(RESULT ehtm_lto OUTPUT ehtm_lto_why LANGUAGES CXX)
if(NOT ehtm_lto)
  message(STATUS "no link-time optimisation: ${ehtm_lto_why}")
endif()
# Link-time optimisation of the given libraries in the optimised builds. Their
# objects carry both GCC's intermediate code and machine code ("fat"), so that
# a test links them as they are and only the programs that users time
# (ehtm_link_optimised: ehtm, the Python module, the benchmarks) run the
# link-time step, which took 17 to 40 s for each of the eleven test programs
# (ehtm_link_plain: 2 s).
function(ehtm_link_time_optimise)
  if(NOT ehtm_lto)
    return()
  endif()
  foreach(t ${ARGN})
    set_target_properties(${t} PROPERTIES INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO ON
                                          INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
    target_compile_options(${t} PRIVATE
      $<$<AND:$<CXX_COMPILER_ID:GNU>,$<CONFIG:Release,RelWithDebInfo>>:-ffat-lto-objects>)
  endforeach()
endfunction()
function(ehtm_link_optimised target)
  if(ehtm_lto)
    target_link_options(${target} PRIVATE
      $<$<AND:$<CXX_COMPILER_ID:GNU>,$<CONFIG:Release,RelWithDebInfo>>:-flto=auto>)
  endif()
endfunction()
# The others link the machine code as it is: GCC's linker plugin would run the
# link-time step on any object with intermediate code in it unless told not to.
function(ehtm_link_plain target)
  if(ehtm_lto)
    target_link_options(${target} PRIVATE
      $<$<AND:$<CXX_COMPILER_ID:GNU>,$<CONFIG:Release,RelWithDebInfo>>:-fno-lto>)
  endif()
endfunction()

# Build time: Simbody's and GoogleTest's headers take 3.5 and 2 s to parse in
# every file that includes them; the tests parse them once, into one
# precompiled header that the test programs share (tests/CMakeLists.txt).
# The code generated is the same.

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
