#include "tracker/arm_kinematics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
void ArmGeometry::Validate() const {
  const ParamCheck check("ArmGeometry");
  check.Positive("upper_length_m", upper_length_m);
  check.Positive("fore_length_m", fore_length_m);
}

ArmPose ForwardKinematics(const Eigen::Quaterniond& q_world_upper,
                          const Eigen::Quaterniond& q_world_fore, const ArmGeometry& geometry) {
  ArmPose pose;
  // eq. (14): the elbow sits L1 along the upper arm's x axis from the fixed shoulder.
  pose.elbow_m = q_world_upper.normalized() * Eigen::Vector3d(geometry.upper_length_m, 0.0, 0.0);
  // eq. (15): the wrist sits L2 along the forearm's x axis from the elbow.
  pose.wrist_m =
      pose.elbow_m + q_world_fore.normalized() * Eigen::Vector3d(geometry.fore_length_m, 0.0, 0.0);
  return pose;
}

ElbowAngles ElbowAnglesFrom(const Eigen::Quaterniond& q_world_upper,
                            const Eigen::Quaterniond& q_world_fore) {
  const Eigen::Quaterniond q_upper_fore =
      q_world_upper.normalized().conjugate() * q_world_fore.normalized();
  // Rot(−Z, flexion)·Rot(Y, carrying)·Rot(X, pronation) is the eq. (10) chain with
  // (yaw, pitch, roll) = (−flexion, carrying, pronation).
  const EulerZyx e = EulerFromQuat(q_upper_fore);
  ElbowAngles angles;
  angles.flexion_rad = WrapAngle(-e.yaw_rad);
  angles.carrying_rad = e.pitch_rad;
  angles.pronation_rad = e.roll_rad;
  return angles;
}

Eigen::Quaterniond QuatUpperFore(const ElbowAngles& angles) {
  EulerZyx e;
  e.roll_rad = angles.pronation_rad;
  e.pitch_rad = angles.carrying_rad;
  e.yaw_rad = -angles.flexion_rad;
  return QuatFromEuler(e);
}

}  // namespace armsim::tracker
