#include "sim/run/score_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/external/estimate_csv.h"
#include "sim/io/errors.h"
#include "sim/run/run.h"
#include "test_util.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

// paper_square with the paper variant (a large, non-trivial error) written to a folder, and its
// own estimate as an estimate CSV, every `stride`-th row
struct Fixture {
  std::string dir;
  RunResult run;
  explicit Fixture(const fs::path& scratch) : dir((scratch / "run").string()) {
    const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"),
                                     {"tracker.variant=paper", "motion.laps=1"});
    run = RunScenario(sc);
    WriteRunOutputs(run, dir);
  }
  std::string Estimate(const std::string& name, std::size_t stride) const {
    const std::string path = dir + "/../" + name;
    std::ofstream out(path);
    out << kEstimateHeader << "\n";
    for (std::size_t i = 0; i < run.estimate.size(); i += stride) {
      const tracker::ArmEstimate& e = run.estimate[i];
      out.precision(17);
      out << e.t_s;
      for (const Eigen::Quaterniond* q : {&e.q_world_upper, &e.q_world_fore})
        out << "," << q->w() << "," << q->x() << "," << q->y() << "," << q->z();
      out << "\n";
    }
    return path;
  }
};

void ExpectNear(const Json& a, const Json& b, const std::string& path) {
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      ExpectNear(*it, b.at(it.key()), path + "." + it.key());
  } else {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-12 * (1.0 + std::abs(b.get<double>())))
        << path;
  }
}

class ScoreEstimateTest : public testing::ScratchTest {};

TEST_F(ScoreEstimateTest, ARunsOwnEstimateScoresAsTheRunDid) {
  const Fixture f(dir_);
  ScoreEstimateOptions o;
  o.run_dir = f.dir;
  o.estimate_path = f.Estimate("own.csv", 1);
  o.out_dir = f.dir + "/score";
  const ScoreEstimateResult r = ScoreEstimate(o);
  EXPECT_EQ(r.rows, f.run.estimate.size());
  // the same figures to rounding: the estimate's positions are recomputed from its quaternions
  // as printed (17 digits), so the last bits may differ
  for (const char* block : {"orientation", "position", "angles"})
    ExpectNear(r.score[block], f.run.metrics[block], block);
  EXPECT_EQ(r.score["name"], "own");
  // a run folder for render and plot: metrics.json (with the estimate's blocks) and timeseries.csv
  for (const char* file : {"score.json", "metrics.json", "timeseries.csv"})
    EXPECT_TRUE(fs::is_regular_file(o.out_dir + "/" + file)) << file;
}

TEST_F(ScoreEstimateTest, AnEstimateOfPartOfTheRunIsScoredOnThatPart) {
  const Fixture f(dir_);
  ScoreEstimateOptions o;
  o.run_dir = f.dir;
  o.estimate_path = f.Estimate("every_third.csv", 3);
  o.out_dir = f.dir + "/score3";
  const ScoreEstimateResult r = ScoreEstimate(o);
  EXPECT_EQ(r.rows, (f.run.estimate.size() + 2) / 3);
  EXPECT_EQ(r.score["samples"]["total"], r.rows);
}

TEST_F(ScoreEstimateTest, ATimeWithoutTruthNamesTheLine) {
  const Fixture f(dir_);
  const std::string path = (dir_ / "off_grid.csv").string();
  {
    std::ofstream out(path);
    out << kEstimateHeader << "\n0,1,0,0,0,1,0,0,0\n0.02,1,0,0,0,1,0,0,0\n";
  }
  ScoreEstimateOptions o;
  o.run_dir = f.dir;
  o.estimate_path = path;
  o.out_dir = f.dir + "/bad";
  try {
    ScoreEstimate(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3: t_s = 0.02 has no truth sample", 0), 0u)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out_dir + "/score.json"));  // nothing half-written
}

}  // namespace
}  // namespace armsim::sim
