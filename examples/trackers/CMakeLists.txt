# The C++ example external tracker (README.md), built as bin/armsim-example-complementary.
add_executable(armsim_example_complementary complementary.cc)
target_link_libraries(armsim_example_complementary PRIVATE Eigen3::Eigen)
set_target_properties(armsim_example_complementary PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin OUTPUT_NAME armsim-example-complementary)
armsim_warnings(armsim_example_complementary)
