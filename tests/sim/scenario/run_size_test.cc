#include "sim/scenario/run_size.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../test_util.h"
#include "sim/motion/motion_builder.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

// The size is computed from the spec, before anything is built: it must be the length of the
// motion that is then built, for every kind (each shipped scenario, with its posture).
TEST(RunSize, DurationIsTheBuiltMotionsForEveryShippedScenario) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(testing::SourcePath("scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    const Scenario sc = LoadScenario(e.path().string());
    SCOPED_TRACE(sc.name);
    const ModelPtr model = LoadModel(sc.model);  // the arm, or the hinge chain
    const auto motion = BuildMotion(model.get(), sc.motion, sc.calibration_posture);
    EXPECT_NEAR(EstimateRunSize(sc).simulated_s, motion->duration_s(), 1e-9);
    ++n;
  }
  EXPECT_GE(n, 10);
}

TEST(RunSize, CountsGrowWithTheRunAndTheRates) {
  const Scenario sc = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"));
  const RunSize z = EstimateRunSize(sc);
  EXPECT_DOUBLE_EQ(z.steps, z.simulated_s * sc.internal_rate_hz + 1.0);
  EXPECT_DOUBLE_EQ(z.samples, z.simulated_s * (sc.upper.rate_hz + sc.fore.rate_hz) + 2.0);
  const Scenario twice = LoadScenario(testing::SourcePath("scenarios/paper_square.yaml"),
                                      {"imu.upper.rate_hz=100", "imu.fore.rate_hz=100"});
  EXPECT_GT(EstimateRunSize(twice).output_bytes, 3.0 * z.output_bytes);
  EXPECT_NO_THROW(CheckRunSize(sc));
}

// The reproductions: values inside each key's range whose run no machine could hold.
TEST(RunSize, RunsOverTheLimitsAreRefusedAtTheMotionBlock) {
  const std::string sq = testing::SourcePath("scenarios/paper_square.yaml");
  for (const char* set :
       {"motion.hold_start_s=3e6", "motion.laps=1000000000", "motion.lap_time_s=1e9"}) {
    SCOPED_TRACE(set);
    const Scenario sc = LoadScenario(sq, {set});
    try {
      CheckRunSize(sc);
      FAIL() << "not refused";
    } catch (const ScenarioError& e) {
      EXPECT_TRUE(testing::Contains(e.what(), "paper_square.yaml:")) << e.what();
      EXPECT_TRUE(testing::Contains(e.what(), ": motion: the run would simulate")) << e.what();
      EXPECT_TRUE(testing::Contains(e.what(), "--max-duration")) << e.what();
    }
  }
  const Scenario knots = LoadScenario(sq, {"motion.ik_rate_hz=10000", "motion.laps=1400"});
  try {
    CheckRunSize(knots, RunLimits{1e9, 4e9});
    FAIL() << "not refused";
  } catch (const ScenarioError& e) {
    EXPECT_TRUE(testing::Contains(e.what(), ": motion: the run would need about")) << e.what();
  }
  RunLimits lax;
  lax.max_duration_s = 4e9;
  lax.max_memory_bytes = 1e18;
  EXPECT_NO_THROW(CheckRunSize(LoadScenario(sq, {"motion.lap_time_s=1e9"}), lax));
}

TEST(RunSize, FormatBytes) {
  EXPECT_EQ(FormatBytes(512), "512 B");
  EXPECT_EQ(FormatBytes(610600), "610.6 kB");
  EXPECT_EQ(FormatBytes(4.3e9), "4.3 GB");
  EXPECT_EQ(FormatBytes(2e21), "2e+06 PB");
}

}  // namespace
}  // namespace armsim::sim
