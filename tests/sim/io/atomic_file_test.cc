#include "sim/io/atomic_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(WriteFileAtomic, WritesAndReplacesLeavingNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / ("armsim_atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path f = dir / "a.txt";
  WriteFileAtomic(f.string(), "one\n");
  WriteFileAtomic(f.string(), "two\n");
  EXPECT_EQ(Read(f), "two\n");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++entries, (void)e;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(WriteFileAtomic, FailureNamesThePath) {
  try {
    WriteFileAtomic("/nonexistent-dir/x/metrics.json", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x/metrics.json"), std::string::npos);
  }
}

TEST(FormatDouble, ShortestRoundTrip) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-9.80665), "-9.80665");
  EXPECT_EQ(std::stod(FormatDouble(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(FormatDouble(std::nan("")), "nan");
}

}  // namespace
}  // namespace armsim::sim
