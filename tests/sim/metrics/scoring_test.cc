#include "sim/metrics/scoring.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/metrics/metric_catalogue.h"

namespace armsim::sim {
namespace {

constexpr double kTol = 1e-12;

TEST(AxisStats, ClosedForm) {
  const AxisStats s = AxisStatsOf({1.0, -1.0, 3.0, -3.0});
  EXPECT_NEAR(s.mean_abs_cm, 2.0, kTol);
  EXPECT_NEAR(s.std_cm, std::sqrt(5.0), kTol);  // mean 0: std = rms
  EXPECT_NEAR(s.rms_cm, std::sqrt(5.0), kTol);
  const AxisStats c = AxisStatsOf({2.0, 2.0});
  EXPECT_NEAR(c.std_cm, 0.0, kTol);
  EXPECT_NEAR(c.rms_cm, 2.0, kTol);
}

TEST(AxisStats, RunningStdHoldsAgainstALargeOffset) {
  // a 1 m offset with a 10 µm spread: sum-of-squares would lose the spread to cancellation;
  // Welford's update keeps it to ~1e-9 relative
  AxisAccumulator a;
  std::vector<double> e;
  for (int i = 0; i < 10000; ++i) e.push_back(100.0 + ((i % 2) ? 1e-3 : -1e-3));
  for (double x : e) a.Add(x);
  EXPECT_NEAR(a.Stats().std_cm, 1e-3, 1e-12);
  EXPECT_NEAR(a.Stats().mean_abs_cm, 100.0, 1e-9);
  EXPECT_EQ(a.Stats().std_cm, AxisStatsOf(e).std_cm);
  EXPECT_EQ(AxisAccumulator().Stats().rms_cm, 0.0);  // no samples: zeros
}

TEST(SlopeAccumulator, LineGivesItsSlopePerMinute) {
  SlopeAccumulator s;
  EXPECT_EQ(s.PerMinute(), 0.0);
  s.Add(0.0, 1.0);
  EXPECT_EQ(s.PerMinute(), 0.0);  // one point has no slope
  for (int i = 1; i <= 100; ++i) s.Add(0.1 * i, 1.0 + 2.0 * 0.1 * i);
  EXPECT_NEAR(s.PerMinute(), 120.0, 1e-9);  // 2 per second
}

std::vector<TruthSample> Truth(int n) {
  std::vector<TruthSample> v(n);
  for (int i = 0; i < n; ++i) {
    v[i].t_s = i * 0.04;
    v[i].q_world_upper = v[i].q_world_fore = v[i].q_world_imu_upper = v[i].q_world_imu_fore =
        Eigen::Quaterniond::Identity();
    v[i].elbow_m = Eigen::Vector3d(0.3, 0, 0);
    v[i].wrist_m = Eigen::Vector3d(0.6, 0, 0);
  }
  return v;
}

TEST(Score, KnownOffsets) {
  const auto truth = Truth(50);
  std::vector<tracker::ArmEstimate> est(50);
  for (int i = 0; i < 50; ++i) {
    est[i].t_s = truth[i].t_s;
    // upper 2° heading error (about the vertical), fore exact; wrist 1 cm off in y
    est[i].q_world_upper =
        Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * M_PI / 180, Eigen::Vector3d::UnitZ()));
    est[i].q_world_fore = Eigen::Quaterniond::Identity();
    est[i].pose.elbow_m = truth[i].elbow_m;
    est[i].pose.wrist_m = truth[i].wrist_m + Eigen::Vector3d(0, 0.01, 0);
  }
  const Json j = Score(truth, est, 0.0);
  EXPECT_NEAR(j["orientation"]["upper"]["rmse_deg"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["orientation"]["upper"]["heading_rmse_deg"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["orientation"]["upper"]["inclination_rmse_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["orientation"]["fore"]["max_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["position"]["wrist"]["y"]["mean_abs_cm"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["position"]["wrist"]["y"]["std_cm"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["position"]["wrist"]["rmse_3d_cm"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["position"]["wrist"]["drift_cm_per_min"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["position"]["elbow"]["max_3d_cm"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["samples"]["scored"].get<int>(), 50);
  // warm-up leaves samples out
  EXPECT_EQ(Score(truth, est, 1.0)["samples"]["scored"].get<int>(), 25);
  // pair by pair gives Score's blocks exactly
  ScoreAccumulator acc(1.0);
  for (int i = 0; i < 50; ++i) acc.Add(truth[i], est[i]);
  EXPECT_EQ(acc.Result().dump(), Score(truth, est, 1.0).dump());
  est[3].t_s += 0.01;  // a pair whose times differ
  EXPECT_THROW(ScoreAccumulator(0.0).Add(truth[3], est[3]), std::invalid_argument);
}

// the relative orientation: a common heading error on both segments is no error of the joint;
// a 3° error of the forearm alone about any axis is 3° of it
TEST(Score, RelativeOrientationIgnoresACommonHeading) {
  const auto truth = Truth(20);
  std::vector<tracker::ArmEstimate> est(20);
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < 20; ++i) {
    est[i].t_s = truth[i].t_s;
    est[i].q_world_upper = yaw * truth[i].q_world_upper;
    est[i].q_world_fore = yaw * truth[i].q_world_fore;
  }
  Json j = Score(truth, est, 0.0);
  EXPECT_NEAR(j["orientation"]["upper"]["heading_rmse_deg"].get<double>(), 0.7 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(j["orientation"]["relative"]["rmse_deg"].get<double>(), 0.0, 1e-6);
  const Eigen::Quaterniond tilt(
      Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d(1, 2, 2).normalized()));
  for (int i = 0; i < 20; ++i) est[i].q_world_fore = yaw * truth[i].q_world_fore * tilt;
  j = Score(truth, est, 0.0);
  EXPECT_NEAR(j["orientation"]["relative"]["rmse_deg"].get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(j["orientation"]["relative"]["mean_abs_deg"].get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(j["orientation"]["relative"]["max_deg"].get<double>(), 3.0, 1e-6);
  EXPECT_TRUE(IsKnownMetric("orientation.relative.mean_abs_deg"));
}

TEST(Score, MismatchedSeriesThrow) {
  EXPECT_THROW(Score(Truth(3), std::vector<tracker::ArmEstimate>(2), 0.0), std::invalid_argument);
}

TEST(MetricPaths, HoldTheDocumentedKeys) {
  for (const char* k :
       {"orientation.upper.rmse_deg", "orientation.fore.heading_rmse_deg",
        "orientation.fore.inclination_rmse_deg", "orientation.upper.max_deg",
        "position.elbow.x.mean_abs_cm", "position.wrist.z.std_cm", "position.wrist.y.rms_cm",
        "position.elbow.rmse_3d_cm", "position.wrist.max_3d_cm", "angles.flexion_rmse_deg",
        "angles.pronation_rmse_deg", "timing.wall_s", "timing.simulated_s"})
    EXPECT_TRUE(IsKnownMetric(k)) << k;
  EXPECT_FALSE(IsKnownMetric("position.wrist"));  // a block, not a number
  EXPECT_FALSE(IsKnownMetric("nonsense"));
}

TEST(FindMetric, WalksDottedPaths) {
  const Json j = {{"a", {{"b", 1.5}, {"c", "text"}}}};
  ASSERT_NE(FindMetric(j, "a.b"), nullptr);
  EXPECT_EQ(FindMetric(j, "a.b")->get<double>(), 1.5);
  EXPECT_EQ(FindMetric(j, "a.c"), nullptr);
  EXPECT_EQ(FindMetric(j, "a.b.c"), nullptr);
}

}  // namespace
}  // namespace armsim::sim
