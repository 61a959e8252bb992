#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// Arm geometry from the segment orientations (paper §3) and the elbow's joint angles.
/// Segment frames as in the paper: arm stretched forward, palm down → X distal, Y down, Z = X × Y.
namespace armsim::tracker {

struct ArmGeometry {
  double upper_length_m = 0.30;  ///< shoulder → elbow, L1, m
  double fore_length_m = 0.30;   ///< elbow → wrist, L2, m
  void Validate() const;         ///< throws ParamError naming the field
};

/// Joint positions in the world frame, relative to the (fixed) shoulder.
struct ArmPose {
  Eigen::Vector3d elbow_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist_m = Eigen::Vector3d::Zero();
};

/// Eq. (14): P_e = R_upper·[L1,0,0]ᵀ; eq. (15): P_w = R_fore·[L2,0,0]ᵀ + P_e.
ArmPose ForwardKinematics(const Eigen::Quaterniond& q_world_upper,
                          const Eigen::Quaterniond& q_world_fore, const ArmGeometry& geometry);

/// The elbow's rotation split into the model's joint chain (models/arm.xml):
/// R_upper_fore = Rot(−Z, flexion) · Rot(Y, carrying) · Rot(X, pronation).
/// flexion > 0 bends the forearm toward −Y_upper; carrying is the small third rotation (the paper's
/// α, zero when eq. 16 holds exactly); pronation > 0 turns the palm from down toward medial/up
/// (supination direction of a right arm).
struct ElbowAngles {
  double flexion_rad = 0.0;
  double carrying_rad = 0.0;
  double pronation_rad = 0.0;
};
ElbowAngles ElbowAnglesFrom(const Eigen::Quaterniond& q_world_upper,
                            const Eigen::Quaterniond& q_world_fore);
/// Inverse of ElbowAnglesFrom: q_upper_fore.
Eigen::Quaterniond QuatUpperFore(const ElbowAngles& angles);

}  // namespace armsim::tracker
