#include "sim/run.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace armsim::sim {
namespace {

// Whole chain with ideal sensors: the bounds (also the scenarios' expect: entries)
constexpr double kWristIdeal_cm = 0.3;
constexpr double kElbowIdeal_cm = 0.2;
constexpr double kOrientationIdeal_deg = 0.3;

Json WithoutTiming(Json m) {
  m.erase("timing");
  return m;
}

TEST(RunScenario, PaperSquareIdealIsAlmostExact) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"));
  const RunResult run = RunScenario(sc);
  const Json& m = run.metrics;
  EXPECT_LT(m["position"]["wrist"]["rmse_3d_cm"].get<double>(), kWristIdeal_cm);
  EXPECT_LT(m["position"]["elbow"]["rmse_3d_cm"].get<double>(), kElbowIdeal_cm);
  EXPECT_LT(m["orientation"]["upper"]["rmse_deg"].get<double>(), kOrientationIdeal_deg);
  EXPECT_LT(m["orientation"]["fore"]["rmse_deg"].get<double>(), kOrientationIdeal_deg);
  EXPECT_TRUE(m["expect"]["passed"].get<bool>());
  EXPECT_EQ(run.upper.size(), run.truth.size());
  EXPECT_EQ(run.upper.size(), 23u * 25u + 1u);  // 23 s at 25 Hz
  // the IMU stream is what the tracker saw: the file round-trips it exactly
  const std::string csv = ImuCsv(run.upper);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), kImuCsvHeader);
}

TEST(RunScenario, PaperHeadingIsMeasurablyWorse) {
  // eq. (9) without tilt compensation on a pitched arm: a finding, reported in docs/results.md
  const Scenario sc =
      LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"), {"tracker.variant=paper"});
  const RunResult run = RunScenario(sc);
  EXPECT_GT(run.metrics["orientation"]["fore"]["heading_rmse_deg"].get<double>(), 10.0);
  EXPECT_FALSE(run.failures.empty());
}

TEST(RunScenario, DeterministicApartFromTiming) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_elbow_flexion.yaml"));
  const Json a = WithoutTiming(RunScenario(sc).metrics);
  const Json b = WithoutTiming(RunScenario(sc).metrics);
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(RunScenario(sc, 99).metrics["seed"].get<std::uint64_t>(), 99u);
}

TEST(RunScenario, UnreachablePathPointsAtTheMotion) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"),
                                   {"motion.center_m=[0.7, 0, -0.25]"});
  try {
    RunScenario(sc);
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("paper_square.yaml:11:3: motion: wrist_path unreachable"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("out of reach"), std::string::npos) << msg;
  }
}

TEST(CheckExpectations, ReportsValueAndBound) {
  const Json m = {{"position", {{"wrist", {{"rmse_3d_cm", 0.5}}}}}};
  const auto f = CheckExpectations({{"position.wrist.rmse_3d_cm", std::nullopt, 0.3, "x.yaml:3:5"},
                                    {"position.wrist.rmse_3d_cm", 0.1, std::nullopt, "x.yaml:4:5"}},
                                   m);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0], "position.wrist.rmse_3d_cm = 0.5 > max 0.3 (x.yaml:3:5)");
}

}  // namespace
}  // namespace armsim::sim
