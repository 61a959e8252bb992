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
# The Python module (docs/python.md): pybind11 and Debian's python3 (python3-dev). Off in the
# sanitizer and fuzz builds (an instrumented extension needs the sanitizer runtime preloaded into
# Python) and without the simulation.
set(armsim_python_default ON)
if(ARMSIM_SANITIZE OR ARMSIM_FUZZ OR ARMSIM_TRACKER_ONLY)
  set(armsim_python_default OFF)
endif()
option(ARMSIM_PYTHON "Build the Python module armsim (pybind11)" ${armsim_python_default})
if(ARMSIM_PYTHON)
  # the extension links the static libraries into a shared object
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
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
  if(ARMSIM_PYTHON)
    # Debian's interpreter (whose python3-numpy the tests use), not one earlier on PATH
    if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
      set(Python3_EXECUTABLE /usr/bin/python3)
    endif()
    find_package(Python3 COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG)
    if(NOT Python3_FOUND OR NOT pybind11_FOUND)
      message(FATAL_ERROR "the Python module needs python3-dev and pybind11-dev "
                          "(tools/install-deps.sh installs them), or configure with "
                          "-DARMSIM_PYTHON=OFF")
    endif()
    add_subdirectory(python)
  endif()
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
