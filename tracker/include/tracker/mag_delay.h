#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

/// How far a magnetometer's samples lag the gyro's, estimated from the recording itself.
///
/// The earth's field is fixed in the world, so in the sensor frame it turns as the gyro says:
/// ṁ = −ω × m. A field sampled δ late reads m(t − δ) ≈ m(t) + δ·(ω × m). Over a short window
/// (t_j, t_i] the field at t_j, carried to t_i by the orientation change R_iᵀR_j, predicts the one
/// at t_i; a delay leaves the residual r = m_i − R_iᵀR_j·m_j ≈ δ·(u_i − R_iᵀR_j·u_j), u = ω × m,
/// linear in δ. Least squares over the recording (with a long forgetting memory) gives δ, shrunk
/// toward 0 by a prior of `prior_sd_s` (delays of MEMS parts' channels are milliseconds to tens of
/// milliseconds): the estimate stays 0 until the sensor has turned enough to show one. Real parts
/// do lag: a magnetometer's own conversion and filter run apart from the gyro's (BROAD's IMU:
/// about 10 ms). Only samples judged undisturbed by the caller are used.
namespace armsim::tracker {

class MagDelayEstimator {
 public:
  /// samples remembered for the window: it spans window_s or kCapacity − 1 samples, whichever is
  /// shorter (52 ms at 285 Hz); small, because the filter's state (which holds this) is copied
  static constexpr int kCapacity = 16;

  struct Settings {
    double window_s = 0.1;     ///< the span (t_j, t_i] of one residual
    double memory_s = 120.0;   ///< forgetting time constant of the sums
    double prior_sd_s = 0.02;  ///< σ of the zero-mean prior on the delay
    double max_abs_s = 0.1;    ///< the estimate is clamped to ±this
  };

  /// Feeds one sample: the filter's orientation (sensor → world) after it, the field as measured
  /// (sensor frame), the rate without bias (sensor frame), the sample time and the step to it;
  /// `usable`: the field is the earth's (not disturbed, no offset removed). Does not allocate.
  void Add(const Eigen::Quaterniond& q_world_sensor, const Eigen::Vector3d& mag_uT,
           const Eigen::Vector3d& rate_radps, double t_s, double dt_s, bool usable,
           const Settings& settings);
  /// The posterior-mean delay, s (positive: the field lags the gyro); 0 before any evidence.
  double delay_s() const { return delay_s_; }
  /// Its posterior standard deviation, s (0 before the first usable pair of samples).
  double sd_s() const { return sd_s_; }
  /// Forgets everything.
  void Reset();
  /// For samples fed backwards in time (QuatFilter::ReverseTime): a late field then reads early,
  /// so the delay changes sign; the window's samples are forgotten.
  void ReverseTime();

 private:
  struct Entry {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    Eigen::Vector3d m = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero();
    double t_s = 0.0;
    bool usable = false;
  };
  std::array<Entry, kCapacity> ring_{};
  int newest_ = -1, count_ = 0;
  double s_jj_ = 0.0, s_jr_ = 0.0, s_rr_ = 0.0, n_ = 0.0;  ///< Σ J·J, Σ J·r, Σ r·r, count
  double delay_s_ = 0.0, sd_s_ = 0.0;
};

}  // namespace armsim::tracker
