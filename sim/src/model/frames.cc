#include "sim/model/frames.h"

#include <cmath>

namespace armsim::sim {

Eigen::Quaterniond QuatNedFromMj() {
  return Eigen::Quaterniond(0.0, 0.0, 1.0, 0.0);  // (w, x, y, z): 180° about y
}

Eigen::Vector3d NedFromMj(const Eigen::Vector3d& v_mj) {
  return Eigen::Vector3d(-v_mj.x(), v_mj.y(), -v_mj.z());
}

Eigen::Quaterniond NedFromMj(const Eigen::Quaterniond& q_mj_b) {
  return (QuatNedFromMj() * q_mj_b).normalized();
}

const Eigen::Quaterniond& QuatEnuFromNed() {
  static const Eigen::Quaterniond q(0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0);
  return q;
}

}  // namespace armsim::sim
