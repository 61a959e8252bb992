#include "tracker/euler_kf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "count_allocations.h"  // g_allocations
#include "tracker/param_error.h"

namespace armsim::tracker {
namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kFieldNorth_uT = 27.6;  // horizontal component H, NED x
constexpr double kFieldDown_uT = 44.1;   // vertical component V, NED z
constexpr double kRate_hz = 25.0;        // the paper's sampling rate
constexpr double kDt_s = 1.0 / kRate_hz;

constexpr double kClosedFormTol_rad = 1e-12;  // ideal signals, a few trig calls of rounding

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.normalized().angularDistance(b.normalized());
}

Eigen::Quaterniond Quat(double roll_deg, double pitch_deg, double yaw_deg) {
  EulerZyx e;
  e.roll_rad = roll_deg * kRadPerDeg;
  e.pitch_rad = pitch_deg * kRadPerDeg;
  e.yaw_rad = yaw_deg * kRadPerDeg;
  return QuatFromEuler(e);
}

// ideal readings of a sensor at q_world_sensor: specific force Rᵀ·(0,0,−g), field Rᵀ·(H,0,V).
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

std::string ThrownMessage(const EulerKfParams& params) {
  try {
    params.Validate();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(TiltFromAccelTest, ClosedForm) {
  for (const double roll_deg : {-170.0, -60.0, 0.0, 25.0, 120.0}) {
    for (const double pitch_deg : {-75.0, -10.0, 0.0, 40.0, 85.0}) {
      const ImuSample s = IdealSample(Quat(roll_deg, pitch_deg, 33.0), 0.0);
      const EulerZyx tilt = TiltFromAccel(2.5 * s.acc_mps2);  // scale does not matter
      EXPECT_NEAR(tilt.roll_rad, roll_deg * kRadPerDeg, kClosedFormTol_rad * 100)
          << roll_deg << " " << pitch_deg;
      EXPECT_NEAR(tilt.pitch_rad, pitch_deg * kRadPerDeg, kClosedFormTol_rad * 100);
      EXPECT_EQ(tilt.yaw_rad, 0.0);
    }
  }
  // level and at rest the accelerometer reads "up" = −z in NED
  const EulerZyx level = TiltFromAccel(Eigen::Vector3d(0.0, 0.0, -kGravity_mps2));
  EXPECT_EQ(level.roll_rad, 0.0);
  EXPECT_EQ(level.pitch_rad, 0.0);
  // no reading: level, not NaN
  const EulerZyx none = TiltFromAccel(Eigen::Vector3d::Zero());
  EXPECT_EQ(none.roll_rad, 0.0);
  EXPECT_EQ(none.pitch_rad, 0.0);
}

TEST(HeadingFromMagTest, LevelSensorReadsHeading) {
  for (const double yaw_deg : {-179.0, -90.0, 0.0, 45.0, 90.0, 180.0}) {
    const ImuSample s = IdealSample(Quat(0.0, 0.0, yaw_deg), 0.0);
    for (const HeadingMode mode : {HeadingMode::kPaper, HeadingMode::kTiltCompensated}) {
      EXPECT_NEAR(WrapAngle(HeadingFromMag(s.mag_uT, 0.0, 0.0, mode) - yaw_deg * kRadPerDeg), 0.0,
                  kClosedFormTol_rad);
    }
  }
  // east-pointing sensor (yaw 90°) sees north on its −y axis
  const ImuSample east = IdealSample(Quat(0.0, 0.0, 90.0), 0.0);
  EXPECT_NEAR(east.mag_uT.y(), -kFieldNorth_uT, 1e-12);
}

TEST(HeadingFromMagTest, TiltCompensationNeedsTheTilt) {
  const ImuSample s = IdealSample(Quat(30.0, 30.0, 50.0), 0.0);
  const double compensated =
      HeadingFromMag(s.mag_uT, 30.0 * kRadPerDeg, 30.0 * kRadPerDeg, HeadingMode::kTiltCompensated);
  EXPECT_NEAR(compensated, 50.0 * kRadPerDeg, kClosedFormTol_rad);
  // kPaper ignores the angles it is given
  EXPECT_EQ(HeadingFromMag(s.mag_uT, 0.3, 0.3, HeadingMode::kPaper),
            HeadingFromMag(s.mag_uT, 0.0, 0.0, HeadingMode::kPaper));
}

TEST(EulerKfTest, StaticTiltCompensatedConvergesToTruth) {
  const std::vector<Eigen::Quaterniond> orientations = {
      Quat(0.0, 0.0, 0.0),     Quat(20.0, -15.0, 120.0), Quat(-60.0, 45.0, -100.0),
      Quat(170.0, 10.0, 30.0), Quat(-5.0, 70.0, 179.0),  Quat(90.0, -30.0, -179.5)};
  for (const Eigen::Quaterniond& q_true : orientations) {
    EulerKf kf;
    for (int k = 0; k < 250; ++k) kf.Update(IdealSample(q_true, k * kDt_s));
    EXPECT_LE(AngleBetween(kf.q_world_sensor(), q_true), kClosedFormTol_rad);
    EXPECT_EQ(kf.state().samples, 250u);
    EXPECT_EQ(kf.state().tilt_updates, 249u);  // the first sample initialises
    EXPECT_EQ(kf.state().heading_updates, 249u);
    EXPECT_EQ(kf.state().rejected, 0u);
  }
}

TEST(EulerKfTest, StaticRecoversFromWrongStart) {
  const Eigen::Quaterniond q_true = Quat(20.0, -15.0, 120.0);
  EulerKf kf;
  kf.Update(IdealSample(q_true, 0.0));
  // pull the state 20° off in every angle, with a covariance that admits it
  EulerKfState wrong = kf.state();
  wrong.angles.roll_rad += 20.0 * kRadPerDeg;
  wrong.angles.pitch_rad -= 20.0 * kRadPerDeg;
  wrong.angles.yaw_rad += 20.0 * kRadPerDeg;
  wrong.P = Eigen::Matrix3d::Identity() * 0.1;
  kf.set_state(wrong);
  const double start_error_rad = AngleBetween(kf.q_world_sensor(), q_true);
  for (int k = 1; k <= 60 * 25; ++k) kf.Update(IdealSample(q_true, k * kDt_s));
  // measured: 4.6e-4 rad after 10 s, 3.1e-5 rad after 60 s at the default noises
  constexpr double kRecoveryTol_rad = 2e-4;
  EXPECT_GT(start_error_rad, 0.5);
  EXPECT_LE(AngleBetween(kf.q_world_sensor(), q_true), kRecoveryTol_rad);
  // the covariance stays symmetric and positive
  EXPECT_LE((kf.state().P - kf.state().P.transpose()).norm(), 0.0);
  EXPECT_EQ(kf.state().P.llt().info(), Eigen::Success);
}

TEST(EulerKfTest, PaperHeadingExactLevelWrongTilted) {
  EulerKfParams params;
  params.heading = HeadingMode::kPaper;
  {
    const Eigen::Quaterniond q_true = Quat(0.0, 0.0, 70.0);
    EulerKf kf(params);
    for (int k = 0; k < 100; ++k) kf.Update(IdealSample(q_true, k * kDt_s));
    EXPECT_LE(AngleBetween(kf.q_world_sensor(), q_true), kClosedFormTol_rad);
  }
  {
    const Eigen::Quaterniond q_true = Quat(30.0, 30.0, 70.0);
    EulerKf kf(params);
    for (int k = 0; k < 100; ++k) kf.Update(IdealSample(q_true, k * kDt_s));
    const OrientationError error = ErrorBetween(kf.q_world_sensor(), q_true);
    // eq. (9) read on a tilted sensor: the vertical field (V > H here) leaks into m_x, m_y.
    // measured: 106° heading error at roll = pitch = 30° (14.7° at 10°/10°).
    constexpr double kPaperMinError_rad = 5.0 * kRadPerDeg;
    EXPECT_GT(std::abs(WrapAngle(kf.state().angles.yaw_rad - 70.0 * kRadPerDeg)),
              kPaperMinError_rad);
    EXPECT_GT(error.heading_rad, kPaperMinError_rad);
    // the tilt is still right: the accelerometer does not care about the heading
    EXPECT_NEAR(kf.state().angles.roll_rad, 30.0 * kRadPerDeg, kClosedFormTol_rad);
    EXPECT_NEAR(kf.state().angles.pitch_rad, 30.0 * kRadPerDeg, kClosedFormTol_rad);
  }
}

struct RateRun {
  double max_error_rad = 0.0;
  double rms_error_rad = 0.0;
};

// a sensor turning at constant body rate ω from q0, with consistent acc/mag; errors after 1 s.
RateRun RunConstantRate(GyroIntegration integration, const Eigen::Vector3d& w_radps,
                        double duration_s) {
  EulerKfParams params;
  params.integration = integration;
  EulerKf kf(params);
  const Eigen::Quaterniond q0 = Quat(10.0, -20.0, 30.0);
  RateRun run;
  double sum2 = 0.0;
  int n = 0;
  const int steps = static_cast<int>(duration_s * kRate_hz);
  for (int k = 0; k <= steps; ++k) {
    const double t_s = k * kDt_s;
    const Eigen::Quaterniond q_true = q0 * QuatFromRotationVector(w_radps * t_s);
    kf.Update(IdealSample(q_true, t_s, w_radps));
    if (t_s < 1.0) continue;
    const double e = AngleBetween(kf.q_world_sensor(), q_true);
    run.max_error_rad = std::max(run.max_error_rad, e);
    sum2 += e * e;
    ++n;
  }
  run.rms_error_rad = std::sqrt(sum2 / n);
  return run;
}

TEST(EulerKfTest, ConstantRateTrapezoidalExactFirstOrderLags) {
  // ~57°/s about a skew body axis, an ordinary arm movement, sampled at the paper's 25 Hz.
  const Eigen::Vector3d w_radps = 1.0 * Eigen::Vector3d(0.3, 0.5, 0.8).normalized();
  const RateRun trapezoidal = RunConstantRate(GyroIntegration::kTrapezoidal, w_radps, 20.0);
  const RateRun first_order = RunConstantRate(GyroIntegration::kFirstOrder, w_radps, 20.0);
  // constant ω makes the trapezoidal increment the exact rotation; what is left is rounding.
  constexpr double kTrapezoidalTol_rad = 1e-9;
  // eq. (12)'s unnormalised step is wrong by ~(ωΔt)² per step (see the next test), and the default
  // gyro_noise_radps trusts the gyro so much that the lag builds up to degrees. measured at
  // 1 rad/s: rms 3.2°, max 5.6°; brackets leave room for rounding, not for a changed method.
  constexpr double kFirstOrderMinRms_rad = 2.0 * kRadPerDeg;
  constexpr double kFirstOrderMaxRms_rad = 5.0 * kRadPerDeg;
  constexpr double kFirstOrderMaxError_rad = 8.0 * kRadPerDeg;
  EXPECT_LE(trapezoidal.max_error_rad, kTrapezoidalTol_rad);
  EXPECT_GT(first_order.rms_error_rad, kFirstOrderMinRms_rad);
  EXPECT_LT(first_order.rms_error_rad, kFirstOrderMaxRms_rad);
  EXPECT_LE(first_order.max_error_rad, kFirstOrderMaxError_rad);
  std::printf(
      "constant 1 rad/s @ 25 Hz, after 1 s: trapezoidal max %.3g deg; first-order rms %.3g"
      " deg, max %.3g deg\n",
      trapezoidal.max_error_rad * kDegPerRad, first_order.rms_error_rad * kDegPerRad,
      first_order.max_error_rad * kDegPerRad);
}

// one prediction step from a known orientation, no measurement (acc and mag read zero).
double OneStepPredictionError(GyroIntegration integration, const Eigen::Vector3d& w_radps) {
  EulerKfParams params;
  params.integration = integration;
  EulerKf kf(params);
  const Eigen::Quaterniond q0 = Quat(10.0, -20.0, 30.0);
  kf.Update(IdealSample(q0, 0.0, w_radps));
  ImuSample blind;
  blind.t_s = kDt_s;
  blind.gyr_radps = w_radps;
  kf.Update(blind);
  EXPECT_EQ(kf.state().tilt_updates + kf.state().heading_updates, 0u);
  return AngleBetween(kf.q_world_sensor(), q0 * QuatFromRotationVector(w_radps * kDt_s));
}

TEST(EulerKfTest, FirstOrderStepErrorIsSecondOrderInRate) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 0.5, 0.8).normalized();
  const double e1 = OneStepPredictionError(GyroIntegration::kFirstOrder, 0.5 * axis);
  const double e2 = OneStepPredictionError(GyroIntegration::kFirstOrder, 1.0 * axis);
  const double e4 = OneStepPredictionError(GyroIntegration::kFirstOrder, 2.0 * axis);
  // the stretched, unnormalised R + R·S·Δt read back as angles: error ∝ (ωΔt)², so doubling ω
  // quadruples it. measured 3.4e-4 rad at 1 rad/s (ωΔt = 0.04 rad).
  constexpr double kRatioTol = 0.3;  // higher-order terms at ωΔt ≤ 0.08
  EXPECT_NEAR(e2 / e1, 4.0, kRatioTol);
  EXPECT_NEAR(e4 / e2, 4.0, kRatioTol);
  EXPECT_GT(e2, 1e-4);
  EXPECT_LE(OneStepPredictionError(GyroIntegration::kTrapezoidal, 2.0 * axis), kClosedFormTol_rad);
  std::printf("first-order one-step error at 0.5/1/2 rad/s: %.3g / %.3g / %.3g rad\n", e1, e2, e4);
}

TEST(EulerKfTest, GateSkipsTiltWhenAccelerating) {
  const Eigen::Quaterniond q_true = Quat(10.0, 20.0, 30.0);
  EulerKf kf;
  kf.Update(IdealSample(q_true, 0.0));
  for (int k = 1; k <= 10; ++k) {
    ImuSample s = IdealSample(q_true, k * kDt_s);
    s.acc_mps2 *= 1.5;  // | |a| − g | ≈ 4.9 m/s² > 1 m/s² gate
    kf.Update(s);
  }
  EXPECT_EQ(kf.state().tilt_updates, 0u);
  EXPECT_EQ(kf.state().heading_updates, 10u);
  // just inside the gate is used
  ImuSample inside = IdealSample(q_true, 11 * kDt_s);
  inside.acc_mps2 *= (kGravity_mps2 + 0.9) / kGravity_mps2;
  kf.Update(inside);
  EXPECT_EQ(kf.state().tilt_updates, 1u);
  // a zero reading is never used, gate or not
  ImuSample zero = IdealSample(q_true, 12 * kDt_s);
  zero.acc_mps2.setZero();
  zero.mag_uT.setZero();
  kf.Update(zero);
  EXPECT_EQ(kf.state().tilt_updates, 1u);
  EXPECT_EQ(kf.state().heading_updates, 11u);
  EXPECT_EQ(kf.state().samples, 13u);

  // gate ≤ 0 switches gating off
  EulerKfParams ungated;
  ungated.acc_gate_mps2 = 0.0;
  EulerKf kf2(ungated);
  kf2.Update(IdealSample(q_true, 0.0));
  ImuSample fast = IdealSample(q_true, kDt_s);
  fast.acc_mps2 *= 1.5;
  kf2.Update(fast);
  EXPECT_EQ(kf2.state().tilt_updates, 1u);
}

TEST(EulerKfTest, NearGimbalLockOnlyPitchIsUpdated) {
  const Eigen::Quaterniond q_true = Quat(15.0, 85.0, -40.0);  // above the 80° guard
  EulerKf kf;
  for (int k = 0; k < 50; ++k) kf.Update(IdealSample(q_true, k * kDt_s));
  EXPECT_EQ(kf.state().tilt_updates, 49u);
  EXPECT_EQ(kf.state().heading_updates, 0u);
  // the initial acc/mag fix is exact, and nothing moved it
  EXPECT_LE(AngleBetween(kf.q_world_sensor(), q_true), kClosedFormTol_rad * 100);
}

// Pitch through ±90° (docs/tracker.md, "gimbal guard"): a sensor turning about its own y axis
// at 45°/s, two whole turns, so it passes pitch +90° and -90° twice each, with ideal signals.
// Roll and yaw have no separate values at the poles, but the orientation does: the estimate
// stays finite, unit and on the truth throughout — the prediction goes through a rotation, not
// Euler rates, and above the guard only pitch is corrected — with no flip of the roll/yaw pair
// (which would be 180° off) after a pole.
TEST(EulerKfTest, PitchThroughPlusMinus90StaysFiniteAndRecovers) {
  constexpr double kRate_radps = 45.0 * kRadPerDeg;
  constexpr double kTurns = 2.0;
  // measured 1.5e-8 rad near the poles and away from them (angle round trips near the poles);
  // the bound leaves room for rounding, not for a wrong branch
  constexpr double kNearPoleTol_rad = 1e-6;
  constexpr double kAwayTol_rad = 1e-6;
  const Eigen::Quaterniond q0 = Quat(0.0, 0.0, 30.0);
  const Eigen::Vector3d w_radps(0.0, kRate_radps, 0.0);
  EulerKf kf;
  const int n = static_cast<int>(std::lround(kTurns * 2.0 * M_PI / kRate_radps / kDt_s));
  double worst_near_rad = 0.0, worst_away_rad = 0.0;
  int near_poles = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = k * kDt_s;
    const Eigen::Quaterniond q_true = q0 * QuatFromRotationVector(w_radps * t);
    kf.Update(IdealSample(q_true, t, w_radps));
    const Eigen::Quaterniond q_est = kf.q_world_sensor();
    ASSERT_TRUE(q_est.coeffs().allFinite()) << "t " << t;
    ASSERT_NEAR(q_est.norm(), 1.0, 1e-9) << "t " << t;
    const double pitch = std::abs(EulerFromQuat(q_true).pitch_rad);
    const double err = AngleBetween(q_est, q_true);
    if (pitch > EulerKfParams{}.gimbal_guard_rad - 5.0 * kRadPerDeg) {
      worst_near_rad = std::max(worst_near_rad, err);
      ++near_poles;
    } else {
      worst_away_rad = std::max(worst_away_rad, err);
    }
  }
  EXPECT_GT(near_poles, 4 * 5);  // four pole passages, several samples each
  EXPECT_LE(worst_near_rad, kNearPoleTol_rad);
  EXPECT_LE(worst_away_rad, kAwayTol_rad);
  std::printf(
      "pitch through +-90 deg: worst error %.3g deg near the poles (%d samples), %.3g deg "
      "away\n",
      worst_near_rad * kDegPerRad, near_poles, worst_away_rad * kDegPerRad);
}

TEST(EulerKfTest, RejectsNonFiniteAndTimeGoingBack) {
  const Eigen::Quaterniond q_true = Quat(10.0, 20.0, 30.0);
  EulerKf kf;
  kf.Update(IdealSample(q_true, 1.0));
  kf.Update(IdealSample(q_true, 1.04));
  const EulerKfState before = kf.state();

  ImuSample nan_gyr = IdealSample(q_true, 1.08);
  nan_gyr.gyr_radps.y() = std::numeric_limits<double>::quiet_NaN();
  kf.Update(nan_gyr);
  ImuSample inf_mag = IdealSample(q_true, 1.08);
  inf_mag.mag_uT.x() = std::numeric_limits<double>::infinity();
  kf.Update(inf_mag);
  ImuSample nan_time = IdealSample(q_true, std::numeric_limits<double>::quiet_NaN());
  kf.Update(nan_time);
  kf.Update(IdealSample(q_true, 1.04));  // same time
  kf.Update(IdealSample(q_true, 0.5));   // back in time

  EXPECT_EQ(kf.state().rejected, 5u);
  EXPECT_EQ(kf.state().samples, before.samples);
  EXPECT_EQ(kf.state().t_s, before.t_s);
  EXPECT_EQ(kf.q_world_sensor().coeffs(), QuatFromEuler(before.angles).coeffs());
  EXPECT_TRUE(kf.q_world_sensor().coeffs().allFinite());
  kf.Update(IdealSample(q_true, 1.08));
  EXPECT_EQ(kf.state().samples, before.samples + 1);
  EXPECT_LE(AngleBetween(kf.q_world_sensor(), q_true), kClosedFormTol_rad);

  // a rejected first sample leaves the filter uninitialised
  EulerKf fresh;
  fresh.Update(nan_gyr);
  EXPECT_FALSE(fresh.state().initialised);
  EXPECT_EQ(fresh.state().rejected, 1u);
}

TEST(EulerKfTest, UpdateDoesNotAllocate) {
  const Eigen::Vector3d w_radps(0.4, -0.3, 0.9);
  std::vector<ImuSample> samples;
  for (int k = 0; k < 200; ++k) {
    samples.push_back(IdealSample(QuatFromRotationVector(w_radps * k * kDt_s), k * kDt_s, w_radps));
  }
  samples[50].acc_mps2.x() = std::numeric_limits<double>::quiet_NaN();  // rejected path
  samples[120].acc_mps2 *= 2.0;                                         // gated path
  samples[150].t_s = 0.0;                                               // time going back
  for (const GyroIntegration integration :
       {GyroIntegration::kFirstOrder, GyroIntegration::kTrapezoidal}) {
    EulerKfParams params;
    params.integration = integration;
    EulerKf kf(params);
    const long before = g_allocations;
    for (const ImuSample& s : samples) kf.Update(s);
    EXPECT_EQ(g_allocations - before, 0);
    EXPECT_EQ(kf.state().rejected, 2u);
  }
}

TEST(EulerKfTest, GapReinitialises) {
  EulerKf kf;  // max_gap_s = 1
  kf.Update(IdealSample(Quat(0.0, 0.0, 0.0), 0.0));
  kf.Update(IdealSample(Quat(0.0, 0.0, 0.0), 0.04));
  const Eigen::Quaterniond q_new = Quat(-40.0, 25.0, 160.0);
  kf.Update(IdealSample(q_new, 2.0));
  // a filter update would move only part of the way; re-initialisation jumps to the fix
  EXPECT_LE(AngleBetween(kf.q_world_sensor(), q_new), kClosedFormTol_rad);
  const double tilt2 = kf.params().tilt_noise_rad * kf.params().tilt_noise_rad;
  EXPECT_EQ(kf.state().P(0, 0), tilt2);
  EXPECT_EQ(kf.state().P(0, 1), 0.0);
  EXPECT_EQ(kf.state().samples, 3u);
}

TEST(EulerKfTest, StateRoundTripReproducesOutput) {
  const Eigen::Vector3d w_radps(0.4, -0.3, 0.9);
  const Eigen::Quaterniond q0 = Quat(5.0, 10.0, -20.0);
  auto sample = [&](int k) {
    const double t_s = k * kDt_s;
    ImuSample s = IdealSample(q0 * QuatFromRotationVector(w_radps * t_s), t_s, w_radps);
    s.acc_mps2 += Eigen::Vector3d(0.05, -0.02, 0.03) * std::sin(k);  // non-trivial innovations
    return s;
  };
  EulerKf a;
  for (int k = 0; k < 50; ++k) a.Update(sample(k));
  const EulerKfState saved = a.state();
  EulerKf b;
  b.set_state(saved);
  for (int k = 50; k < 150; ++k) {
    a.Update(sample(k));
    b.Update(sample(k));
    ASSERT_EQ(a.q_world_sensor().coeffs(), b.q_world_sensor().coeffs()) << k;
  }
  EXPECT_EQ(a.state().P, b.state().P);
  EXPECT_EQ(a.state().samples, b.state().samples);
}

TEST(EulerKfParamsTest, DefaultsAreValid) { EXPECT_NO_THROW(EulerKfParams{}.Validate()); }

TEST(EulerKfParamsTest, ValidateNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    double EulerKfParams::*member;
    double value;
  };
  const std::vector<Case> cases = {
      {"gravity_mps2", &EulerKfParams::gravity_mps2, 0.0},
      {"gyro_noise_radps", &EulerKfParams::gyro_noise_radps, -0.1},
      {"gyro_noise_radps", &EulerKfParams::gyro_noise_radps, inf},
      {"tilt_noise_rad", &EulerKfParams::tilt_noise_rad, -1.0},
      {"tilt_noise_rad", &EulerKfParams::tilt_noise_rad, nan},
      {"heading_noise_rad", &EulerKfParams::heading_noise_rad, 0.0},
      {"acc_gate_mps2", &EulerKfParams::acc_gate_mps2, nan},
      {"gimbal_guard_rad", &EulerKfParams::gimbal_guard_rad, 0.0},
      {"gimbal_guard_rad", &EulerKfParams::gimbal_guard_rad, 0.5 * kPi},
      {"max_gap_s", &EulerKfParams::max_gap_s, 0.0},
  };
  for (const Case& c : cases) {
    EulerKfParams params;
    params.*(c.member) = c.value;
    const std::string message = ThrownMessage(params);
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << ": '" << message << "'";
    EXPECT_THROW(EulerKf{params}, std::invalid_argument) << c.field;
  }
  EulerKfParams params;
  params.tilt_noise_rad = -1.0;
  EXPECT_EQ(ThrownMessage(params), "EulerKfParams.tilt_noise_rad must be > 0 (got -1)");
  // a negative gate is legal: it means "never gate"
  params = EulerKfParams{};
  params.acc_gate_mps2 = -1.0;
  EXPECT_NO_THROW(params.Validate());
}

}  // namespace
}  // namespace armsim::tracker
