cmake_minimum_required(VERSION 3.22)
project(armsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ARMSIM_BUILD_TESTS "Build the GoogleTest suites and scenario regressions" ON)
option(ARMSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ARMSIM_TRACKER_ONLY "Build only armsim::tracker (no MuJoCo needed)" OFF)
# `make test-asan`: e.g. -DARMSIM_SANITIZE=address,undefined builds everything instrumented
set(ARMSIM_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=…), empty: none")
if(ARMSIM_SANITIZE)
  add_compile_options(-fsanitize=${ARMSIM_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ARMSIM_SANITIZE})
endif()

# `make fuzz` (docs/fuzzing.md): libFuzzer targets in fuzz/; needs clang. Coverage instrumentation
# for every library, so that libFuzzer sees into the parsers it drives.
option(ARMSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(ARMSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ARMSIM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
include(cmake/ArmsimWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(tracker)
if(NOT ARMSIM_TRACKER_ONLY)
  find_package(mujoco REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  add_subdirectory(sim)
  add_subdirectory(render)
  add_subdirectory(apps)
  # the example external trackers (docs/external-trackers.md): the C++ one is built beside armsim
  add_subdirectory(examples/trackers)
endif()

if(ARMSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(cmake/ArmsimTest.cmake)
  add_subdirectory(tests)
endif()
if(NOT ARMSIM_TRACKER_ONLY AND (ARMSIM_BUILD_TESTS OR ARMSIM_FUZZ))
  add_subdirectory(fuzz)
endif()
if(ARMSIM_BUILD_BENCH AND NOT ARMSIM_TRACKER_ONLY)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(cmake/ArmsimInstall.cmake)
