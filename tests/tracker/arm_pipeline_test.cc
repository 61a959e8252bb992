#include "tracker/arm_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kFieldNorth_uT = 27.6;
constexpr double kFieldDown_uT = 44.1;
constexpr double kDt_s = 0.04;  // 25 Hz, the paper's rate

constexpr double kAngleTol_rad = 1e-10;   // ideal signals through filter and slerp
constexpr double kPositionTol_m = 1e-10;  // the same, times 0.3 m lever arms

EulerKfParams& Kf(SegmentFilterParams& s) { return std::get<EulerKfParams>(s); }
QuatFilterParams& Quat(SegmentFilterParams& s) { return std::get<QuatFilterParams>(s); }
// both segments on the quaternion filter, at its defaults
void UseQuat(ArmTrackerParams& p) { p.upper = p.fore = QuatFilterParams{}; }

ImuSample IdealSample(const Eigen::Quaterniond& q_world_sensor, double t_s,
                      const Eigen::Vector3d& gyr_radps = Eigen::Vector3d::Zero()) {
  const Eigen::Quaterniond q_sensor_world = q_world_sensor.normalized().conjugate();
  ImuSample s;
  s.t_s = t_s;
  s.gyr_radps = gyr_radps;
  s.acc_mps2 = q_sensor_world * Eigen::Vector3d(0.0, 0.0, -kGravity_mps2);
  s.mag_uT = q_sensor_world * Eigen::Vector3d(kFieldNorth_uT, 0.0, kFieldDown_uT);
  return s;
}

std::vector<ImuSample> StaticStream(const Eigen::Quaterniond& q, int n, double t0_s = 0.0) {
  std::vector<ImuSample> stream;
  for (int k = 0; k < n; ++k) stream.push_back(IdealSample(q, t0_s + k * kDt_s));
  return stream;
}

::testing::AssertionResult VectorNear(const Eigen::Vector3d& actual,
                                      const Eigen::Vector3d& expected, double tol) {
  if ((actual - expected).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "(" << actual.transpose() << ") vs (" << expected.transpose() << "), tol " << tol;
}

TEST(TrackArmTest, StaticStreamsGiveThePose) {
  const Eigen::Quaterniond q_world_upper = QuatFromEuler({0.2, -0.5, 2.0});
  ElbowAngles elbow;
  elbow.flexion_rad = 70.0 * kRadPerDeg;
  elbow.carrying_rad = 5.0 * kRadPerDeg;
  elbow.pronation_rad = -30.0 * kRadPerDeg;
  const Eigen::Quaterniond q_world_fore = q_world_upper * QuatUpperFore(elbow);
  const ArmTrackerParams params;

  const std::vector<ArmEstimate> out =
      TrackArm(StaticStream(q_world_upper, 50), StaticStream(q_world_fore, 50), params);
  ASSERT_EQ(out.size(), 50u);
  const ArmPose truth = ForwardKinematics(q_world_upper, q_world_fore, params.geometry);
  for (const ArmEstimate& e : out) {
    EXPECT_LE(e.q_world_upper.angularDistance(q_world_upper), kAngleTol_rad);
    EXPECT_LE(e.q_world_fore.angularDistance(q_world_fore), kAngleTol_rad);
    EXPECT_TRUE(VectorNear(e.pose.elbow_m, truth.elbow_m, kPositionTol_m));
    EXPECT_TRUE(VectorNear(e.pose.wrist_m, truth.wrist_m, kPositionTol_m));
    EXPECT_NEAR(e.angles.flexion_rad, elbow.flexion_rad, kAngleTol_rad);
    EXPECT_NEAR(e.angles.carrying_rad, elbow.carrying_rad, kAngleTol_rad);
    EXPECT_NEAR(e.angles.pronation_rad, elbow.pronation_rad, kAngleTol_rad);
  }
  EXPECT_EQ(out.front().t_s, 0.0);
  EXPECT_EQ(out.back().t_s, 49 * kDt_s);
}

TEST(TrackArmTest, EqualTimestampsPairExactly) {
  const Eigen::Vector3d w_radps(0.3, -0.6, 1.0);
  const Eigen::Quaterniond q0 = QuatFromEuler({0.1, 0.3, -1.0});
  std::vector<ImuSample> fore;
  for (int k = 0; k < 40; ++k) {
    const double t_s = k * kDt_s;
    fore.push_back(IdealSample(q0 * QuatFromRotationVector(w_radps * t_s), t_s, w_radps));
  }
  const ArmTrackerParams params;
  const std::vector<ArmEstimate> out =
      TrackArm(StaticStream(Eigen::Quaterniond::Identity(), 40), fore, params);
  EulerKf reference(std::get<EulerKfParams>(params.fore));
  ASSERT_EQ(out.size(), fore.size());
  for (std::size_t k = 0; k < fore.size(); ++k) {
    reference.Update(fore[k]);
    EXPECT_EQ(out[k].q_world_fore.coeffs(), reference.q_world_sensor().coeffs()) << k;
  }
}

TEST(TrackArmTest, SlerpPairsOffsetTimestamps) {
  // forearm turning at a constant body rate, sampled half a period after the upper arm: slerp
  // between two points of q0·exp(ω·t) is exact, so the paired forearm is the truth at t_upper.
  const Eigen::Vector3d w_radps(0.2, 0.7, -0.9);
  const Eigen::Quaterniond q0 = QuatFromEuler({-0.3, 0.2, 0.8});
  auto fore_truth = [&](double t_s) { return q0 * QuatFromRotationVector(w_radps * t_s); };
  constexpr double kOffset_s = 0.5 * kDt_s;
  std::vector<ImuSample> fore;
  for (int k = 0; k < 50; ++k) {
    const double t_s = kOffset_s + k * kDt_s;
    fore.push_back(IdealSample(fore_truth(t_s), t_s, w_radps));
  }
  // upper samples from before the first to after the last forearm sample
  const std::vector<ImuSample> upper = StaticStream(QuatFromEuler({0.0, 0.4, 0.0}), 52);
  const std::vector<ArmEstimate> out = TrackArm(upper, fore, ArmTrackerParams{});
  ASSERT_EQ(out.size(), upper.size());
  // before the first forearm output: held at the first
  EXPECT_LE(out[0].q_world_fore.angularDistance(fore_truth(kOffset_s)), kAngleTol_rad);
  for (std::size_t k = 1; k < 50; ++k) {
    EXPECT_LE(out[k].q_world_fore.angularDistance(fore_truth(out[k].t_s)), kAngleTol_rad) << k;
  }
  // after the last: held at the last
  const double t_last_s = kOffset_s + 49 * kDt_s;
  EXPECT_LE(out[50].q_world_fore.angularDistance(fore_truth(t_last_s)), kAngleTol_rad);
  EXPECT_LE(out[51].q_world_fore.angularDistance(fore_truth(t_last_s)), kAngleTol_rad);
}

TEST(TrackArmTest, RejectedUpperSampleRepeatsLastEstimate) {
  const Eigen::Quaterniond q = QuatFromEuler({0.1, 0.2, 0.3});
  std::vector<ImuSample> upper = StaticStream(q, 5);
  upper[3].acc_mps2.x() = std::numeric_limits<double>::quiet_NaN();
  const std::vector<ArmEstimate> out = TrackArm(upper, StaticStream(q, 5), ArmTrackerParams{});
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[3].t_s, upper[3].t_s);
  EXPECT_EQ(out[3].q_world_upper.coeffs(), out[2].q_world_upper.coeffs());
  EXPECT_TRUE(out[3].pose.wrist_m.allFinite());
}

TEST(TrackArmTest, EmptyStreams) {
  const std::vector<ImuSample> stream = StaticStream(Eigen::Quaterniond::Identity(), 3);
  EXPECT_THROW(TrackArm(stream, {}, ArmTrackerParams{}), std::invalid_argument);
  // a forearm stream with no usable sample is as good as empty
  std::vector<ImuSample> all_nan = stream;
  for (ImuSample& s : all_nan) s.t_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrackArm(stream, all_nan, ArmTrackerParams{}), std::invalid_argument);
  // no upper samples: nothing to estimate
  EXPECT_TRUE(TrackArm({}, stream, ArmTrackerParams{}).empty());
}

TEST(ArmTrackerParamsTest, ValidatePrefixesTheField) {
  const std::vector<ImuSample> stream = StaticStream(Eigen::Quaterniond::Identity(), 3);
  auto message = [](const ArmTrackerParams& params) -> std::string {
    try {
      params.Validate();
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_EQ(message(ArmTrackerParams{}), "");

  ArmTrackerParams params;
  Kf(params.upper).tilt_noise_rad = -1.0;
  EXPECT_EQ(message(params), "ArmTrackerParams.upper.tilt_noise_rad must be > 0 (got -1)");
  EXPECT_THROW(TrackArm(stream, stream, params), std::invalid_argument);
  try {  // the field travels typed: a caller names its own key without reading the text
    params.Validate();
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.params(), "ArmTrackerParams");
    EXPECT_EQ(e.field(), "upper.tilt_noise_rad");
    EXPECT_EQ(e.leaf(), "tilt_noise_rad");
    EXPECT_EQ(e.requirement(), "must be > 0");
    ASSERT_TRUE(e.got().has_value());
    EXPECT_EQ(*e.got(), -1.0);
  }

  params = ArmTrackerParams{};
  Kf(params.fore).max_gap_s = 0.0;
  EXPECT_EQ(message(params).rfind("ArmTrackerParams.fore.max_gap_s", 0), 0u) << message(params);

  params = ArmTrackerParams{};
  params.geometry.fore_length_m = -0.3;
  EXPECT_EQ(message(params).rfind("ArmTrackerParams.geometry.fore_length_m", 0), 0u)
      << message(params);
  EXPECT_THROW(TrackArm(stream, stream, params), std::invalid_argument);

  params = ArmTrackerParams{};
  params.warm_start_s = 5.0;  // the default filter is EulerKf, which has no warm start
  EXPECT_EQ(message(params).rfind("ArmTrackerParams.warm_start_s needs filter quat", 0), 0u)
      << message(params);
  UseQuat(params);
  EXPECT_EQ(message(params), "");
  params.warm_start_s = -1.0;
  EXPECT_EQ(message(params).rfind("ArmTrackerParams.warm_start_s must be", 0), 0u)
      << message(params);

  params = ArmTrackerParams{};
  params.smoothing_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(params).rfind("ArmTrackerParams.smoothing_s must be", 0), 0u)
      << message(params);
}

// A static pair whose elbow has a 12° third rotation: infeasible with the default ±5° band.
struct InfeasiblePair {
  Eigen::Quaterniond q_world_upper = QuatFromEuler({0.1, -0.3, 1.0});
  ElbowAngles elbow;
  Eigen::Quaterniond q_world_fore;
  InfeasiblePair() {
    elbow.flexion_rad = 60.0 * kRadPerDeg;
    elbow.carrying_rad = 12.0 * kRadPerDeg;
    elbow.pronation_rad = 20.0 * kRadPerDeg;
    q_world_fore = q_world_upper * QuatUpperFore(elbow);
  }
};

TEST(RunArmTrackerTest, RejectHoldsTheLastFeasiblePair) {
  // feasible for 10 samples, then the forearm turns 12° about its carrying axis
  const InfeasiblePair bad;
  ElbowAngles good_elbow = bad.elbow;
  good_elbow.carrying_rad = 0.0;
  const Eigen::Quaterniond q_fore_good = bad.q_world_upper * QuatUpperFore(good_elbow);
  std::vector<ImuSample> fore = StaticStream(q_fore_good, 10);
  for (const ImuSample& s : StaticStream(bad.q_world_fore, 10, 10 * kDt_s)) fore.push_back(s);
  ArmTrackerParams params;
  params.constraint = ConstraintMode::kReject;
  // a filter that follows the accelerometer and magnetometer almost at once
  Kf(params.upper).tilt_noise_rad = Kf(params.fore).tilt_noise_rad = 1e-4;
  Kf(params.upper).heading_noise_rad = Kf(params.fore).heading_noise_rad = 1e-4;
  const ArmTrack track = RunArmTracker(StaticStream(bad.q_world_upper, 20), fore, params);
  ASSERT_EQ(track.estimates.size(), 20u);
  EXPECT_FALSE(track.estimates[5].held);
  EXPECT_TRUE(track.estimates[15].held);
  EXPECT_GT(track.estimates[15].violation_before_rad, 6.0 * kRadPerDeg);
  EXPECT_EQ(track.estimates[15].violation_after_rad, 0.0);
  EXPECT_EQ(track.estimates[15].q_world_fore.coeffs(), track.estimates[9].q_world_fore.coeffs());
  EXPECT_GE(track.held, 9u);
}

TEST(RunArmTrackerTest, ProjectMakesEveryOutputFeasible) {
  const InfeasiblePair bad;
  ArmTrackerParams params;
  params.constraint = ConstraintMode::kProject;
  const ArmTrack track = RunArmTracker(StaticStream(bad.q_world_upper, 20),
                                       StaticStream(bad.q_world_fore, 20), params);
  EXPECT_EQ(track.projected, 20u);
  for (const ArmEstimate& e : track.estimates) {
    EXPECT_GT(e.violation_before_rad, 6.0 * kRadPerDeg);
    EXPECT_LE(e.violation_after_rad, 0.0);
    EXPECT_NEAR(e.angles.carrying_rad, params.ranges.carrying_tol_rad, 1e-9);
  }
}

TEST(RunArmTrackerTest, PseudoMeasurementPullsBothFiltersTowardEq16) {
  const InfeasiblePair bad;
  ArmTrackerParams params;
  UseQuat(params);
  params.constraint = ConstraintMode::kPseudoMeasurement;
  params.pseudo.noise_rad = 0.5 * kRadPerDeg;
  const ArmTrack track = RunArmTracker(StaticStream(bad.q_world_upper, 200),
                                       StaticStream(bad.q_world_fore, 200), params);
  EXPECT_GT(track.pseudo_updates, 100u);
  // the constraint fights the accelerometer and magnetometer of both segments; it must win part
  // of the 12° and never make it worse
  const double carrying_end = std::abs(track.estimates.back().angles.carrying_rad);
  EXPECT_LT(carrying_end, 11.0 * kRadPerDeg);
  for (const ArmEstimate& e : track.estimates) EXPECT_TRUE(e.pose.wrist_m.allFinite());

  params.upper = params.fore = EulerKfParams{};  // the Euler KF has no error state to update
  EXPECT_THROW(params.Validate(), std::invalid_argument);
}

TEST(RunArmTrackerTest, AlignmentRemovesAKnownMounting) {
  // both segments: hanging (segment X down) then forward (Y down), the sensor mounted 8° off
  const Eigen::Quaterniond q_seg_sensor =
      QuatFromRotationVector(Eigen::Vector3d(0.05, -0.10, 0.08));
  const Eigen::Quaterniond q_hang = QuatFromEuler({0.0, -kPi / 2.0, kPi});
  const Eigen::Quaterniond q_forward = QuatFromEuler({kPi / 2.0, 0.0, kPi});  // Y down
  std::vector<ImuSample> stream = StaticStream(q_hang * q_seg_sensor, 60);
  for (const ImuSample& s : StaticStream(q_forward * q_seg_sensor, 120, 60 * kDt_s))
    stream.push_back(s);
  ArmTrackerParams params;
  params.alignment = AlignmentMode::kPosture;
  params.alignment_params.min_static_s = 1.0;
  // the stream jumps between the poses without a gyro rate: let the filter follow at once
  Kf(params.upper).tilt_noise_rad = Kf(params.upper).heading_noise_rad = 1e-4;
  const ArmTrack track = RunArmTracker(stream, stream, params);
  ASSERT_TRUE(track.upper.mounting.valid) << track.upper.mounting.message;
  EXPECT_LT(track.upper.mounting.q_segment_sensor.angularDistance(q_seg_sensor), 1e-6);
  // the output is the segment: forward, palm down
  EXPECT_LT(track.estimates.back().q_world_upper.angularDistance(q_forward), 1e-3);
}

// A moving arm: both segments turn at constant rates from the posture's pose; upper at 25 Hz,
// forearm at 100 Hz with its clock 3 ms late, so the forearm is slerped between its samples.
std::vector<ImuSample> TurningStream(const Eigen::Vector3d& rate_radps, double dt_s, double t0_s,
                                     int n) {
  std::vector<ImuSample> stream;
  const Eigen::Quaterniond q0 = QuatFromEuler({0.3, -0.2, 1.0});
  for (int k = 0; k < n; ++k) {
    const double t = t0_s + k * dt_s;
    stream.push_back(IdealSample(q0 * QuatFromRotationVector(rate_radps * t), t, rate_radps));
  }
  return stream;
}

void ExpectSameEstimates(const std::vector<ArmEstimate>& a, const std::vector<ArmEstimate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t_s, b[k].t_s) << k;
    EXPECT_EQ(a[k].q_world_upper.coeffs(), b[k].q_world_upper.coeffs()) << k;
    EXPECT_EQ(a[k].q_world_fore.coeffs(), b[k].q_world_fore.coeffs()) << k;
    EXPECT_EQ(a[k].pose.wrist_m, b[k].pose.wrist_m) << k;
    EXPECT_EQ(a[k].violation_before_rad, b[k].violation_before_rad) << k;
    EXPECT_EQ(a[k].held, b[k].held) << k;
  }
}

TEST(ArmTrackerTest, StreamingGivesTheBatchEstimatesWithABoundedBacklog) {
  const std::vector<ImuSample> upper = TurningStream({0.0, 0.2, 0.1}, 0.04, 0.0, 1500);
  const std::vector<ImuSample> fore = TurningStream({0.1, -0.3, 0.2}, 0.01, 0.003, 6000);
  ArmTrackerParams none, reject, project, pseudo, smoothed;
  reject.constraint = ConstraintMode::kReject;
  project.constraint = smoothed.constraint = ConstraintMode::kProject;
  for (ArmTrackerParams* p : {&project, &pseudo, &smoothed}) UseQuat(*p);
  pseudo.constraint = ConstraintMode::kPseudoMeasurement;
  pseudo.alignment = AlignmentMode::kPosture;  // no posture in these streams: held, then replayed
  // a warm-started head (off in the armsim variant), then the estimates held for the smoothing
  smoothed.warm_start_s = 2.0;
  smoothed.smoothing_s = 0.15;
  for (const ArmTrackerParams& params : {none, reject, project, pseudo, smoothed}) {
    SCOPED_TRACE(std::string(ToString(params.constraint)) +
                 (params.smoothing_s > 0.0 ? ", warm start and smoothing" : ""));
    const ArmTrack batch = RunArmTracker(upper, fore, params);
    ASSERT_EQ(batch.estimates.size(), upper.size());
    for (std::size_t k = 0; k < upper.size(); ++k) ASSERT_EQ(batch.estimates[k].t_s, upper[k].t_s);
    // a warm start's passes over the head are not counted: each sample once
    EXPECT_EQ(batch.upper.samples, upper.size());
    EXPECT_EQ(batch.fore.samples, fore.size());

    // every forearm sample given first (they wait for the upper arm's time)
    std::vector<ArmEstimate> early;
    ArmTracker t1(params, [&](const ArmEstimate& e) { early.push_back(e); });
    for (const ImuSample& f : fore) t1.AddFore(f);
    for (const ImuSample& u : upper) t1.AddUpper(u);
    t1.Finish();
    ExpectSameEstimates(early, batch.estimates);
    EXPECT_EQ(t1.summary().infeasible, batch.infeasible);
    EXPECT_EQ(t1.summary().upper.samples, batch.upper.samples);

    // interleaved as a recording arrives: estimates come out a sample or two behind the input
    std::vector<ArmEstimate> live;
    ArmTracker t2(params, [&](const ArmEstimate& e) { live.push_back(e); });
    std::size_t next = 0, worst_backlog = 0;
    for (const ImuSample& u : upper) {
      while (next < fore.size() && fore[next].t_s <= u.t_s) t2.AddFore(fore[next++]);
      t2.AddUpper(u);
      if (u.t_s > 16.0) worst_backlog = std::max(worst_backlog, t2.pending());  // past the head
    }
    while (next < fore.size()) t2.AddFore(fore[next++]);
    // smoothing holds each estimate until the upper stream is 3σ past it (0.45 s: 12 samples)
    EXPECT_LE(worst_backlog, params.smoothing_s > 0.0 ? 2u + 12u : 2u);
    if (params.smoothing_s > 0.0) {
      EXPECT_GE(worst_backlog, 12u);
    }
    t2.Finish();
    ExpectSameEstimates(live, batch.estimates);
    EXPECT_THROW(t2.AddUpper(upper[0]), std::logic_error);
  }
}

TEST(ArmTrackerTest, SmoothingTakesOutAWobbleOfTheSensorOnItsSegment) {
  // a still arm whose upper-arm sensor rocks ±3° at 3 Hz about one axis (skin), ideal signals at
  // 100 Hz. The filter follows the sensor, so without smoothing the segment estimate rocks with
  // it; the local quadratic with σ = 0.15 s passes (1 + (ωσ)²/2)·exp(−(ωσ)²/2) = 0.09 of 3 Hz.
  constexpr double kAmplitude_rad = 3.0 * kRadPerDeg, kOmega_radps = 2.0 * kPi * 3.0;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Quaterniond q0 = QuatFromEuler({0.2, -0.4, 0.7});
  std::vector<ImuSample> upper, fore;
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.01 * k, angle = kAmplitude_rad * std::sin(kOmega_radps * t);
    const Eigen::Vector3d rate = axis * kAmplitude_rad * kOmega_radps * std::cos(kOmega_radps * t);
    upper.push_back(IdealSample(q0 * QuatFromRotationVector(axis * angle), t, rate));
    fore.push_back(IdealSample(q0, t));
  }
  ArmTrackerParams params;
  UseQuat(params);
  auto rms_rad = [&](double smoothing_s) {
    params.smoothing_s = smoothing_s;
    const ArmTrack t = RunArmTracker(upper, fore, params);
    double sum = 0.0;
    int n = 0;
    for (const ArmEstimate& e : t.estimates) {
      if (e.t_s < 2.0 || e.t_s > 8.0) continue;  // away from the ends of the record
      sum += std::pow(e.q_world_upper.angularDistance(q0), 2), ++n;
    }
    return std::sqrt(sum / n);
  };
  const double raw = rms_rad(0.0), smoothed = rms_rad(0.15);
  EXPECT_NEAR(raw, kAmplitude_rad / std::sqrt(2.0), 0.05 * kAmplitude_rad);
  EXPECT_LE(smoothed, 0.12 * raw);
}

TEST(ArmTrackerTest, MatchesTheTwoPassTrackerWhenTheUpperArmIsFaster) {
  // The upper arm at 100 Hz, the forearm at 25 Hz 13 ms late: pseudo_measurement rewrites the
  // newest forearm output at each of the four upper samples between two forearm samples, so an
  // estimate may use a forearm output only once a later one exists. The sums were recorded from
  // the two-pass RunArmTracker (all filter outputs first, then the pairs) of commit 2ab7679;
  // emitting one forearm sample too early moves the pseudo_measurement sum by 1.8.
  const std::vector<ImuSample> upper = TurningStream({0.0, 0.2, 0.1}, 0.01, 0.0, 6000);
  const std::vector<ImuSample> fore = TurningStream({0.1, -0.3, 0.2}, 0.04, 0.013, 1500);
  constexpr double kSumTol = 1e-9;  // 6000 terms of unit size, compiler rounding only
  struct Golden {
    ConstraintMode mode;
    std::size_t updates, infeasible;
    double sum_fore_w, sum_fore_x, sum_wrist;
  };
  for (const Golden& g : {Golden{ConstraintMode::kPseudoMeasurement, 5998, 5733, 681.90230560886812,
                                 -62.779161403675843, 1097.1559458635054},
                          Golden{ConstraintMode::kProject, 5961, 5961, -388.49930082856224,
                                 366.2531504344999, 254.13293100581501}}) {
    SCOPED_TRACE(ToString(g.mode));
    ArmTrackerParams params;
    UseQuat(params);
    params.constraint = g.mode;
    // the filters as they were when the sums were recorded: the first field sample is the
    // magnetic reference (the settle window came later)
    Quat(params.upper).mag_ref_settle_s = Quat(params.fore).mag_ref_settle_s = 0.0;
    const ArmTrack t = RunArmTracker(upper, fore, params);
    ASSERT_EQ(t.estimates.size(), 6000u);
    EXPECT_EQ(g.mode == ConstraintMode::kProject ? t.projected : t.pseudo_updates, g.updates);
    EXPECT_EQ(t.infeasible, g.infeasible);
    double w = 0.0, x = 0.0, wrist = 0.0;
    for (const ArmEstimate& e : t.estimates)
      w += e.q_world_fore.w(), x += e.q_world_fore.x(), wrist += e.pose.wrist_m.sum();
    EXPECT_NEAR(w, g.sum_fore_w, kSumTol);
    EXPECT_NEAR(x, g.sum_fore_x, kSumTol);
    EXPECT_NEAR(wrist, g.sum_wrist, kSumTol);
  }
}

TEST(ArmTrackerTest, PostureHeadIsHeldUntilBothStreamsPassIt) {
  ArmTrackerParams params;
  params.alignment = AlignmentMode::kPosture;
  params.alignment_params.search_s = 2.0;
  std::size_t emitted = 0;
  ArmTracker t(params, [&](const ArmEstimate&) { ++emitted; });
  const std::vector<ImuSample> s = StaticStream(Eigen::Quaterniond::Identity(), 100);  // 4 s
  for (int k = 0; k < 60; ++k) t.AddUpper(s[k]);  // the upper arm alone is past 2 s
  EXPECT_EQ(emitted, 0u);
  int first_out = -1;  // the forearm sample after which estimates start to come
  for (int k = 0; k < 60; ++k) {
    t.AddFore(s[k]);
    if (emitted > 0 && first_out < 0) first_out = k;
  }
  EXPECT_NEAR(first_out, 51, 1);  // the first forearm sample past 2 s (t = 2.04 s)
  EXPECT_GE(emitted, 50u);        // the held upper samples up to the forearm's newest time
  for (int k = 60; k < 100; ++k) t.AddFore(s[k]), t.AddUpper(s[k]);
  t.Finish();
  EXPECT_EQ(emitted, 100u);
  EXPECT_FALSE(t.summary().upper.mounting.valid);  // a still arm takes no second pose
}

TEST(FilterKindTest, NamesRoundTrip) {
  for (FilterKind k : {FilterKind::kEulerKf, FilterKind::kQuatFilter}) {
    FilterKind back{};
    ASSERT_TRUE(FilterKindFromString(ToString(k), back));
    EXPECT_EQ(back, k);
  }
  FilterKind k{};
  EXPECT_FALSE(FilterKindFromString("kalman", k));
  AlignmentMode a{};
  EXPECT_TRUE(AlignmentModeFromString("posture", a));
  EXPECT_EQ(a, AlignmentMode::kPosture);
  EXPECT_FALSE(AlignmentModeFromString("auto", a));
}

}  // namespace
}  // namespace armsim::tracker
