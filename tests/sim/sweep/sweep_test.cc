#include "sim/sweep/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "sim/io/atomic_file.h"
#include "sim/sweep/sweep_results.h"
#include "test_util.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

/// A scratch folder per test, removed afterwards.
class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("armsim_sweep_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Sweep(const std::string& body) {
    return Write("s.yaml",
                 "base: " + testing::SourcePath("scenarios/paper_square.yaml") + "\n" + body);
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string ErrorOf(const std::string& body) {
    try {
      LoadSweep(Sweep(body));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(SweepTest, GridIsCartesianLastAxisFastest) {
  const SweepSpec s =
      LoadSweep(Sweep("axes:\n"
                      "  - {key: motion.side_m, values: [0.2, 0.25, 0.3]}\n"
                      "  - {key: motion.laps, values: [1, 2]}\n"
                      "repeats: 4\n"));
  EXPECT_EQ(s.PointCount(), 6u);
  EXPECT_EQ(s.RunCount(), 24u);
  EXPECT_EQ(s.PointIndices(0), (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(s.PointIndices(1), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(s.PointIndices(5), (std::vector<std::size_t>{2, 1}));
  const SweepRun r = ExpandRun(s, 4 * 3 + 2);  // point 3, repeat 2
  EXPECT_EQ(r.point, 3u);
  EXPECT_EQ(r.repeat, 2);
  EXPECT_EQ(r.values, (std::vector<std::string>{"0.25", "2"}));
  EXPECT_EQ(r.overrides, (std::vector<std::string>{"motion.side_m=0.25", "motion.laps=2"}));
}

// labels name an axis's values in the tables; the runs still set the values; a wrong count, an
// empty or repeated label is refused; labels change the fingerprint, and no labels leave it as it
// was
TEST_F(SweepTest, LabelsNameValuesInTheTablesOnly) {
  const SweepSpec s = LoadSweep(
      Sweep("axes:\n"
            "  - {keys: [imu.upper, imu.fore], labels: [ideal, noisy],\n"
            "     values: [{rate_hz: 25}, {rate_hz: 25, gyro: {noise_density: 1.0e-3}}]}\n"));
  const SweepRun r = ExpandRun(s, 1);
  EXPECT_EQ(r.values, (std::vector<std::string>{"noisy"}));
  EXPECT_EQ(r.overrides,
            (std::vector<std::string>{"imu.upper={rate_hz: 25, gyro: {noise_density: 1.0e-3}}",
                                      "imu.fore={rate_hz: 25, gyro: {noise_density: 1.0e-3}}"}));
  EXPECT_NE(ErrorOf("axes:\n  - {key: motion.laps, values: [1, 2], labels: [one]}\n")
                .find("axes[0].labels: expected a list of 2 labels, one per value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes:\n  - {key: motion.laps, values: [1, 2], labels: [a, a]}\n")
                .find("axes[0].labels[1]: repeats label 'a'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes:\n  - {key: motion.laps, values: [1, 2], labels: [a, '']}\n")
                .find("axes[0].labels[1]: must be non-empty"),
            std::string::npos);
  const std::string plain =
      SweepFingerprint(LoadSweep(Sweep("axes:\n  - {key: motion.laps, values: [1, 2]}\n")));
  const std::string named = SweepFingerprint(
      LoadSweep(Sweep("axes:\n  - {key: motion.laps, values: [1, 2], labels: [one, two]}\n")));
  EXPECT_NE(plain, named);
}

TEST_F(SweepTest, ZipAdvancesAxesTogether) {
  const SweepSpec s = LoadSweep(
      Sweep("axes:\n"
            "  - {key: motion.side_m, values: [0.2, 0.25]}\n"
            "  - {keys: [imu.upper.rate_hz, imu.fore.rate_hz], name: rate, values: [25, 50]}\n"
            "mode: zip\n"));
  EXPECT_EQ(s.PointCount(), 2u);
  const SweepRun r = ExpandRun(s, 1);
  EXPECT_EQ(r.overrides, (std::vector<std::string>{"motion.side_m=0.25", "imu.upper.rate_hz=50",
                                                   "imu.fore.rate_hz=50"}));
  EXPECT_EQ(s.axes[1].name, "rate");
}

TEST_F(SweepTest, RangesHitTheirEndsExactly) {
  const SweepSpec s =
      LoadSweep(Sweep("axes:\n"
                      "  - {key: motion.side_m, linspace: {from: 0.1, to: 0.3, num: 5}}\n"
                      "  - {key: imu.upper.rate_hz, logspace: {from: 10, to: 1000, num: 3}}\n"));
  EXPECT_EQ(s.axes[0].values.front(), "0.1");
  EXPECT_EQ(s.axes[0].values.back(), "0.3");
  EXPECT_EQ(s.axes[0].values[2], FormatDouble(0.2));
  EXPECT_FALSE(s.axes[0].log);
  EXPECT_TRUE(s.axes[1].log);
  EXPECT_EQ(s.axes[1].values, (std::vector<std::string>{"10", "100", "1000"}));
}

TEST_F(SweepTest, RunSeedsDependOnSweepSeedAndIndexOnly) {
  std::set<std::uint64_t> seen;
  for (std::size_t k = 0; k < 1000; ++k) {
    const std::uint64_t s = RunSeed(7, k);
    EXPECT_LT(s, std::uint64_t{1} << 53);
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_EQ(RunSeed(7, 12), RunSeed(7, 12));
  EXPECT_NE(RunSeed(7, 12), RunSeed(8, 12));
}

TEST_F(SweepTest, BadFilesNameFileLineAndKey) {
  EXPECT_NE(ErrorOf("axes: [{key: motion.side_m, values: []}]\n").find("s.yaml:2:"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes: [{key: motion.side_m, values: []}]\n").find("values: is empty"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes: [{key: motion.side_m, values: [1]}]\nrepeats: 0\n")
                .find("s.yaml:3:10: repeats"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes: [{key: imu.upper.gyro.nois, values: [1]}]\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("axes: [{key: motion.side_m, name: a, values: [0.2]}, {key: motion.side_m, "
                    "name: b, values: [1]}]\n")
                .find("on two axes"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("axes: [{key: motion.side_m, values: [0.2]}]\nvariants: [{name: a, tracker: {}}, "
              "{name: a, tracker: {}}]\n")
          .find("duplicate variant"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf("axes: [{key: motion.side_m, values: [0.2]}]\nplot: {metrics: [nosuch.metric]}\n")
          .find("unknown metric"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf("axes: [{key: motion.side_m, values: [0.2], linspace: {from: 0, to: 1, num: 2}}]\n")
          .find("exactly one of values, linspace or logspace"),
      std::string::npos);
}

TEST_F(SweepTest, VariantsBecomeTrackerAndCompareOnTheSameSignals) {
  const SweepSpec s = LoadSweep(
      Sweep("axes: [{key: motion.laps, values: [1]}]\n"
            "variants:\n"
            "  - {name: paper, tracker: {variant: paper}}\n"
            "  - {name: ours, tracker: {variant: armsim, constraints: {mode: project}}}\n"));
  const Scenario sc = SweepScenario(s, ExpandRun(s, 0));
  EXPECT_EQ(sc.tracker.variant, "paper");
  ASSERT_EQ(sc.compare.size(), 1u);
  EXPECT_EQ(sc.compare[0].name, "ours");
  EXPECT_EQ(sc.compare[0].tracker.variant, "armsim");
  EXPECT_TRUE(sc.expect.empty());  // the base's bounds are not the sweep's
  EXPECT_EQ(sc.seed, RunSeed(1, 0));
  EXPECT_EQ(s.VariantNames(), (std::vector<std::string>{"paper", "ours"}));
}

TEST_F(SweepTest, FingerprintFollowsWhatDecidesTheResults) {
  const std::string a =
      SweepFingerprint(LoadSweep(Sweep("axes: [{key: motion.laps, values: [1]}]\n")));
  const std::string b =
      SweepFingerprint(LoadSweep(Sweep("axes: [{key: motion.laps, values: [1]}]\nseed: 2\n")));
  const std::string c =
      SweepFingerprint(LoadSweep(Sweep("axes: [{key: motion.laps, values: [2]}]\n")));
  const std::string a2 =
      SweepFingerprint(LoadSweep(Sweep("# a comment\naxes: [{key: motion.laps, values: [1]}]\n")));
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a, a2);
}

TEST(SweepStats, PercentilesAreType7) {
  const RepeatStats s = StatsOf({4.0, 1.0, 3.0, 2.0, NAN});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p25, 1.75);
  EXPECT_DOUBLE_EQ(s.p75, 3.25);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(StatsOf({5.0}).std, 0.0);
  EXPECT_TRUE(std::isnan(StatsOf({}).mean));
}

TEST(SweepFlatten, KeepsNumbersDropsTimingSeedAndArrays) {
  const Json m = Json::parse(
      R"({"seed": 3, "a": {"b": 1.5, "c": true, "s": "x", "v": [1, 2]}, "timing": {"wall_s": 2},
          "expect": {"passed": true}, "n": null})");
  const Json f = FlattenMetrics(m);
  EXPECT_EQ(f.dump(), R"({"a.b":1.5,"a.c":1,"n":null})");
}

TEST_F(SweepTest, JournalDropsAHalfWrittenLastLine) {
  {
    SweepJournal j(dir_.string());
    SweepRecord r;
    r.index = 4;
    r.status = "ok";
    r.variants.emplace_back("scenario", Json{{"x", 1.0}});
    j.Append(r);
  }
  std::ofstream(dir_ / "journal.jsonl", std::ios::app) << R"({"run": 9, "status": "o)";
  SweepJournal j(dir_.string());
  EXPECT_EQ(j.done(), (std::set<std::size_t>{4}));
  const std::string text = Read(dir_ / "journal.jsonl");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_EQ(text.back(), '\n');
}

TEST_F(SweepTest, TablesDoNotDependOnTheOrderRunsFinished) {
  const SweepSpec s =
      LoadSweep(Sweep("axes: [{key: motion.laps, values: [1, 2, 3]}]\nrepeats: 3\n"));
  std::vector<SweepRecord> recs;
  for (std::size_t k = 0; k < s.RunCount(); ++k) {
    SweepRecord r;
    r.index = k;
    r.status = k == 4 ? "failed" : "ok";
    if (k == 4)
      r.message = "unreachable, \"quoted\"";
    else
      r.variants.emplace_back("scenario",
                              Json{{"position.wrist.rmse_3d_cm", 0.1 * double(k)}, {"m", 1}});
    r.wall_s = double(k);  // differs between runs: must not reach the tables
    recs.push_back(r);
  }
  std::vector<std::string> csv;
  for (int order = 0; order < 2; ++order) {
    const fs::path d = dir_ / ("o" + std::to_string(order));
    fs::create_directories(d);
    if (order == 1) std::shuffle(recs.begin(), recs.end(), std::mt19937(3));
    {
      SweepJournal j(d.string());
      for (const auto& r : recs) j.Append(r);
    }
    const SweepTally t = WriteSweepTables(s, {d.string()}, Shard{}, d.string());
    EXPECT_EQ(t.ok, 8u);
    EXPECT_EQ(t.failed, 1u);
    EXPECT_EQ(t.missing_count, 0u);
    csv.push_back(Read(d / "results.csv") + Read(d / "summary.csv"));
  }
  EXPECT_EQ(csv[0], csv[1]);
  EXPECT_NE(csv[0].find("4,1,1," + std::to_string(RunSeed(1, 4)) +
                        ",2,scenario,failed,\"unreachable, \"\"quoted\"\"\",,"),
            std::string::npos);
  // point 0: runs 0, 1, 2 → 0, 0.1, 0.2: mean 0.1, std 0.1, median 0.1, p95 0.19
  const std::string point0 = "\n0,1,scenario,3,0,";
  const auto at = csv[0].find(point0);
  ASSERT_NE(at, std::string::npos);
  std::stringstream row(
      csv[0].substr(at + point0.size(), csv[0].find('\n', at + 1) - at - point0.size()));
  std::vector<double> v;
  for (std::string f; std::getline(row, f, ',');) v.push_back(std::stod(f));
  ASSERT_GE(v.size(), 4u);
  EXPECT_NEAR(v[0], 0.1, 1e-15);
  EXPECT_NEAR(v[1], 0.1, 1e-15);
  EXPECT_NEAR(v[2], 0.1, 1e-15);
  EXPECT_NEAR(v[3], 0.19, 1e-15);
}

TEST_F(SweepTest, ShardsSplitRunsRoundRobin) {
  const Shard s{2, 3};
  EXPECT_TRUE(s.Holds(1));
  EXPECT_TRUE(s.Holds(4));
  EXPECT_FALSE(s.Holds(0));
  EXPECT_EQ(s.RunsOf(10), 3u);  // 1, 4, 7
  EXPECT_EQ((Shard{1, 3}).RunsOf(10), 4u);
}

TEST_F(SweepTest, PlanRoundTripsAndRefusesAnotherSweep) {
  const SweepSpec s =
      LoadSweep(Sweep("axes: [{key: motion.laps, logspace: {from: 1, to: 4, num: 3}}]\n"));
  WriteOrCheckPlan(s, dir_.string(), Shard{2, 5});
  const SweepPlan p = ReadPlan(dir_.string());
  EXPECT_EQ(p.fingerprint, SweepFingerprint(s));
  EXPECT_EQ(p.shard.index, 2);
  EXPECT_EQ(p.spec.axes[0].values, s.axes[0].values);
  EXPECT_TRUE(p.spec.axes[0].log);
  EXPECT_NO_THROW(WriteOrCheckPlan(s, dir_.string(), Shard{2, 5}));
  EXPECT_THROW(WriteOrCheckPlan(s, dir_.string(), Shard{1, 5}), ScenarioError);
  const SweepSpec other = LoadSweep(Sweep("axes: [{key: motion.laps, values: [2]}]\n"));
  EXPECT_THROW(WriteOrCheckPlan(other, dir_.string(), Shard{2, 5}), ScenarioError);
}

}  // namespace
}  // namespace armsim::sim
