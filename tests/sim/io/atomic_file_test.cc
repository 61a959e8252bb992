#include "sim/io/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// A symlink planted at any name a writer of this process could predict (<out>.tmp.<pid>[.N]) is
// never written through: the temporary is created exclusively under a random name.
TEST(WriteFileAtomic, PlantedSymlinksAreNotFollowed) {
  const fs::path dir =
      fs::temp_directory_path() / ("armsim_atomic_links_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path victim = dir / "victim.txt", out = dir / "out.txt";
  std::ofstream(victim) << "precious\n";
  const std::string pid = std::to_string(::getpid());
  fs::create_symlink(victim, dir / ("out.txt.tmp." + pid));
  for (int n = 0; n < 20; ++n)
    fs::create_symlink(victim, dir / ("out.txt.tmp." + pid + "." + std::to_string(n)));
  WriteFileAtomic(out.string(), "new\n");
  EXPECT_EQ(Read(victim), "precious\n");
  EXPECT_EQ(Read(out), "new\n");
  EXPECT_FALSE(fs::is_symlink(out));
  fs::remove_all(dir);
}

// While a writer is open its temporary is the only new entry: <out>.tmp.<12 hex digits>, not
// derived from the pid; it is gone after Commit and after a destruction without Commit.
TEST(AtomicFileWriter, TemporaryHasAnUnpredictableNameAndIsRemoved) {
  const fs::path dir =
      fs::temp_directory_path() / ("armsim_atomic_tmp_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "o.csv";
  auto temporaries = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
  };
  {
    AtomicFileWriter w(out.string());
    w.Write("a\n");
    const std::vector<std::string> names = temporaries();
    ASSERT_EQ(names.size(), 1u);
    const std::string prefix = "o.csv.tmp.";
    ASSERT_EQ(names[0].rfind(prefix, 0), 0u) << names[0];
    const std::string suffix = names[0].substr(prefix.size());
    EXPECT_EQ(suffix.size(), 12u) << names[0];
    EXPECT_EQ(suffix.find_first_not_of("0123456789abcdef"), std::string::npos) << names[0];
    EXPECT_NE(suffix.find(std::to_string(::getpid())), 0u) << names[0];
  }  // destroyed without Commit: removed, nothing written
  EXPECT_TRUE(temporaries().empty());
  AtomicFileWriter w(out.string());
  w.Write("b\n");
  w.Commit();
  EXPECT_EQ(temporaries(), std::vector<std::string>{"o.csv"});
  fs::remove_all(dir);
}

TEST(FormatDouble, ShortestRoundTrip) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-9.80665), "-9.80665");
  EXPECT_EQ(std::stod(FormatDouble(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(FormatDouble(std::nan("")), "nan");
}

}  // namespace
}  // namespace armsim::sim
