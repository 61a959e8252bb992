# A stand-alone downstream project: proves an installed armsim exposes armsim::tracker through
# find_package(armsim) with nothing but Eigen — no MuJoCo, no source tree.
# Driven by run_consumer_test.sh (CTest: install.consumer); not part of the main build.
cmake_minimum_required(VERSION 3.22)
project(armsim_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(armsim REQUIRED)

add_executable(armsim_consumer main.cc)
target_link_libraries(armsim_consumer PRIVATE armsim::tracker)
