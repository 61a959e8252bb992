add_executable(armsim_bench harness_bench.cc)
target_link_libraries(armsim_bench PRIVATE armsim::sim benchmark::benchmark)
target_compile_definitions(armsim_bench PRIVATE ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armsim_warnings(armsim_bench)

# armsim_render_bench: frames/s and the 20 s video end to end (docs/rendering.md, Performance)
add_executable(armsim_render_bench render_bench.cc)
target_link_libraries(armsim_render_bench PRIVATE armsim::render benchmark::benchmark)
target_compile_definitions(armsim_render_bench PRIVATE ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
armsim_warnings(armsim_render_bench)

# armsim_calib_bench: accelerometer calibration speed, 30 poses (docs/calibration.md)
add_executable(armsim_calib_bench calib_bench.cc)
target_link_libraries(armsim_calib_bench PRIVATE armsim::tracker benchmark::benchmark)
target_include_directories(armsim_calib_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/tracker)
armsim_warnings(armsim_calib_bench)

# armsim_calib_table: the solver × objective × parameterisation table of docs/calibration.md
add_executable(armsim_calib_table calib_table.cc)
target_link_libraries(armsim_calib_table PRIVATE armsim::tracker)
target_include_directories(armsim_calib_table PRIVATE ${PROJECT_SOURCE_DIR}/tests/tracker)
armsim_warnings(armsim_calib_table)

# armsim_filter_bench: ns per attitude-filter update, QuatFilter vs EulerKf (docs/tracker.md)
add_executable(armsim_filter_bench filter_bench.cc)
target_link_libraries(armsim_filter_bench PRIVATE armsim::tracker benchmark::benchmark)
armsim_warnings(armsim_filter_bench)

# armsim_external_bench: samples/s through the external-tracker pipes (docs/performance.md)
add_executable(armsim_external_bench external_bench.cc)
target_link_libraries(armsim_external_bench PRIVATE armsim::sim benchmark::benchmark)
target_compile_definitions(armsim_external_bench PRIVATE
  ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARMSIM_EXAMPLE_TRACKER="$<TARGET_FILE:armsim_example_complementary>")
add_dependencies(armsim_external_bench armsim_example_complementary)
armsim_warnings(armsim_external_bench)
