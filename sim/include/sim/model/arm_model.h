#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>

/// Names and indices of the arm model's parts (models/arm.xml), looked up once.
namespace armsim::sim {

/// Joint order used by every motion: the model's hinge order.
enum ArmJoint : int {
  kShoulderFlexion = 0,
  kShoulderAbduction,
  kShoulderRotation,
  kElbowFlexion,
  kElbowCarrying,
  kForearmPronation,
  kArmDof
};
/// Scenario/model names of the joints, in ArmJoint order.
extern const std::array<const char*, kArmDof> kArmJointNames;

/// Resolved ids; throws std::runtime_error when the model lacks a part or has other joints.
struct ArmModel {
  explicit ArmModel(const mjModel* m);
  const mjModel* m;
  std::array<int, kArmDof> jnt_id{};    ///< joint id of each joint
  std::array<int, kArmDof> qpos_adr{};  ///< qpos index of each joint
  std::array<int, kArmDof> dof_adr{};   ///< qvel index of each joint
  int body_upper = -1, body_fore = -1;
  int site_shoulder = -1, site_wrist = -1, site_imu_upper = -1, site_imu_fore = -1;
  /// Sensor addresses in sensordata: acc, gyro, mag per IMU (3 values each).
  int upper_acc = -1, upper_gyr = -1, upper_mag = -1, fore_acc = -1, fore_gyr = -1, fore_mag = -1;
  double upper_length_m = 0.0;  ///< shoulder → elbow, from the model
  double fore_length_m = 0.0;   ///< elbow → wrist site, from the model
  /// Joint index by name, or −1.
  static int JointIndex(const std::string& name);
};

}  // namespace armsim::sim
