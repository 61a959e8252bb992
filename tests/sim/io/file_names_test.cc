// sim/io/file_names.h: a label becomes a name that stays inside the folder it is put in.
#include "sim/io/file_names.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace armsim::sim {
namespace {

TEST(FileSafe, KeepsTheSafeSetAndReplacesTheRest) {
  EXPECT_EQ(FileSafe("paper_square-1.2"), "paper_square-1.2");
  EXPECT_EQ(FileSafe("a b/c\nd"), "a_b_c_d");
  EXPECT_EQ(FileSafe("position.wrist.rmse_3d_cm"), "position.wrist.rmse_3d_cm");
}

TEST(SafeFolderName, NeverLeavesTheBaseFolder) {
  EXPECT_EQ(SafeFolderName("paper_square"), "paper_square");  // safe names are kept
  EXPECT_EQ(SafeFolderName("../../x"), "_._.._x");
  EXPECT_EQ(SafeFolderName("/etc/passwd"), "_etc_passwd");
  EXPECT_EQ(SafeFolderName(".."), "_.");
  EXPECT_EQ(SafeFolderName("."), "_");
  EXPECT_EQ(SafeFolderName(""), "_");
  EXPECT_EQ(SafeFolderName(".hidden"), "_hidden");
  // whatever the label, base / name is one level below base
  for (const char* label : {"../../x", "..", ".", "", "a/../../b", "/abs", "x\n/y"}) {
    const std::filesystem::path p = std::filesystem::path("base") / SafeFolderName(label);
    EXPECT_EQ(p.lexically_normal().parent_path(), std::filesystem::path("base")) << label;
  }
}

TEST(CanPlaceOutputBeside, OnlyARegularFileInARealFolder) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path file = dir / "armsim_file_names_test.csv";
  { std::ofstream(file) << "t_s\n"; }
  EXPECT_TRUE(CanPlaceOutputBeside(file.string()));
  EXPECT_FALSE(CanPlaceOutputBeside(dir.string()));  // a folder
  EXPECT_FALSE(CanPlaceOutputBeside((dir / "armsim_no_such_file.csv").string()));
  EXPECT_FALSE(CanPlaceOutputBeside("/dev/null"));
  EXPECT_FALSE(CanPlaceOutputBeside("/proc/self/status"));  // regular, but a stream's folder
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace armsim::sim
