add_executable(armsim_bench harness_bench.cc)
target_link_libraries(armsim_bench PRIVATE armsim::sim benchmark::benchmark)
target_compile_definitions(armsim_bench PRIVATE ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armsim_warnings(armsim_bench)
