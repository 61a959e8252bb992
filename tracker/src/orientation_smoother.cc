#include "tracker/orientation_smoother.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "tracker/rotation.h"

namespace armsim::tracker {

OrientationSmoother::OrientationSmoother(double sigma_s) : sigma_s_(sigma_s) {
  if (!(sigma_s > 0.0 && std::isfinite(sigma_s)))
    throw std::invalid_argument("OrientationSmoother: sigma_s must be finite and > 0");
}

void OrientationSmoother::Begin(double t_c_s, const Eigen::Quaterniond& q_c) {
  t_c_s_ = t_c_s;
  q_c_ = q_c;
  S_.setZero();
  B_.setZero();
}

void OrientationSmoother::Add(double t_s, const Eigen::Quaterniond& q) {
  const double x = (t_s - t_c_s_) / sigma_s_;  // in σ: the normal equations stay well scaled
  if (std::abs(x) > 3.0) return;
  const double w = std::exp(-0.5 * x * x);
  const Eigen::Vector3d phi(1.0, x, x * x);
  const Eigen::Vector3d v = RotationVectorFromQuat(q_c_.conjugate() * q);
  S_.noalias() += w * phi * phi.transpose();
  B_.noalias() += w * phi * v.transpose();
}

Eigen::Quaterniond OrientationSmoother::Result() const {
  if (!(S_(0, 0) > 0.0)) return q_c_;
  Eigen::Vector3d a = B_.row(0).transpose() / S_(0, 0);  // the weighted mean
  // three distinct times make S positive definite; judge it by its conditioning
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(S_);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() &&
      ldlt.vectorD().minCoeff() > 1e-9 * ldlt.vectorD().maxCoeff()) {
    a = ldlt.solve(B_).row(0).transpose();  // the fitted quadratic's value at x = 0
  }
  return (q_c_ * QuatFromRotationVector(a)).normalized();
}

}  // namespace armsim::tracker
