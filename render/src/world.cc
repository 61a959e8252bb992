#include "render/world.h"

namespace armsim::render {

Eigen::Quaterniond QuatMjFromNed() {
  return Eigen::Quaterniond(0.0, 0.0, -1.0, 0.0);  // (w, x, y, z): −180° about y
}

Eigen::Vector3d MjFromNed(const Eigen::Vector3d& v_ned) {
  return Eigen::Vector3d(-v_ned.x(), v_ned.y(), -v_ned.z());
}

Eigen::Quaterniond MjFromNed(const Eigen::Quaterniond& q_ned_b) {
  return (QuatMjFromNed() * q_ned_b).normalized();
}

Eigen::Vector3d MjPointFromNed(const Eigen::Vector3d& shoulder_mj, const Eigen::Vector3d& p_ned) {
  return shoulder_mj + MjFromNed(p_ned);
}

}  // namespace armsim::render
