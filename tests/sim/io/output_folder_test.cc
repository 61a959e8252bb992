#include "sim/io/output_folder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "../test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;
using OutputFolderTest = testing::ScratchTest;

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_F(OutputFolderTest, PublishReplacesTheResultWholeAndRemovesStaleFiles) {
  Write("data.csv", "old\n");
  Write("extra.md", "old\n");
  Write("metrics.json", "old\n");
  Write("notes.txt", "the user's\n");
  OutputFolder f(dir_.string());
  f.Stage("data.csv").Write("new\n");
  f.Stage("metrics.json").Write("new\n");
  // staged, not yet published: the folder still holds the old result, and no new file
  EXPECT_EQ(Read(dir_ / "data.csv"), "old\n");
  EXPECT_EQ(Read(dir_ / "metrics.json"), "old\n");
  f.Publish({"extra.md", "data.csv"});
  EXPECT_EQ(Read(dir_ / "data.csv"), "new\n");
  EXPECT_EQ(Read(dir_ / "metrics.json"), "new\n");
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"data.csv", "metrics.json", "notes.txt"}));
}

TEST_F(OutputFolderTest, AResultThatFailsBeforePublishLeavesThePreviousOne) {
  Write("data.csv", "old\n");
  Write("metrics.json", "old\n");
  try {
    OutputFolder f(dir_.string());
    f.Stage("data.csv").Write("half a new res");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Read(dir_ / "data.csv"), "old\n");
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"data.csv", "metrics.json"}));
}

TEST_F(OutputFolderTest, CreatesTheFolderAndRefusesASecondWriter) {
  const fs::path sub = dir_ / "a" / "b";
  OutputFolder first(sub.string());
  EXPECT_TRUE(fs::is_directory(sub));
  try {
    OutputFolder second(sub.string());
    FAIL() << "a second writer was let in";
  } catch (const FolderBusyError& e) {
    EXPECT_TRUE(testing::Contains(e.what(), sub.string() + ": another armsim process"));
  }
  EXPECT_THROW(FolderLock{sub.string()}, FolderBusyError);
}

TEST_F(OutputFolderTest, TheLockEndsWithTheWriter) {
  { OutputFolder first(dir_.string()); }
  EXPECT_NO_THROW(OutputFolder{dir_.string()});
}

TEST_F(OutputFolderTest, ANameStagedTwiceOrAfterPublishIsRefused) {
  OutputFolder f(dir_.string());
  f.Stage("a.csv");
  EXPECT_THROW(f.Stage("a.csv"), OutputError);
  f.Publish();
  EXPECT_THROW(f.Stage("b.csv"), OutputError);
  EXPECT_EQ(Read(dir_ / "a.csv"), "");
}

TEST_F(OutputFolderTest, PublishRemovesTheTemporariesOfAKilledWriter) {
  Write("data.csv.tmp.0123456789ab", "a killed run's");
  Write("data.csv.tmp.notours", "the user's");
  Write("other.csv.tmp.0123456789ab", "not a staged name");
  OutputFolder f(dir_.string());
  f.Stage("data.csv").Write("new\n");
  f.Publish();
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"data.csv", "data.csv.tmp.notours",
                                                   "other.csv.tmp.0123456789ab"}));
}

TEST_F(OutputFolderTest, AFolderThatCannotBeCreatedIsAnOutputError) {
  Write("file", "x");
  EXPECT_THROW(OutputFolder{(dir_ / "file" / "sub").string()}, OutputError);
}

}  // namespace
}  // namespace armsim::sim
