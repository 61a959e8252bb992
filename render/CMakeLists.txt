# armsim::render — off-screen rendering of run folders: frames, MP4, PNG, plots (OSMesa + MuJoCo;
# the sweep plots on the CPU with FreeType text, render/src/raster.cc).
# OSMesa only: linking EGL or libGL beside it makes MuJoCo's GL loader pick the wrong library.
find_package(ZLIB REQUIRED)  # PNG files (render/src/png_writer.cc)
find_package(Freetype REQUIRED)  # sweep plot text: libfreetype-dev (tools/debian-packages.txt)
find_library(OSMESA_LIBRARY OSMesa)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
if(NOT OSMESA_LIBRARY OR NOT OSMESA_INCLUDE_DIR)
  message(FATAL_ERROR "OSMesa not found: install libosmesa6-dev (tools/debian-packages.txt)")
endif()

add_library(armsim_render
  src/allan_plot.cc
  src/camera.cc
  src/ffmpeg_pipe.cc
  src/figure.cc
  src/frame_readout.cc
  src/gl_context.cc
  src/hud.cc
  src/log_plot.cc
  src/plot.cc
  src/png_writer.cc
  src/raster.cc
  src/renderer.cc
  src/run_folder.cc
  src/scene.cc
  src/sweep_figures.cc
  src/sweep_plot.cc
  src/video_encoder.cc
  src/world.cc)
add_library(armsim::render ALIAS armsim_render)
target_include_directories(armsim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(armsim_render PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(armsim_render PUBLIC armsim::sim mujoco::mujoco nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB Freetype::Freetype ${CMAKE_DL_LIBS})
# libOSMesa is not linked: render/src/gl_context.cc opens it on the first context (dlopen), so a
# command that never renders does not load Mesa, LLVM and Z3 (~45 MB of resident pages)
armsim_warnings(armsim_render)
