add_executable(armsim armsim.cc regress.cc)
target_link_libraries(armsim PRIVATE armsim::sim CLI11::CLI11)
armsim_warnings(armsim)
# armsim render / armsim plot / armsim run --video (render_cmd.cc)
target_sources(armsim PRIVATE render_cmd.cc)
target_link_libraries(armsim PRIVATE armsim::render)
# armsim allan (allan_cmd.cc) and the IMU CSV reader
target_sources(armsim PRIVATE allan_cmd.cc imu_csv.cc)
