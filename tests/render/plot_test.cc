#include "render/plot.h"

#include <gtest/gtest.h>

#include <fstream>

#include "render/renderer.h"
#include "test_util.h"

namespace armsim::render {
namespace {

namespace fs = std::filesystem;

bool IsPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char sig[8] = {};
  in.read(reinterpret_cast<char*>(sig), 8);
  const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return std::equal(sig, sig + 8, png);
}

TEST(PlotTest, WritesTheFourPlots) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  const fs::path out = testing::ScratchDir() / "plots";
  PlotOptions o;
  o.width = 600;
  o.height = 400;
  const std::vector<std::string> files = WritePlots(run, out.string(), o);
  ASSERT_EQ(files.size(), 4u);
  for (const char* name :
       {"position_error.png", "orientation_error.png", "table2.png", "wrist_path.png"}) {
    const std::string p = (out / name).string();
    EXPECT_NE(std::find(files.begin(), files.end(), p), files.end()) << p;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_TRUE(IsPng(p)) << p;
    EXPECT_GT(fs::file_size(p), 2000u) << p;  // more than a blank page
  }
}

TEST(PlotTest, PaperTable2IsThePapers) {
  EXPECT_STREQ(kPaperTable2[0].joint, "elbow");
  EXPECT_DOUBLE_EQ(kPaperTable2[1].std_cm, 1.377);
  EXPECT_DOUBLE_EQ(kPaperTable2[3].rms_cm, 1.750);
  EXPECT_DOUBLE_EQ(kPaperTable2[5].mean_cm, 0.550);
}

TEST(PlotTest, MissingMetricNamesIt) {
  RunData run = ReadRunFolder(testing::TwoSecondRun());
  run.metrics["position"]["wrist"]["y"].erase("rms_cm");
  try {
    WritePlots(run, (testing::ScratchDir() / "plots_bad").string());
    FAIL() << "expected RunFolderError";
  } catch (const RunFolderError& e) {
    EXPECT_NE(std::string(e.what()).find("position.wrist.y.rms_cm"), std::string::npos) << e.what();
  }
}

TEST(PlotTest, BadSizeIsRefused) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  PlotOptions o;
  o.width = 50;
  EXPECT_THROW(WritePlots(run, (testing::ScratchDir() / "p").string(), o), OptionError);
}

}  // namespace
}  // namespace armsim::render
