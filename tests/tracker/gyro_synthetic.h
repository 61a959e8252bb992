#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "tracker/rotation.h"
#include "tracker/triad_alignment.h"

/// Synthetic static-pose sessions for the gyro-alignment tests and armsim_calib_bench: poses on a
/// Fibonacci sphere, minimum-jerk moves between them measured by a gyro whose correction into
/// the accelerometer's frame is a known T. World NED, up = (0, 0, −1).
namespace armsim::tracker::gyro_synthetic {

inline const Eigen::Vector3d kUp(0.0, 0.0, -1.0);

/// n orientations (sensor → world): "up" in the sensor frame on a Fibonacci sphere, each turned
/// about up by a golden-angle step, so that the field's directions spread as well.
inline std::vector<Eigen::Quaterniond> Poses(int n) {
  std::vector<Eigen::Quaterniond> q;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d up_sensor(r * std::cos(golden * i), r * std::sin(golden * i), z);
    const Eigen::Quaterniond r0 = Eigen::Quaterniond::FromTwoVectors(up_sensor, kUp);
    q.push_back(
        (Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * golden * i + 0.3, kUp)) * r0).normalized());
  }
  return q;
}

/// q_i⁻¹q_{i+1} over move_s, sampled at hz, measured as ω_m = T_true⁻¹·ω + b (the gyro whose
/// correction into the accelerometer frame is T_true), with the accelerometer's up at each end.
inline std::vector<GyroMove> Moves(const std::vector<Eigen::Quaterniond>& q,
                                   const Eigen::Matrix3d& T_true, const Eigen::Vector3d& b,
                                   double hz, double move_s = 1.0, double gyro_noise = 0.0,
                                   unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d K = T_true.inverse();
  std::vector<GyroMove> out;
  for (std::size_t i = 0; i + 1 < q.size(); ++i) {
    Eigen::Quaterniond d = (q[i].inverse() * q[i + 1]).normalized();
    if (d.w() < 0.0) d.coeffs() = -d.coeffs();
    const Eigen::AngleAxisd aa(d);
    const Eigen::Vector3d phi = aa.angle() * aa.axis();
    GyroMove mv;
    mv.acc_begin = 9.81 * (q[i].inverse() * kUp);
    mv.acc_end = 9.81 * (q[i + 1].inverse() * kUp);
    const int steps = static_cast<int>(std::lround(move_s * hz));
    for (int k = -2; k <= steps + 2; ++k) {  // a little of each hold on either side
      const double tau = std::clamp(k / (move_s * hz), 0.0, 1.0);
      const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / move_s;
      const Eigen::Vector3d jitter(n(rng), n(rng), n(rng));
      mv.t_s.push_back(100.0 * static_cast<double>(i) + k / hz);
      mv.gyr_radps.push_back(K * (ds * phi) + b + gyro_noise * jitter);
    }
    out.push_back(std::move(mv));
  }
  return out;
}

inline Eigen::Matrix3d TrueT() {
  // 2 % scale errors, ±0.5° cross-axis and a 0.6° rotation gyro → accelerometer
  Eigen::Matrix3d K;
  K << 1.02, -0.006, 0.004, 0.008, 0.985, -0.003, -0.005, 0.007, 1.012;
  return QuatFromRotationVector(Eigen::Vector3d(0.006, -0.004, 0.008)).toRotationMatrix() *
         K.inverse();
}

}  // namespace armsim::tracker::gyro_synthetic
