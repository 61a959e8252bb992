#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "tracker/imu_sample.h"
#include "tracker/rotation.h"

/// Synthetic single-IMU recordings for the QuatFilter and QuatSmoother tests: a sensor turned by
/// a known body rate, its ideal readings (NED, a 58° dip field) plus bias, white noise, a linear
/// acceleration and a hard-iron offset as asked, and the true orientation at every sample.
namespace armsim::tracker::quat_synthetic {

inline constexpr double kGravity_mps2 = 9.80665;
inline constexpr double kFieldNorth_uT = 27.6;  // horizontal component H, NED x
inline constexpr double kFieldDown_uT = 44.1;   // vertical component V, NED z (dip 58°)

inline Eigen::Quaterniond Quat(double roll_deg, double pitch_deg, double yaw_deg) {
  EulerZyx e;
  e.roll_rad = roll_deg * kRadPerDeg;
  e.pitch_rad = pitch_deg * kRadPerDeg;
  e.yaw_rad = yaw_deg * kRadPerDeg;
  return QuatFromEuler(e);
}

inline const Eigen::Vector3d kField_uT(kFieldNorth_uT, 0.0, kFieldDown_uT);

// ideal readings of a sensor at q_world_sensor: specific force Rᵀ·(0,0,−g), field Rᵀ·(H,0,V).
inline ImuSample IdealSample(const Eigen::Quaterniond& q_world_sensor, double t_s,
                             const Eigen::Vector3d& gyr_radps = Eigen::Vector3d::Zero(),
                             const Eigen::Vector3d& field_world_uT = kField_uT) {
  const Eigen::Quaterniond q_sensor_world = q_world_sensor.normalized().conjugate();
  ImuSample s;
  s.t_s = t_s;
  s.gyr_radps = gyr_radps;
  s.acc_mps2 = q_sensor_world * Eigen::Vector3d(0.0, 0.0, -kGravity_mps2);
  s.mag_uT = q_sensor_world * field_world_uT;
  return s;
}

// a smoothly varying body rate that sweeps the sensor through most orientations.
inline Eigen::Vector3d RichRate(double t_s) {
  return Eigen::Vector3d(0.9 * std::sin(0.50 * t_s), 0.7 * std::sin(0.31 * t_s + 1.0),
                         1.1 * std::cos(0.23 * t_s));
}

struct Recording {
  std::vector<ImuSample> samples;
  std::vector<Eigen::Quaterniond> truth;  // q_world_sensor at each sample
};

struct SimOptions {
  double rate_hz = 100.0;
  double duration_s = 60.0;
  Eigen::Quaterniond q0 = Quat(10.0, -20.0, 30.0);
  Eigen::Vector3d (*rate)(double) = RichRate;
  Eigen::Vector3d gyr_bias_radps = Eigen::Vector3d::Zero();
  double gyr_noise_radps = 0.0;
  double acc_noise_mps2 = 0.0;
  double mag_noise_uT = 0.0;
  double lin_acc_mps2 = 0.0;  // amplitude of a world-frame sinusoidal linear acceleration
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();
  double hard_iron_from_s = 0.0;
  double hard_iron_until_s = 1e9;
  unsigned seed = 1;
};

// the truth is integrated in 20 exact sub-steps per sample, so the filter's own trapezoidal step
// is not the reference.
inline Recording Simulate(const SimOptions& o) {
  Recording rec;
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  // the explicit return type keeps the product from being a lazy expression over a temporary.
  const auto noise = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)) * sigma;
  };
  const double dt_s = 1.0 / o.rate_hz;
  const int steps = static_cast<int>(o.duration_s * o.rate_hz);
  constexpr int kSub = 20;
  Eigen::Quaterniond q = o.q0;
  for (int k = 0; k <= steps; ++k) {
    const double t_s = k * dt_s;
    if (k > 0) {
      for (int j = 0; j < kSub; ++j) {
        const double tm_s = t_s - dt_s + (j + 0.5) * dt_s / kSub;
        q = (q * QuatFromRotationVector(o.rate(tm_s) * (dt_s / kSub))).normalized();
      }
    }
    const Eigen::Vector3d lin_world_mps2 =
        o.lin_acc_mps2 *
        Eigen::Vector3d(std::sin(2.1 * t_s), std::cos(1.7 * t_s), 0.5 * std::sin(2.9 * t_s));
    ImuSample s = IdealSample(q, t_s, o.rate(t_s) + o.gyr_bias_radps);
    s.acc_mps2 += q.conjugate() * lin_world_mps2;
    if (t_s >= o.hard_iron_from_s && t_s < o.hard_iron_until_s) s.mag_uT += o.hard_iron_uT;
    s.gyr_radps += noise(o.gyr_noise_radps);
    s.acc_mps2 += noise(o.acc_noise_mps2);
    s.mag_uT += noise(o.mag_noise_uT);
    rec.samples.push_back(s);
    rec.truth.push_back(q);
  }
  return rec;
}

inline Eigen::Vector3d ZeroRate(double) { return Eigen::Vector3d::Zero(); }

}  // namespace armsim::tracker::quat_synthetic
