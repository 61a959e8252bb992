#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tracker/accel_calibration.h"

/// Synthetic accelerometer-calibration data shared by the calibration tests and
/// armsim_calib_table: true K, b drawn like an ADXL345, poses on a Fibonacci sphere, white noise
/// on the pose averages. Everything in g.
namespace armsim::tracker::calib_synthetic {

/// ADXL345-like truth: scale 1 ± 10 %, cross-axis ± 1 %, bias up to ± 0.15 g per axis.
inline AccelCalibration DrawTruth(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) K(r, c) = r == c ? 1.0 + 0.10 * u(rng) : 0.01 * u(rng);
  }
  Eigen::Vector3d b;
  for (int i = 0; i < 3; ++i) b[i] = 0.15 * u(rng);
  return AccelCalibration::FromK(K, b);
}

/// n unit directions on a Fibonacci sphere, turned by `twist_rad` about z (a different twist gives
/// a held-out set that shares no pose with the fit set).
inline std::vector<Eigen::Vector3d> FibonacciSphere(int n, double twist_rad = 0.0) {
  std::vector<Eigen::Vector3d> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i + twist_rad;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

/// Measured pose averages a_m = K a + b + σ·N(0, I) for unit directions a.
inline std::vector<Eigen::Vector3d> Measure(const AccelCalibration& truth,
                                            const std::vector<Eigen::Vector3d>& directions,
                                            double sigma_g, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& a : directions) {
    out.push_back(truth.K * a + truth.b_g + sigma_g * Eigen::Vector3d(n(rng), n(rng), n(rng)));
  }
  return out;
}

/// The rotation the magnitude objective cannot see: nearest rotation to C_fit·K_true.
inline Eigen::Matrix3d AligningRotation(const AccelCalibration& fit,
                                        const AccelCalibration& truth) {
  const Eigen::Matrix3d M = fit.C * truth.K;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

/// Worst tilt error the calibration itself makes, rad: over `n` noise-free directions a, the angle
/// between Rᵀ·C_fit(K a + b) and a, R = AligningRotation (the unobservable rotation removed).
inline double TiltError_rad(const AccelCalibration& fit, const AccelCalibration& truth,
                            int n = 400) {
  const Eigen::Matrix3d R = AligningRotation(fit, truth);
  double worst = 0.0;
  for (const Eigen::Vector3d& a : FibonacciSphere(n, 0.3)) {
    const Eigen::Vector3d c = R.transpose() * fit.Correct(truth.K * a + truth.b_g);
    worst = std::max(worst, std::atan2(c.cross(a).norm(), c.dot(a)));
  }
  return worst;
}

/// One trial: fit poses, held-out poses (same σ, other directions), the floor.
struct Trial {
  AccelCalibration truth;
  std::vector<Eigen::Vector3d> fit_poses_g;
  std::vector<Eigen::Vector3d> held_out_g;
  double floor_std_g = 0.0;  ///< std of |a| of the held-out poses corrected with the truth
};

inline Trial MakeTrial(std::uint64_t seed, int poses = 30, double sigma_g = 0.01,
                       int held_out = 300) {
  Trial t;
  t.truth = DrawTruth(seed);
  t.fit_poses_g = Measure(t.truth, FibonacciSphere(poses), sigma_g, seed * 7919 + 1);
  t.held_out_g = Measure(t.truth, FibonacciSphere(held_out, 1.234), sigma_g, seed * 7919 + 2);
  t.floor_std_g = ComputeMagnitudeStats(t.held_out_g, t.truth).std;
  return t;
}

}  // namespace armsim::tracker::calib_synthetic
