add_executable(armsim armsim.cc regress.cc)
target_link_libraries(armsim PRIVATE armsim::sim CLI11::CLI11)
armsim_warnings(armsim)
