#pragma once

#include <vector>

#include "tracker/arm_kinematics.h"
#include "tracker/euler_kf.h"
#include "tracker/imu_sample.h"

/// The whole tracker for a two-IMU arm: one attitude filter per segment, forward kinematics and the
/// elbow's angles. Sensor frame = segment frame (the mounting estimate comes later).
namespace armsim::tracker {

struct ArmTrackerParams {
  EulerKfParams upper;   ///< filter of the upper-arm IMU
  EulerKfParams fore;    ///< filter of the forearm IMU
  ArmGeometry geometry;  ///< segment lengths
  void Validate()
      const;  ///< throws std::invalid_argument naming the field ("upper.tilt_noise_rad")
};

/// One output sample, at an upper-arm sample time.
struct ArmEstimate {
  double t_s = 0.0;
  Eigen::Quaterniond q_world_upper = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_world_fore = Eigen::Quaterniond::Identity();
  ArmPose pose;        ///< elbow and wrist, world frame, relative to the shoulder
  ElbowAngles angles;  ///< from q_upper_fore
};

/// Runs both filters over their streams (each sorted by time) and returns one estimate per
/// upper-arm sample. The forearm orientation at that time is interpolated (slerp) between the two
/// bracketing forearm filter outputs, held at the ends. Streams of equal timestamps pair exactly.
std::vector<ArmEstimate> TrackArm(const std::vector<ImuSample>& upper,
                                  const std::vector<ImuSample>& fore,
                                  const ArmTrackerParams& params);

}  // namespace armsim::tracker
