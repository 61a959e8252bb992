#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// From the run folder's frames back into MuJoCo's world, for drawing. The inverse of
/// sim/model/frames.h: R_mj_ned = R_ned_mj = diag(−1, 1, −1) (a 180° turn about y is its own
/// inverse).
namespace armsim::render {

/// q_mj_ned: maps NED vectors into the MuJoCo world.
Eigen::Quaterniond QuatMjFromNed();
/// A NED vector in the MuJoCo world.
Eigen::Vector3d MjFromNed(const Eigen::Vector3d& v_ned);
/// q_mj_b from q_ned_b (both map body-frame vectors into the named world).
Eigen::Quaterniond MjFromNed(const Eigen::Quaterniond& q_ned_b);
/// A point stored relative to the shoulder in NED, as a MuJoCo world position.
Eigen::Vector3d MjPointFromNed(const Eigen::Vector3d& shoulder_mj, const Eigen::Vector3d& p_ned);

}  // namespace armsim::render
