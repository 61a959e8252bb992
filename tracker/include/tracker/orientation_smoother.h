#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// Zero-phase smoothing of an orientation stream by Gaussian-weighted local quadratic regression
/// (a Savitzky–Golay filter with Gaussian weights, on the rotation group): the orientations near
/// a centre sample are taken into the tangent space at it (the rotation vector of q_c⁻¹ ⊗ q_j),
/// a quadratic in time is fitted there by weighted least squares, and its value at the centre
/// time is mapped back. A quadratic keeps the curvature of the motion itself (an arm that
/// accelerates): a plain weighted mean would round a reach off by ½σ²·(angular acceleration);
/// what the fit removes is the faster wobble around it (skin-mounted sensors, 0.5–5 Hz).
namespace armsim::tracker {

class OrientationSmoother {
 public:
  /// σ of the Gaussian weights, s (> 0). Samples further than reach_s() are given weight 0.
  explicit OrientationSmoother(double sigma_s);
  double reach_s() const { return 3.0 * sigma_s_; }

  /// Starts a fit at the centre sample (time t_c_s, orientation q_c).
  void Begin(double t_c_s, const Eigen::Quaterniond& q_c);
  /// Adds one neighbour (the centre too); further than reach_s() from the centre: ignored.
  void Add(double t_s, const Eigen::Quaterniond& q);
  /// The fitted orientation at the centre time. With fewer than three distinct times in reach
  /// the fit falls back to the weighted mean (degree 0), with none to the centre itself.
  Eigen::Quaterniond Result() const;

 private:
  double sigma_s_;
  double t_c_s_ = 0.0;
  Eigen::Quaterniond q_c_ = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d S_ = Eigen::Matrix3d::Zero();  ///< Σ w·φφᵀ, φ = (1, x, x²), x in σ
  Eigen::Matrix3d B_ = Eigen::Matrix3d::Zero();  ///< Σ w·φ·vᵀ, v the tangent-space rotation vector
};

}  // namespace armsim::tracker
