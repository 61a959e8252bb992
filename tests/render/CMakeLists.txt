# armsim::render: unit tests (GoogleTest; the GL ones render off-screen with DISPLAY unset) and the
# command line end to end (render_cli_test.sh: ffprobe checks the MP4 and PNG files).
set(ARMSIM_RENDER_TEST_DEFS ARMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(t world camera run_folder frame_readout figure ffmpeg renderer plot raster sweep_plot)
  armsim_test(render_${t}_test SOURCES ${t}_test.cc LIBS armsim::render)
  target_compile_definitions(render_${t}_test PRIVATE ${ARMSIM_RENDER_TEST_DEFS})
endforeach()

add_test(NAME render.cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_cli_test.sh $<TARGET_FILE:armsim>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(render.cli PROPERTIES TIMEOUT 180 LABELS render)
