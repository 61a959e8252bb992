#include "tracker/mounting_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kRate_hz = 25.0;        // the paper's rate
constexpr double kAccNoise_mps2 = 0.05;  // σ per axis per sample: above the ADXL345's ~0.02
constexpr double kGyrNoise_radps = 0.01;
constexpr double kMove_s = 1.5;  // the posture's moves (sim: motion.calibration_posture)

double AngleOf(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));  // exact near 0, unlike acos
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Quaterniond RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

/// A random mounting: angle uniform in [lo, hi] degrees about a uniformly random axis.
Eigen::Quaterniond RandomMounting(std::mt19937_64& rng, double lo_deg, double hi_deg) {
  std::uniform_real_distribution<double> a(lo_deg, hi_deg);
  return Eigen::Quaterniond(Eigen::AngleAxisd(a(rng) * kRadPerDeg, RandomUnit(rng)));
}

/// The segment (either one: elbow straight) in NED, facing `heading_rad` from south.
/// Hanging: X down, Y north (back), Z east (left); reference pose: X south, Y down, Z east.
Eigen::Quaterniond Hanging(double heading_rad) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, 1);
  R.col(1) = Eigen::Vector3d(1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, 1, 0);
  return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(R);
}
Eigen::Quaterniond Reference(double heading_rad) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(-1, 0, 0);
  R.col(1) = Eigen::Vector3d(0, 0, 1);
  R.col(2) = Eigen::Vector3d(0, 1, 0);
  return Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(R);
}

/// A recording of one IMU: the segment holds poses[i] for hold_s[i] and turns to the next by a
/// minimum-jerk slerp of kMove_s; then `tail_s` of continuous tumbling. The sensor sits on the
/// segment rotated by q_segment_sensor. Specific force: gravity only (+g up, NED: −z).
struct Recording {
  std::vector<Eigen::Quaterniond> poses;
  std::vector<double> hold_s;
  double tail_s = 4.0;
  double acc_noise_mps2 = kAccNoise_mps2;
  double gyr_noise_radps = kGyrNoise_radps;
  /// skin on the sensor: a wobble of this amplitude (about a fixed axis, at wobble_hz) and a
  /// linear acceleration of shake_mps2 (at 1.7·wobble_hz), all the time — never still
  double wobble_deg = 0.0, wobble_hz = 2.3, shake_mps2 = 0.0;
  std::vector<ImuSample> Make(const Eigen::Quaterniond& q_segment_sensor,
                              std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Vector3d f_world(0.0, 0.0, -kGravity_mps2);
    std::vector<ImuSample> out;
    const double dt = 1.0 / kRate_hz;
    auto emit = [&](const Eigen::Quaterniond& q_world_segment, const Eigen::Vector3d& w_seg) {
      const double t = static_cast<double>(out.size()) * dt;
      const Eigen::Quaterniond skin(
          Eigen::AngleAxisd(wobble_deg * kRadPerDeg * std::sin(2.0 * kPi * wobble_hz * t),
                            Eigen::Vector3d(1, 2, 3).normalized()));
      const Eigen::Quaterniond q_world_sensor = q_world_segment * q_segment_sensor * skin;
      ImuSample s;
      s.t_s = t;
      s.acc_mps2 =
          q_world_sensor.conjugate() * f_world +
          shake_mps2 * std::sin(2.0 * kPi * 1.7 * wobble_hz * t) * Eigen::Vector3d(0.6, -0.8, 0.0) +
          acc_noise_mps2 * Eigen::Vector3d(n(rng), n(rng), n(rng));
      s.gyr_radps = q_segment_sensor.conjugate() * w_seg +
                    gyr_noise_radps * Eigen::Vector3d(n(rng), n(rng), n(rng));
      out.push_back(s);
    };
    for (std::size_t p = 0; p < poses.size(); ++p) {
      for (int i = 0; i < static_cast<int>(std::lround(hold_s[p] * kRate_hz)); ++i)
        emit(poses[p], Eigen::Vector3d::Zero());
      if (p + 1 == poses.size()) break;
      const Eigen::AngleAxisd delta(poses[p].conjugate() * poses[p + 1]);  // segment frame
      const int steps = static_cast<int>(std::lround(kMove_s * kRate_hz));
      for (int i = 0; i < steps; ++i) {
        const double tau = (i + 0.5) / steps;
        const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        const double ds = 30.0 * tau * tau * (1.0 - 2.0 * tau + tau * tau) / kMove_s;
        emit(poses[p].slerp(s, poses[p + 1]), delta.angle() * ds * delta.axis());
      }
    }
    // then the task: a tumbling motion (never still)
    const Eigen::Quaterniond last = poses.back();
    const int steps = static_cast<int>(std::lround(tail_s * kRate_hz));
    for (int i = 0; i < steps; ++i) {
      const double t = (i + 1) * dt;
      const Eigen::Vector3d w(2.0 * std::cos(1.3 * t), 1.5 * std::sin(0.9 * t), 1.0);
      emit(last * QuatFromRotationVector(w * t * 0.5), w);
    }
    return out;
  }
};

AlignmentParams ParamsFor(double acc_noise_mps2) {
  AlignmentParams p;
  p.acc_noise_mps2 = acc_noise_mps2;
  return p;
}

// --- the closed form ---------------------------------------------------------------------------

TEST(SolveTwoVectorAlignment, RecoversRandomRotationsExactly) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Quaterniond q_seg_sensor = RandomRotation(rng);
    Eigen::Vector3d a1 = RandomUnit(rng), a2 = RandomUnit(rng);
    if (a1.cross(a2).norm() < 0.05) continue;  // nearly parallel: tested below
    const Eigen::Vector3d b1 = q_seg_sensor.conjugate() * a1, b2 = q_seg_sensor.conjugate() * a2;
    const Eigen::Quaterniond q = SolveTwoVectorAlignment(a1, b1, a2, b2);
    EXPECT_LT(AngleOf(q, q_seg_sensor), 1e-10) << trial;
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    EXPECT_GE(q.w(), 0.0);
  }
}

TEST(SolveTwoVectorAlignment, TheCalibrationAxesAndNonUnitInputs) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond q_seg_sensor = RandomRotation(rng);
    // specific-force means in m/s², not unit vectors
    const Eigen::Vector3d b1 = kGravity_mps2 * (q_seg_sensor.conjugate() * kUpSegmentHanging);
    const Eigen::Vector3d b2 =
        0.97 * kGravity_mps2 * (q_seg_sensor.conjugate() * kUpSegmentReference);
    const Eigen::Quaterniond q =
        SolveTwoVectorAlignment(kUpSegmentHanging, b1, kUpSegmentReference, b2);
    EXPECT_LT(AngleOf(q, q_seg_sensor), 1e-10) << trial;
  }
}

TEST(SolveTwoVectorAlignment, NonOrthogonalPairsGiveTheLeastSquaresRotation) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond q_true = RandomRotation(rng);
    const Eigen::Vector3d a1 = kUpSegmentHanging, a2 = kUpSegmentReference;
    // the person's poses off by a few degrees: the measured angle is not 90°
    const Eigen::Vector3d b1 = q_true.conjugate() * a1;
    const Eigen::Vector3d b2 =
        q_true.conjugate() *
        (Eigen::AngleAxisd((5.0 + trial * 0.4) * kRadPerDeg, Eigen::Vector3d::UnitZ()) * a2);
    const Eigen::Quaterniond q = SolveTwoVectorAlignment(a1, b1, a2, b2);
    // the optimum for two equal weights maps the bisector onto the bisector and the plane onto
    // the plane, splitting the misfit equally between the two pairs
    const Eigen::Vector3d bis_seg = (a1 + a2).normalized(), bis_sen = (b1 + b2).normalized();
    EXPECT_LT(((q * bis_sen) - bis_seg).norm(), 1e-12) << trial;
    EXPECT_LT(((q * b1.cross(b2).normalized()) - a1.cross(a2).normalized()).norm(), 1e-12);
    const double e1 = std::acos(std::clamp(a1.dot(q * b1), -1.0, 1.0));
    const double e2 = std::acos(std::clamp(a2.dot(q * b2), -1.0, 1.0));
    EXPECT_NEAR(e1, e2, 1e-9);
    // and no nearby rotation does better
    auto cost = [&](const Eigen::Quaterniond& r) {
      return (a1 - r * b1).squaredNorm() + (a2 - r * b2).squaredNorm();
    };
    const double c0 = cost(q);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Quaterniond dq = QuatFromRotationVector(1e-3 * RandomUnit(rng));
      EXPECT_GE(cost(dq * q), c0 - 1e-15);
    }
  }
}

TEST(SolveTwoVectorAlignment, ParallelPairsAreHandled) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Quaterniond q_true = RandomRotation(rng);
    const Eigen::Vector3d a = RandomUnit(rng), b = q_true.conjugate() * a;
    // the same pose twice: the direction is matched, the turn about it is not known
    for (const auto& q :
         {SolveTwoVectorAlignment(a, b, a, b), SolveTwoVectorAlignment(a, b, 2.0 * a, 3.0 * b)}) {
      ASSERT_TRUE(q.coeffs().allFinite());
      EXPECT_NEAR(q.norm(), 1.0, 1e-12);
      EXPECT_LT((q * b - a).norm(), 1e-9) << trial;
      EXPECT_LT(AngleOf(q, Eigen::Quaterniond::FromTwoVectors(b, a)), 1e-9);
      EXPECT_GE(q.w(), 0.0);
    }
    // parallel on one side only: still finite and a rotation
    const Eigen::Vector3d c = RandomUnit(rng);
    const Eigen::Quaterniond q = SolveTwoVectorAlignment(a, b, a, c);
    ASSERT_TRUE(q.coeffs().allFinite());
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    // exactly contradicting pairs (B = 0): finite, pair 1 kept
    const Eigen::Quaterniond qc = SolveTwoVectorAlignment(a, b, -a, b);
    ASSERT_TRUE(qc.coeffs().allFinite());
    EXPECT_LT((qc * b - a).norm(), 1e-9);
  }
}

TEST(SolveTwoVectorAlignment, ZeroOrNonFiniteInputThrows) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  EXPECT_THROW(SolveTwoVectorAlignment(x, Eigen::Vector3d::Zero(), y, y), std::invalid_argument);
  EXPECT_THROW(SolveTwoVectorAlignment(x, x, y, Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

TEST(SegmentFrame, OrientationAndSamplesAgree) {
  std::mt19937_64 rng(15);
  const Eigen::Quaterniond q_world_segment = RandomRotation(rng);
  const Eigen::Quaterniond q_segment_sensor = RandomMounting(rng, 2.0, 20.0);
  const Eigen::Quaterniond q_world_sensor = q_world_segment * q_segment_sensor;
  EXPECT_LT(AngleOf(SegmentOrientation(q_world_sensor, q_segment_sensor), q_world_segment), 1e-12);
  ImuSample s;
  s.t_s = 1.5;
  const Eigen::Vector3d f_world(0, 0, -kGravity_mps2), m_world(27.56, 0, 44.10);
  const Eigen::Vector3d w_seg(0.3, -0.2, 1.1);
  s.acc_mps2 = q_world_sensor.conjugate() * f_world;
  s.mag_uT = q_world_sensor.conjugate() * m_world;
  s.gyr_radps = q_segment_sensor.conjugate() * w_seg;
  const ImuSample seg = ToSegmentFrame({s}, q_segment_sensor).at(0);
  EXPECT_EQ(seg.t_s, 1.5);
  EXPECT_LT((seg.acc_mps2 - q_world_segment.conjugate() * f_world).norm(), 1e-12);
  EXPECT_LT((seg.mag_uT - q_world_segment.conjugate() * m_world).norm(), 1e-12);
  EXPECT_LT((seg.gyr_radps - w_seg).norm(), 1e-12);
}

// --- the posture in a recording ----------------------------------------------------------------

TEST(EstimateMounting, NoiseFreePostureIsExact) {
  std::mt19937_64 rng(21);
  Recording rec;
  rec.poses = {Hanging(0.3), Reference(0.3)};
  rec.hold_s = {2.0, 2.0};
  rec.acc_noise_mps2 = rec.gyr_noise_radps = 0.0;
  const Eigen::Quaterniond q_true = RandomMounting(rng, 2.0, 20.0);
  // a tiny threshold: only exactly still samples count
  const MountingEstimate est = EstimateMounting(rec.Make(q_true, 1), ParamsFor(1e-6));
  ASSERT_TRUE(est.valid) << est.message;
  EXPECT_LT(AngleOf(est.q_segment_sensor, q_true), 1e-9);
  EXPECT_NEAR(est.separation_rad, 0.5 * kPi, 1e-9);
  EXPECT_LT(est.residual_rad, 1e-9);
  EXPECT_GT(est.end_s, 3.5);
  EXPECT_LE(est.end_s, 5.5);
}

// Tolerance: a pose held hold_s averages N ≈ (hold_s − window_s)·rate samples; its up direction
// is off by σ/(g√N) rad per perpendicular axis (σ = the per-axis noise). Each pose fixes two of
// the three rotation axes (the one normal to both ups twice), so the rotation error is about
// √2.5 · σ/(g√N): 0.076° for σ = 0.05 m/s², hold 2 s, 0.5 s window at 25 Hz (N ≈ 37). The bound
// below, 6 σ/(g√N) = 0.29°, is 3.8 times that RMS.
TEST(EstimateMounting, RecoversRandomMountingsWithNoise) {
  std::mt19937_64 rng(22);
  const double hold_s = 2.0;
  const AlignmentParams params = ParamsFor(kAccNoise_mps2);
  const double n = (hold_s - params.window_s) * kRate_hz;
  const double sigma_rad = kAccNoise_mps2 / (kGravity_mps2 * std::sqrt(n));
  const double tol_rad = 6.0 * sigma_rad;
  double sum_sq = 0.0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    std::uniform_real_distribution<double> heading(-kPi, kPi);
    const double h = heading(rng);
    Recording rec;
    // hang, reference, then a third held pose (the task's start) and the task
    rec.poses = {Hanging(h), Reference(h), Reference(h) * RandomMounting(rng, 30.0, 60.0)};
    rec.hold_s = {hold_s, hold_s, 1.0};
    const Eigen::Quaterniond q_true = RandomMounting(rng, 2.0, 20.0);
    const MountingEstimate est = EstimateMounting(rec.Make(q_true, 100 + trial), params);
    ASSERT_TRUE(est.valid) << trial << ": " << est.message;
    const double err = AngleOf(est.q_segment_sensor, q_true);
    EXPECT_LT(err, tol_rad) << trial << ": " << est.message;
    sum_sq += err * err;
    EXPECT_NEAR(est.separation_rad, 0.5 * kPi, 0.02) << trial;
    EXPECT_LT(est.residual_rad, 0.01) << trial;
    // the second pose's interval ends in its hold, or in the next move when that turns the
    // sensor about the vertical (the accelerometer alone cannot see it: harmless here)
    EXPECT_GT(est.end_s, hold_s + kMove_s + 0.5 * hold_s);
    EXPECT_LE(est.end_s, 2.0 * hold_s + 2.0 * kMove_s);
  }
  // the RMS error is of the size the noise predicts (not merely under the bound)
  const double rms = std::sqrt(sum_sq / trials);
  EXPECT_LT(rms, 2.5 * sigma_rad);
  EXPECT_GT(rms, 0.3 * sigma_rad);
}

TEST(EstimateMounting, GyroGatedDetectionGivesTheSameAnswer) {
  std::mt19937_64 rng(23);
  Recording rec;
  rec.poses = {Hanging(1.0), Reference(1.0)};
  rec.hold_s = {2.5, 2.5};
  const Eigen::Quaterniond q_true = RandomMounting(rng, 2.0, 20.0);
  AlignmentParams params = ParamsFor(kAccNoise_mps2);
  params.gyr_noise_radps = kGyrNoise_radps;
  const MountingEstimate est = EstimateMounting(rec.Make(q_true, 7), params);
  ASSERT_TRUE(est.valid) << est.message;
  EXPECT_LT(AngleOf(est.q_segment_sensor, q_true), 0.3 * kRadPerDeg);
}

TEST(EstimateMounting, HoldsTooShortAreNotValid) {
  Recording rec;
  rec.poses = {Hanging(0.0), Reference(0.0)};
  rec.hold_s = {0.8, 0.8};  // < min_static_s (1 s) even before the window's trimming
  const MountingEstimate est =
      EstimateMounting(rec.Make(Eigen::Quaterniond::Identity(), 3), ParamsFor(kAccNoise_mps2));
  EXPECT_FALSE(est.valid);
  EXPECT_NE(est.message.find("held still"), std::string::npos) << est.message;
  // the same holds, long enough
  rec.hold_s = {2.0, 2.0};
  EXPECT_TRUE(
      EstimateMounting(rec.Make(Eigen::Quaterniond::Identity(), 3), ParamsFor(kAccNoise_mps2))
          .valid);
}

TEST(EstimateMounting, OnePoseOnlyIsNotValid) {
  Recording rec;
  rec.poses = {Hanging(0.0)};
  rec.hold_s = {3.0};
  const MountingEstimate est =
      EstimateMounting(rec.Make(Eigen::Quaterniond::Identity(), 4), ParamsFor(kAccNoise_mps2));
  EXPECT_FALSE(est.valid);
  EXPECT_NE(est.message.find("only one pose"), std::string::npos) << est.message;
  EXPECT_TRUE(est.q_segment_sensor.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(EstimateMounting, PosesTooSimilarAreNotValid) {
  Recording rec;
  // the arm raised only 30° instead of 90°
  rec.poses = {Hanging(0.0), Hanging(0.0) * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                -30.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()))};
  rec.hold_s = {2.0, 2.0};
  const MountingEstimate est =
      EstimateMounting(rec.Make(Eigen::Quaterniond::Identity(), 5), ParamsFor(kAccNoise_mps2));
  EXPECT_FALSE(est.valid);
  EXPECT_NE(est.message.find("too similar"), std::string::npos) << est.message;
  EXPECT_NEAR(est.separation_rad, 30.0 * kRadPerDeg, 1.0 * kRadPerDeg);
}

TEST(EstimateMounting, OnlyTheSearchWindowIsLookedAt) {
  Recording rec;
  rec.poses = {Hanging(0.0), Reference(0.0)};
  rec.hold_s = {2.0, 2.0};
  AlignmentParams params = ParamsFor(kAccNoise_mps2);
  params.search_s = 3.0;  // ends during the move: the reference pose is not seen
  const MountingEstimate est =
      EstimateMounting(rec.Make(Eigen::Quaterniond::Identity(), 6), params);
  EXPECT_FALSE(est.valid);
  EXPECT_NE(est.message.find("only one pose"), std::string::npos) << est.message;
  EXPECT_FALSE(EstimateMounting({}, params).valid);
}

// A sensor on wobbling skin is never still (the variance detector finds no posture at 4× its
// noise level; at 16× its holds bleed into the moves, 3.5° off), but its averaged "up" holds: the
// direction-hold fallback finds the posture, and the wobble averages out over the holds to well
// under a degree.
TEST(EstimateMounting, WobblingSkinFallsBackToDirectionHolds) {
  std::mt19937_64 rng(24);
  Recording rec;
  rec.poses = {Hanging(0.4), Reference(0.4)};
  rec.hold_s = {2.0, 2.0};
  rec.wobble_deg = 4.0;
  rec.shake_mps2 = 1.5;
  const Eigen::Quaterniond q_true = RandomMounting(rng, 2.0, 20.0);
  const std::vector<ImuSample> samples = rec.Make(q_true, 8);
  StaticDetectorParams det;  // the variance detector at 4× the noise level finds no posture
  det.acc_noise_mps2 = 4.0 * kAccNoise_mps2;
  det.min_interval_s = 1.0;
  EXPECT_LT(DetectStatic(samples, det).size(), 2u);
  const MountingEstimate est = EstimateMounting(samples, ParamsFor(kAccNoise_mps2));
  ASSERT_TRUE(est.valid) << est.message;
  EXPECT_NE(est.message.find("direction holds"), std::string::npos) << est.message;
  EXPECT_LT(AngleOf(est.q_segment_sensor, q_true), 1.0 * kRadPerDeg) << est.message;
  const std::vector<StaticInterval> holds =
      DetectDirectionHolds(samples, ParamsFor(kAccNoise_mps2));
  ASSERT_GE(holds.size(), 2u);
  EXPECT_LT(holds[0].t_begin_s, 0.5);
  EXPECT_GT(holds[1].t_begin_s, 2.0);
}

// A still moment later in the task is not the posture's second pose: with the arm only hanging
// and then 8 s of motion before a pose that happens to be 90° away, no posture.
TEST(EstimateMounting, ASecondPoseLongAfterTheFirstIsNotThePosture) {
  Recording rec;
  rec.poses = {Hanging(0.0),
               Hanging(0.0) * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())),
               Reference(0.0)};
  rec.hold_s = {2.0, 0.0, 2.0};
  rec.tail_s = 1.0;
  std::vector<ImuSample> samples = rec.Make(Eigen::Quaterniond::Identity(), 9);
  // stretch the way from the first pose to the last: 8 s of tumbling inserted after the hanging
  Recording tumble;
  tumble.poses = {Hanging(0.0)};
  tumble.hold_s = {2.0};
  tumble.tail_s = 8.0;
  std::vector<ImuSample> head = tumble.Make(Eigen::Quaterniond::Identity(), 10);
  const double shift = head.back().t_s + 1.0 / kRate_hz;
  const auto first_reference = std::find_if(samples.begin(), samples.end(), [](const ImuSample& x) {
    return x.t_s >= 2.0 + 2.0 * kMove_s;
  });
  for (auto it = first_reference; it != samples.end(); ++it) {
    ImuSample x = *it;
    x.t_s += shift - (2.0 + 2.0 * kMove_s);
    head.push_back(x);
  }
  const MountingEstimate est = EstimateMounting(head, ParamsFor(kAccNoise_mps2));
  EXPECT_FALSE(est.valid) << est.message;
  AlignmentParams late = ParamsFor(kAccNoise_mps2);
  late.max_gap_s = 12.0;  // allowed that late, it is taken
  EXPECT_TRUE(EstimateMounting(head, late).valid);
}

TEST(AlignmentParams, ValidateNamesTheField) {
  auto message = [](AlignmentParams p) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  AlignmentParams p;
  EXPECT_EQ(message(p), "");
  p.window_s = 0.0;
  EXPECT_NE(message(p).find("window_s"), std::string::npos);
  p = {};
  p.min_separation_rad = 4.0;
  EXPECT_NE(message(p).find("min_separation_rad"), std::string::npos);
  p = {};
  p.acc_noise_mps2 = -1.0;
  EXPECT_NE(message(p).find("acc_noise_mps2"), std::string::npos);
  p = {};
  p.search_s = NAN;
  EXPECT_NE(message(p).find("search_s"), std::string::npos);
  p = {};
  p.min_static_s = -1.0;
  EXPECT_NE(message(p).find("min_static_s"), std::string::npos);
}

}  // namespace
}  // namespace armsim::tracker
