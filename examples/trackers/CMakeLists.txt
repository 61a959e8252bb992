# The C++ example external tracker (README.md), built as bin/armsim-example-complementary.
add_executable(armsim_example_complementary complementary.cc)
set_target_properties(armsim_example_complementary PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin OUTPUT_NAME armsim-example-complementary)
