cmake_minimum_required(VERSION 3.25)
project(marl-run VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MARL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MARL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MARL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MARL_BUILD_PEERS "Build the libtorch peer of the DQN benchmark (bench/peers; needs libtorch-dev)" OFF)
option(MARL_FUZZ "Build the libFuzzer targets (clang only; every object gets coverage hooks)" OFF)
# The processor the code is optimised for (-march): this machine by default, the build a user
# runs being the fast one; x86-64 for a binary that runs on any x86-64 processor (packages, or a
# cluster whose nodes differ), x86-64-v3 for any with AVX2 and FMA, "" for the compiler's default.
# A binary started on a processor that lacks what it was built for says so and exits 2.
set(MARL_ARCH native CACHE STRING "processor to optimise for (-march): native, x86-64, x86-64-v3, ...")
if(DEFINED MARL_NATIVE)
  message(WARNING "MARL_NATIVE is gone: builds are for this machine by default (MARL_ARCH=native); "
                  "-DMARL_ARCH=x86-64 makes a portable one")
  unset(MARL_NATIVE CACHE)
endif()

set(MARL_BUILD_PYTHON AUTO CACHE STRING
    "the marl_run Python module (python/): AUTO builds it where pybind11 and the Python headers are found, ON requires them, OFF skips it")
set_property(CACHE MARL_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MarlDependencies)
include(MarlTargets)
include(MarlPython)
include(MarlVersion)

add_subdirectory(lib/core)
add_subdirectory(lib/nn)
add_subdirectory(lib/envs)
add_subdirectory(lib/rl)
add_subdirectory(lib/marl)
add_subdirectory(lib/sim)
add_subdirectory(lib/render)
add_subdirectory(apps/marl-run)
add_subdirectory(apps/blocksworld-states)
if(MARL_PYTHON_MODULE)
  add_subdirectory(python)
endif()

if(MARL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MARL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MARL_BUILD_PEERS)
  add_subdirectory(bench/peers)
endif()
