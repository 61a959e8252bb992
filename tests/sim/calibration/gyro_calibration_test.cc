#include "sim/calibration/gyro_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "../tracker/gyro_synthetic.h"
#include "calibration/json_matrix.h"
#include "tracker/rotation.h"
#include "tracker/static_detector.h"

namespace armsim::sim {
namespace {

using testing::MatrixOf;
using tracker::ImuSample;

constexpr double kG = 9.80665;
constexpr double kRateHz = 100.0, kHoldS = 3.0, kMoveS = 1.5, kWindowS = 0.5;
constexpr double kGyroSigma = 2e-3;  // rad/s per sample at 100 Hz (≈ 0.011 °/s/√Hz)
constexpr double kAccSigma = 0.02;   // m/s² per sample

/// A whole static-pose session as a recording: hold, minimum-jerk move, hold, … through `poses`
/// (sensor → world, NED), turned about the sensor's own origin (no linear acceleration): the
/// accelerometer reads g·(q⁻¹·up) exactly plus white noise; the gyro K·ω + b + white noise with
/// K = T_true⁻¹, so T_true is the correction the fit must find (the accelerometer is ideal, so
/// its frame is the sensor's).
std::vector<ImuSample> Session(const std::vector<Eigen::Quaterniond>& poses,
                               const Eigen::Matrix3d& T_true, const Eigen::Vector3d& b,
                               unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto noise = [&](double s) { return Eigen::Vector3d(s * n(rng), s * n(rng), s * n(rng)); };
  const Eigen::Matrix3d K = T_true.inverse();
  const Eigen::Vector3d up = tracker::gyro_synthetic::kUp;
  std::vector<ImuSample> out;
  double t = 0.0;
  auto emit = [&](const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
    ImuSample s;
    s.t_s = t;
    s.acc_mps2 = kG * (q.inverse() * up) + noise(kAccSigma);
    s.gyr_radps = K * w + b + noise(kGyroSigma);
    out.push_back(s);
    t += 1.0 / kRateHz;
  };
  const int hold = static_cast<int>(kHoldS * kRateHz), move = static_cast<int>(kMoveS * kRateHz);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (int k = 0; k < hold; ++k) emit(poses[i], Eigen::Vector3d::Zero());
    if (i + 1 == poses.size()) break;
    Eigen::Quaterniond d = (poses[i].inverse() * poses[i + 1]).normalized();
    if (d.w() < 0.0) d.coeffs() = -d.coeffs();
    const Eigen::Vector3d phi = tracker::RotationVectorFromQuat(d);
    for (int k = 0; k < move; ++k) {
      const double tau = (k + 0.5) / move;
      const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
      const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / kMoveS;
      emit(poses[i] * tracker::QuatFromRotationVector(s * phi), ds * phi);
    }
  }
  return out;
}

std::vector<tracker::StaticInterval> Detect(const std::vector<ImuSample>& s) {
  tracker::StaticDetectorParams p;
  p.window_s = kWindowS;
  p.acc_noise_mps2 = kAccSigma;
  p.min_interval_s = 0.5;
  return tracker::DetectStatic(s, p);
}

TEST(RunGyroCalibration, ASessionIsFittedAndItsMovesScored) {
  const auto poses = tracker::gyro_synthetic::Poses(26);
  const Eigen::Matrix3d T = tracker::gyro_synthetic::TrueT();
  const std::vector<ImuSample> s = Session(poses, T, Eigen::Vector3d(0.02, -0.01, 0.015), 1);
  const auto iv = Detect(s);
  ASSERT_EQ(iv.size(), 26u);
  const Json j = RunGyroCalibration(s, iv, tracker::AccelCalibration{}, 5);
  ASSERT_EQ(j["status"], "converged") << j.dump();
  EXPECT_EQ(j["moves_used"], 25);
  EXPECT_EQ(j["bias_during_moves"], "adjacent_holds");
  EXPECT_NEAR(j["bias_radps"][0].get<double>(), 0.02, 1e-3);
  EXPECT_LT(j["angle_error_deg"]["fitted"]["rms_deg"].get<double>(),
            0.2 * j["angle_error_deg"]["raw"]["rms_deg"].get<double>());
  EXPECT_EQ(j["heldout"]["failed_folds"], 0);
}

/// What the noise allows, derived: the residual of move k is r = δθ × v plus the two holds'
/// direction noise. δθ (per axis) gathers the gyro's white noise integrated over the move
/// (σ_g²·h·T_k, trapezoid rule) and the error of the move's offset, the mean of two holds' means
/// (σ_g²/(2·N_h) per axis, times T_k²); a hold's mean direction has σ_a/(g·√N_h) per axis. Two
/// components of each are perpendicular to v: E|r|² = 2·(σ_θ² + 2·σ_dir²), less the 9 of 2·m
/// degrees of freedom the fit takes. The fit's own T_sigma rests on its residuals; over 10
/// seeds the error must be what both say.
TEST(RunGyroCalibration, RecoversTWithinWhatTheNoiseAllows) {
  const auto poses = tracker::gyro_synthetic::Poses(26);
  const Eigen::Matrix3d T = tracker::gyro_synthetic::TrueT();
  double chi2 = 0.0, sum_ratio = 0.0, err_sum = 0.0, sigma_sum = 0.0;
  const int seeds = 10;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::vector<ImuSample> s = Session(poses, T, Eigen::Vector3d(0.02, -0.01, 0.015), seed);
    const auto iv = Detect(s);
    ASSERT_EQ(iv.size(), 26u) << seed;
    const Json j = RunGyroCalibration(s, iv, tracker::AccelCalibration{}, 5);
    ASSERT_EQ(j["status"], "converged") << j.dump();
    const Eigen::Matrix3d e = MatrixOf(j["T"]) - T, sig = MatrixOf(j["T_sigma"]);
    chi2 += e.cwiseQuotient(sig).squaredNorm();
    err_sum += e.norm();
    sigma_sum += sig.norm();
    // the predicted residual from the noise densities and the session's timing
    double pred = 0.0;
    const double h = 1.0 / kRateHz;
    for (std::size_t k = 0; k + 1 < iv.size(); ++k) {
      const double t_move = iv[k + 1].t_begin_s - iv[k].t_end_s;
      const double n_h = 0.5 * (iv[k].samples + iv[k + 1].samples);
      const double s_theta2 = kGyroSigma * kGyroSigma * (h * t_move + t_move * t_move / (2 * n_h));
      const double s_dir2 = kAccSigma * kAccSigma / (kG * kG * n_h);
      pred += 2.0 * (s_theta2 + 2.0 * s_dir2);
    }
    const double m = static_cast<double>(iv.size() - 1);
    pred = std::sqrt(pred / m * (2.0 * m - 9.0) / (2.0 * m));
    // rms_residual is in degrees of angle here: back to the chord, rad
    const double measured = j["angle_error_deg"]["fitted"]["rms_deg"].get<double>() / 57.29577951;
    sum_ratio += measured / pred;
  }
  const double ratio = sum_ratio / seeds, chi2_per = chi2 / (9.0 * seeds);
  std::printf(
      "residual measured/predicted %.3f; ‖T − T_true‖ mean %.2e vs T_sigma %.2e; "
      "χ²/dof %.2f\n",
      ratio, err_sum / seeds, sigma_sum / seeds, chi2_per);
  // 10 × 25 moves × 2 components: the residual's RMS is known to ≈ 3 %; ±15 % is 5σ
  EXPECT_NEAR(ratio, 1.0, 0.15);
  // χ² of 90: ±15 % σ; consecutive moves share a hold, which the fit's σ ignores (up to ~2.5×
  // in variance on the bench)
  EXPECT_GT(chi2_per, 0.5);
  EXPECT_LT(chi2_per, 2.5);
}

TEST(RunGyroCalibration, TooFewPosesOrNoneAreIllConditioned) {
  const auto poses = tracker::gyro_synthetic::Poses(4);
  const std::vector<ImuSample> s =
      Session(poses, tracker::gyro_synthetic::TrueT(), Eigen::Vector3d::Zero(), 3);
  const Json j = RunGyroCalibration(s, Detect(s), tracker::AccelCalibration{}, 5);
  EXPECT_EQ(j["status"], "ill_conditioned");
  EXPECT_FALSE(j.contains("T"));
  const Json none = RunGyroCalibration(s, {}, tracker::AccelCalibration{}, 5);
  EXPECT_EQ(none["status"], "ill_conditioned");
}

TEST(GyroMoveBias, NamesRoundTrip) {
  for (GyroMoveBias b : {GyroMoveBias::kAdjacentHolds, GyroMoveBias::kInitialRest}) {
    GyroMoveBias back{};
    ASSERT_TRUE(FromString(ToString(b), back));
    EXPECT_EQ(back, b);
  }
  GyroMoveBias x{};
  EXPECT_FALSE(FromString("rest", x));
}

}  // namespace
}  // namespace armsim::sim
