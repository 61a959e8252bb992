// RunSeedStudy (sim/run/seed_study.h): one scenario over consecutive seeds — the files it writes
// (seeds.md, seeds.json, seeds/seed_<k>.json), the progress calls, and the median / worst / best
// of each metric in seeds.json. The paper's square, shortened to one lap, keeps it fast.
#include "sim/run/seed_study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

constexpr std::uint64_t kFirstSeed = 3;
constexpr int kCount = 2;

struct Call {
  std::uint64_t seed;
  int index, count;
};

/// One study for the whole suite (two runs of the one-lap square), in a scratch folder removed
/// afterwards; the tests read what it returned and wrote.
class SeedStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("armsim_seeds_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    calls_ = new std::vector<Call>;
    SeedStudyOptions o;
    o.out_dir = (*dir_ / "study").string();  // created by the study
    o.first_seed = kFirstSeed;
    o.count = kCount;
    o.progress = [](std::uint64_t seed, int index, int count) {
      calls_->push_back({seed, index, count});
    };
    const Scenario sc =
        LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"), {"motion.laps=1"});
    study_ = new SeedStudy(RunSeedStudy(sc, o));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete calls_;
    delete study_;
  }
  static fs::path Out() { return *dir_ / "study"; }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static double WristOf(const std::string& seed_file) {
    const nlohmann::json m = nlohmann::json::parse(Read(Out() / "seeds" / seed_file));
    return m["position"]["wrist"]["rmse_3d_cm"].get<double>();
  }
  // a study that threw in SetUpTestSuite (reported there) leaves nothing to read
  void SetUp() override { ASSERT_NE(study_, nullptr) << "the seed study did not run"; }
  static fs::path* dir_;
  static std::vector<Call>* calls_;
  static SeedStudy* study_;
};
fs::path* SeedStudyTest::dir_ = nullptr;
std::vector<Call>* SeedStudyTest::calls_ = nullptr;
SeedStudy* SeedStudyTest::study_ = nullptr;

TEST_F(SeedStudyTest, ProgressIsCalledOncePerSeedInOrder) {
  ASSERT_EQ(calls_->size(), 2u);
  EXPECT_EQ((*calls_)[0].seed, 3u);
  EXPECT_EQ((*calls_)[0].index, 0);
  EXPECT_EQ((*calls_)[1].seed, 4u);
  EXPECT_EQ((*calls_)[1].index, 1);
  EXPECT_EQ((*calls_)[0].count, kCount);
  EXPECT_EQ((*calls_)[1].count, kCount);
}

TEST_F(SeedStudyTest, WritesTheStudysFiles) {
  EXPECT_TRUE(fs::is_regular_file(Out() / "seeds.md"));
  EXPECT_TRUE(fs::is_regular_file(Out() / "seeds.json"));
  EXPECT_TRUE(fs::is_regular_file(Out() / "seeds" / "seed_3.json"));
  EXPECT_TRUE(fs::is_regular_file(Out() / "seeds" / "seed_4.json"));
  EXPECT_FALSE(fs::exists(Out() / "seeds" / "seed_5.json"));
  EXPECT_FALSE(fs::exists(Out() / "seeds" / "seed_2.json"));
  // each seed's file is that run's metrics.json
  const nlohmann::json seed3 = nlohmann::json::parse(Read(Out() / "seeds" / "seed_3.json"));
  ASSERT_TRUE(seed3.contains("position"));
  EXPECT_TRUE(seed3["position"]["wrist"]["rmse_3d_cm"].is_number());
}

TEST_F(SeedStudyTest, MarkdownIsTitledWithTheScenarioAndSeeds) {
  EXPECT_EQ(Read(Out() / "seeds.md"), study_->markdown);
  EXPECT_EQ(study_->markdown.rfind("# paper_square over 2 seeds (3…4): median / worst\n", 0), 0u)
      << study_->markdown;
  EXPECT_NE(study_->markdown.find("| wrist RMSE cm |"), std::string::npos) << study_->markdown;
}

TEST_F(SeedStudyTest, SummaryHasTheSeedsAndEachMetricsSpread) {
  const nlohmann::json j = nlohmann::json::parse(Read(Out() / "seeds.json"));
  EXPECT_EQ(j["scenario"].get<std::string>(), "paper_square");
  EXPECT_EQ(j["seeds"]["first"].get<std::uint64_t>(), kFirstSeed);
  EXPECT_EQ(j["seeds"]["count"].get<int>(), kCount);

  ASSERT_TRUE(j.contains("metrics"));
  ASSERT_TRUE(j["metrics"].contains("position.wrist.rmse_3d_cm")) << j["metrics"].dump();
  const nlohmann::json& w = j["metrics"]["position.wrist.rmse_3d_cm"];
  const double median = w["median"].get<double>();
  const double worst = w["worst"].get<double>();
  const double best = w["best"].get<double>();
  EXPECT_LE(best, median);
  EXPECT_LE(median, worst);
  EXPECT_GT(best, 0.0);  // a tracker is never exact to the last bit

  // with two seeds the median is the mean of the two runs' values (JSON numbers round-trip;
  // EXPECT_DOUBLE_EQ's 4 ulp cover the mean's rounding)
  const double w3 = WristOf("seed_3.json"), w4 = WristOf("seed_4.json");
  EXPECT_DOUBLE_EQ(median, 0.5 * (w3 + w4));
  EXPECT_DOUBLE_EQ(worst, std::max(w3, w4));
  EXPECT_DOUBLE_EQ(best, std::min(w3, w4));
}

TEST_F(SeedStudyTest, ExpectationVerdictAgreesWithTheReturnedFailures) {
  const nlohmann::json j = nlohmann::json::parse(Read(Out() / "seeds.json"));
  EXPECT_EQ(j["expect"]["passed"].get<bool>(), study_->failures.empty());
  EXPECT_EQ(j["expect"]["failures"].size(), study_->failures.size());
  for (const std::string& f : study_->failures) EXPECT_EQ(f.rfind("seed ", 0), 0u) << f;
}

}  // namespace
}  // namespace armsim::sim
