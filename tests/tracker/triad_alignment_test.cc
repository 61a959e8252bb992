#include "tracker/triad_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include "gyro_synthetic.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

using gyro_synthetic::Moves;
using gyro_synthetic::Poses;
using gyro_synthetic::TrueT;

// the harness's world (NED): up and the field's direction (27.56 µT north, 44.10 µT down)
const Eigen::Vector3d kUpNed(0.0, 0.0, -1.0);
const Eigen::Vector3d kFieldNed = Eigen::Vector3d(27.56, 0.0, 44.10).normalized();

constexpr double kExactRotTol_rad = 1e-9;  // noise-free data, LM to rounding
constexpr double kConingTol_rad = 1e-5;  // 200 Hz, ω turning at 3 rad/s: ω linear between samples
constexpr double kSensitivityRelTol = 2e-3;  // see MatchesCentralDifferences…
constexpr double kExactTTol = 1e-7;          // T from noise-free moves at 200 Hz (RK4's error)

double AngleOf(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

Eigen::Matrix3d Rot(const Eigen::Vector3d& rotvec) {
  return QuatFromRotationVector(rotvec).toRotationMatrix();
}

// ---------------------------------------------------------------------------------------------
// The integrator

TEST(IntegrateRates, AConstantRateIntegratesToItsRotation) {
  const Eigen::Vector3d w(0.3, -1.2, 2.0);  // rad/s
  std::vector<double> t;
  std::vector<Eigen::Vector3d> g;
  for (int i = 0; i <= 25; ++i) t.push_back(i / 25.0), g.push_back(w);  // 1 s at 25 Hz
  const Eigen::Quaterniond q = IntegrateRates(t, g);
  EXPECT_LT(q.angularDistance(QuatFromRotationVector(w * 1.0)), 1e-7);  // RK4, |ω|h = 0.095
  // T and b enter as ω = T(ω_m − b)
  const Eigen::Matrix3d T = Eigen::Vector3d(1.02, 0.98, 1.01).asDiagonal();
  const Eigen::Vector3d b(0.1, -0.05, 0.2);
  std::vector<Eigen::Vector3d> gm;
  for (const auto& x : g) gm.push_back(T.inverse() * x + b);
  EXPECT_LT(IntegrateRates(t, gm, T, b).angularDistance(q), 1e-12);
  // one sample or none: the identity
  EXPECT_LT(IntegrateRates({0.0}, {w}).angularDistance(Eigen::Quaterniond::Identity()), 1e-15);
}

TEST(IntegrateRates, ConingMotionMatchesAFineReference) {
  // body rate of q(t) = Exp(α ẑ)·Exp(β x̂(t)) style coning: ω changes axis all the time
  auto rate = [](double t) {
    return Eigen::Vector3d(0.8 * std::cos(3.0 * t), 0.8 * std::sin(3.0 * t), 0.5);
  };
  auto run = [&](double hz) {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> g;
    for (int i = 0; i <= static_cast<int>(2.0 * hz); ++i)
      t.push_back(i / hz), g.push_back(rate(i / hz));
    return IntegrateRates(t, g);
  };
  const Eigen::Quaterniond ref = run(20000.0);
  const double e200 = run(200.0).angularDistance(ref), e100 = run(100.0).angularDistance(ref);
  const double e25 = run(25.0).angularDistance(ref);
  std::printf("coning error: 25 Hz %.3g, 100 Hz %.3g, 200 Hz %.3g rad\n", e25, e100, e200);
  // sampled rates say nothing of ω between samples: taken linear, the coning error is O(h²)
  EXPECT_LT(e200, kConingTol_rad);
  EXPECT_NEAR(e100 / e200, 4.0, 0.5);
  EXPECT_LT(e25, 64.0 * kConingTol_rad);
}

TEST(IntegrateRatesWithSensitivity, MatchesCentralDifferencesOfIntegrateRates) {
  // a fast coning move (≈ 4 rad/s, 100 Hz: 0.04 rad a step) through a gyro with T ≠ I
  std::vector<double> t;
  std::vector<Eigen::Vector3d> g;
  for (int i = 0; i <= 150; ++i) {
    const double s = i / 100.0;
    t.push_back(s);
    g.push_back(Eigen::Vector3d(3.0 * std::cos(4.0 * s), 2.5 * std::sin(4.0 * s), 1.2 - s));
  }
  const Eigen::Matrix3d T = TrueT();
  const Eigen::Vector3d b(0.05, -0.02, 0.03);
  Eigen::Matrix<double, 3, 9> M;
  const Eigen::Quaterniond q = IntegrateRatesWithSensitivity(t, g, T, b, &M);
  EXPECT_LT(q.angularDistance(IntegrateRates(t, g, T, b)), 1e-15);  // the same integration
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 9; ++k) {
    Eigen::Matrix3d Tp = T, Tm = T;
    Tp(k / 3, k % 3) += h, Tm(k / 3, k % 3) -= h;
    const Eigen::Vector3d col =
        (RotationVectorFromQuat(IntegrateRates(t, g, Tp, b) * q.inverse()) -
         RotationVectorFromQuat(IntegrateRates(t, g, Tm, b) * q.inverse())) /
        (2.0 * h);
    worst = std::max(worst, (col - M.col(k)).norm() / col.norm());
  }
  // the midpoint frame is second order in the step: 0.04² ≈ 2e-3 at most
  EXPECT_LT(worst, kSensitivityRelTol) << M;
}

// ---------------------------------------------------------------------------------------------
// Magnetometer → accelerometer

struct MagData {
  std::vector<Eigen::Vector3d> acc, mag;
};

/// Noise-free: â = Qᵀ·up, the magnetometer's frame turned by R_A_M against the accelerometer's:
/// m_M = R_A_Mᵀ·Qᵀ·b̂.
MagData MagPoses(const std::vector<Eigen::Quaterniond>& q, const Eigen::Matrix3d& R_A_M,
                 double noise = 0.0, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto jitter = [&]() -> Eigen::Vector3d {
    return Eigen::Vector3d(n(rng), n(rng), n(rng)) * noise;
  };
  MagData d;
  for (const auto& qi : q) {
    d.acc.push_back(9.81 * (qi.inverse() * kUpNed) + 9.81 * jitter());
    d.mag.push_back(52.0 * (R_A_M.transpose() * (qi.inverse() * kFieldNed)) + 52.0 * jitter());
  }
  return d;
}

TEST(FitMagToAccelRotation, RecoversAKnownRotationFromNoiseFreePoses) {
  const Eigen::Matrix3d R_true = Rot(Eigen::Vector3d(0.004, -0.009, 0.006));  // 0.67°
  const MagData d = MagPoses(Poses(26), R_true);
  const MagAccelAlignmentResult r = FitMagToAccelRotation(d.acc, d.mag);
  ASSERT_EQ(r.status, CalibStatus::kConverged) << r.message;
  EXPECT_LT(AngleOf(r.R_A_M * R_true.transpose()), kExactRotTol_rad);
  EXPECT_NEAR(r.cos_angle, kUpNed.dot(kFieldNed), 1e-12);  // cos(90° + 58°) = −sin 58°
  EXPECT_LT(r.rms_residual, 1e-12);
  EXPECT_GT(r.initial_rms_residual, 1e-3);
  EXPECT_EQ(r.poses, 26);
  // the bench's kind of pose set determines every axis
  EXPECT_GT(r.observability.ratio, 0.3);
  EXPECT_LT(r.iterations, 10);
}

TEST(FitMagToAccelRotation, NoiseStaysWithinItsPredictedSigma) {
  const Eigen::Matrix3d R_true = Rot(Eigen::Vector3d(-0.007, 0.002, 0.008));
  // per-component noise 3e-4 of the magnitude (the bench's pose averages: ~3–5e-4 g)
  const MagData d = MagPoses(Poses(26), R_true, 3e-4, 7);
  const MagAccelAlignmentResult r = FitMagToAccelRotation(d.acc, d.mag);
  ASSERT_EQ(r.status, CalibStatus::kConverged) << r.message;
  const double err = AngleOf(r.R_A_M * R_true.transpose());
  // the three axes together, bounded at 5 of the weakest axis' σ
  EXPECT_LT(err, 5.0 * r.observability.weakest_sigma_rad) << err;
  EXPECT_LT(err, 1e-3);  // < 0.06°, against 0.63° of truth
  EXPECT_GT(AngleOf(R_true), 0.01);
}

TEST(FitMagToAccelRotation, PosesTurnedAboutOneAxisAreIllConditioned) {
  // every pose the first one turned about one world axis (north-by-down: not vertical, so the up
  // direction does change): the rotation about that axis does not change â·Rm̂
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.3, 0.4).normalized();
  const Eigen::Quaterniond q0 = Poses(5)[2];
  std::vector<Eigen::Quaterniond> q;
  for (int i = 0; i < 20; ++i)
    q.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(i * 0.31, axis)) * q0);
  const MagData d = MagPoses(q, Rot(Eigen::Vector3d(0.01, 0.0, 0.0)));
  const MagAccelAlignmentResult r = FitMagToAccelRotation(d.acc, d.mag);
  EXPECT_EQ(r.status, CalibStatus::kIllConditioned);
  EXPECT_NE(r.message.find("do not determine the rotation"), std::string::npos) << r.message;
  EXPECT_LT(r.observability.ratio, 1e-3);  // 0 at the true rotation; here evaluated at R = I
  // … and it names the axis: the turn axis in the sensor frame
  EXPECT_GT(std::abs(r.observability.weakest_axis.dot(q0.inverse() * axis)), 0.999);
}

TEST(FitMagToAccelRotation, TooFewPosesOrBadDataAreRefused) {
  const MagData d = MagPoses(Poses(4), Eigen::Matrix3d::Identity());
  MagAccelAlignmentResult r = FitMagToAccelRotation(d.acc, d.mag);
  EXPECT_EQ(r.status, CalibStatus::kIllConditioned);
  EXPECT_NE(r.message.find("fewer than min_poses"), std::string::npos) << r.message;
  // the same pose repeated is one pose
  const MagData one =
      MagPoses(std::vector<Eigen::Quaterniond>(10, Poses(3)[1]), Eigen::Matrix3d::Identity());
  EXPECT_EQ(FitMagToAccelRotation(one.acc, one.mag).status, CalibStatus::kIllConditioned);
  MagData bad = MagPoses(Poses(12), Eigen::Matrix3d::Identity());
  bad.mag[3].x() = NAN;
  r = FitMagToAccelRotation(bad.acc, bad.mag);
  EXPECT_EQ(r.status, CalibStatus::kIllConditioned);
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
  bad.mag.pop_back();
  EXPECT_EQ(FitMagToAccelRotation(bad.acc, bad.mag).status, CalibStatus::kIllConditioned);
  MagAccelAlignmentParams p;
  p.min_poses = 3;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.min_observability = 1.0;
  EXPECT_THROW(FitMagToAccelRotation(d.acc, d.mag, p), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Gyroscope → accelerometer

/// Moves between consecutive poses: a minimum-jerk turn about the fixed body axis of
TEST(FitGyroToAccel, RecoversAKnownTFromNoiseFreeMoves) {
  const Eigen::Matrix3d T = TrueT();
  const Eigen::Vector3d b(0.12, -0.08, 0.15);  // ≈ 7–9 °/s, the L3G4200D's zero-rate level
  const std::vector<GyroMove> moves = Moves(Poses(26), T, b, 200.0);
  const GyroAlignmentResult r = FitGyroToAccel(moves, b);
  ASSERT_EQ(r.status, CalibStatus::kConverged) << r.message;
  EXPECT_LT((r.T - T).cwiseAbs().maxCoeff(), kExactTTol) << r.T << "\nvs\n" << T;
  EXPECT_EQ(r.moves_used, 25);
  EXPECT_EQ(r.moves_saturated, 0);
  EXPECT_LT(r.rms_residual_rad, 1e-8);
  EXPECT_GT(r.initial_rms_residual_rad, 5e-3);
  EXPECT_GT(r.rcond, 0.05);
}

TEST(FitGyroToAccel, AtTheRecordingsRateAndNoiseTIsStillRecovered) {
  // 25 Hz, the L3G4200D's 0.03 °/s/√Hz at 25 Hz (σ = 2.6e-3 rad/s per sample)
  const Eigen::Matrix3d T = TrueT();
  const Eigen::Vector3d b(0.12, -0.08, 0.15);
  const std::vector<GyroMove> moves = Moves(Poses(26), T, b, 25.0, 1.0, 2.6e-3, 3);
  const GyroAlignmentResult r = FitGyroToAccel(moves, b);
  ASSERT_EQ(r.status, CalibStatus::kConverged) << r.message;
  // integrated noise over a 1 s move: ~2.6e-3·√(1/25)·√25 ≈ 5e-4 rad; over 25 moves turning
  // ~1–3 rad each the entries of T come out to ~1e-3
  EXPECT_LT((r.T - T).cwiseAbs().maxCoeff(), 2e-3);
  // and the error is what the fit's own σ says (‖e‖²/Σσ² ≈ χ²₉/9)
  EXPECT_LT((r.T - T).norm(), 2.5 * r.T_sigma.norm());
  EXPECT_GT(r.T_sigma.norm(), 1e-5);
  EXPECT_GT((Eigen::Matrix3d::Identity() - T).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(FitGyroToAccel, MovesAboutOneAxisAreIllConditioned) {
  // every pose the first turned about the sensor's z: the x and y columns of T are not seen
  const Eigen::Quaterniond q0 = Poses(5)[2];
  std::vector<Eigen::Quaterniond> q;
  for (int i = 0; i < 12; ++i)
    q.push_back(q0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * i, Eigen::Vector3d::UnitZ())));
  const GyroAlignmentResult r =
      FitGyroToAccel(Moves(q, TrueT(), Eigen::Vector3d::Zero(), 100.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(r.status, CalibStatus::kIllConditioned);
  EXPECT_NE(r.message.find("do not determine T"), std::string::npos) << r.message;
  EXPECT_LT(r.rcond, 1e-6);
}

TEST(FitGyroToAccel, TooFewMovesClippedMovesAndBadParams) {
  const std::vector<Eigen::Quaterniond> q = Poses(26);
  const Eigen::Vector3d b = Eigen::Vector3d::Zero();
  const std::vector<GyroMove> all = Moves(q, TrueT(), b, 100.0);
  GyroAlignmentResult r = FitGyroToAccel({all.begin(), all.begin() + 4}, b);
  EXPECT_EQ(r.status, CalibStatus::kIllConditioned);
  EXPECT_NE(r.message.find("fewer than min_moves"), std::string::npos) << r.message;
  // a rate at the range drops its move (and is counted)
  double peak = 0.0;
  for (const GyroMove& m : all)
    for (const auto& w : m.gyr_radps) peak = std::max(peak, w.cwiseAbs().maxCoeff());
  GyroAlignmentParams p;
  p.saturation_radps = 0.8 * peak;
  r = FitGyroToAccel(all, b, p);
  EXPECT_GT(r.moves_saturated, 0);
  EXPECT_EQ(r.moves_used + r.moves_saturated, 25);
  if (r.status == CalibStatus::kConverged) {
    EXPECT_LT((r.T - TrueT()).cwiseAbs().maxCoeff(), 1e-6);
  }
  p.saturation_radps = 1e-3;  // everything clipped
  r = FitGyroToAccel(all, b, p);
  EXPECT_EQ(r.status, CalibStatus::kIllConditioned);
  EXPECT_EQ(r.moves_saturated, 25);
  EXPECT_NE(r.message.find("dropped as clipped"), std::string::npos) << r.message;
  p = {};
  p.min_moves = 4;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = {};
  p.saturation_radps = -1.0;
  EXPECT_THROW(FitGyroToAccel(all, b, p), std::invalid_argument);
}

TEST(MovesBetweenIntervals, TakesTheSamplesFromOneHoldsEndToTheNextOnesStart) {
  std::vector<ImuSample> s(100);
  for (int i = 0; i < 100; ++i) s[i].t_s = 0.04 * i, s[i].gyr_radps = Eigen::Vector3d(i, 0, 0);
  std::vector<StaticInterval> iv(3);
  iv[0].t_begin_s = 0.0, iv[0].t_end_s = 0.8;
  iv[1].t_begin_s = 1.6, iv[1].t_end_s = 2.0;
  iv[2].t_begin_s = 3.2, iv[2].t_end_s = 3.96;
  const std::vector<Eigen::Vector3d> acc = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                            Eigen::Vector3d::UnitZ()};
  const std::vector<GyroMove> m = MovesBetweenIntervals(s, iv, acc);
  ASSERT_EQ(m.size(), 2u);
  ASSERT_EQ(m[0].t_s.size(), 21u);  // samples 20 … 40
  EXPECT_EQ(m[0].gyr_radps.front().x(), 20.0);
  EXPECT_EQ(m[0].gyr_radps.back().x(), 40.0);
  EXPECT_EQ(m[1].gyr_radps.front().x(), 50.0);
  EXPECT_EQ(m[1].gyr_radps.back().x(), 80.0);
  EXPECT_EQ(m[0].acc_begin, acc[0]);
  EXPECT_EQ(m[1].acc_end, acc[2]);
  EXPECT_THROW(MovesBetweenIntervals(s, iv, {acc[0]}), std::invalid_argument);
}

}  // namespace
}  // namespace armsim::tracker
