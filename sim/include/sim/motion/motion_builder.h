#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/motion/motion.h"
#include "sim/motion/motion_spec.h"

namespace armsim::sim {

/// A motion the model cannot perform (unreachable wrist target, joint out of range). what() says
/// where in the motion and why; the scenario loader adds file and line.
class MotionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a joint_angles motion moved onto a joint's range: samples beyond it (within the spec's
/// clamp_tolerance_deg) and the largest excess, degrees.
struct JointClamp {
  std::size_t samples = 0;
  double max_deg = 0.0;
};
/// Per joint (ArmJoint order), for the window the spec plays. Throws MotionError as BuildMotion.
std::array<JointClamp, kArmDof> JointAngleClamps(const mjModel* m,
                                                 const JointAnglesMotionSpec& spec);

/// Turns a motion spec into a playable motion for this model. Throws MotionError.
std::unique_ptr<Motion> BuildMotion(const mjModel* m, const MotionSpec& spec);
/// The same, preceded by the calibration posture when posture.enabled (WithCalibrationPosture).
std::unique_ptr<Motion> BuildMotion(const mjModel* m, const MotionSpec& spec,
                                    const CalibrationPostureSpec& posture);
/// `inner` preceded by the calibration posture (sim/motion/motion_spec.h): hanging, reference pose,
/// then a minimum-jerk move onto inner's pose at t = 0. Returns inner unchanged when
/// !posture.enabled. Throws MotionError (a pose outside the model's joint ranges, a duration ≤ 0).
std::unique_ptr<Motion> WithCalibrationPosture(const mjModel* m, std::unique_ptr<Motion> inner,
                                               const CalibrationPostureSpec& posture);
/// The posture's two poses (rad, model joint order): arm hanging, and the reference pose.
Eigen::VectorXd HangingPose();
Eigen::VectorXd ReferencePose();

/// The length of the motion BuildMotion(m, spec, posture) builds, s, computed from the spec alone
/// (nothing is built): a run's size is known before anything is allocated
/// (sim/scenario/run_size.h).
double MotionDurationS(const MotionSpec& spec, const CalibrationPostureSpec& posture);
/// The inverse-kinematics knots a wrist path is solved at (one per 1/ik_rate_hz of moving time).
double IkKnotCount(const WristPathMotionSpec& spec);

/// Wrist point at arc length s (wrapped to one lap) of the rounded square, person frame, m.
Eigen::Vector3d SquarePathPoint(const WristPathMotionSpec& spec, double s_m);
/// Length of one lap, m.
double SquarePathLength(const WristPathMotionSpec& spec);
/// Arc length travelled at time t since the path started: constant speed length/lap_time with
/// minimum-jerk speed ramps of ramp_s at both ends; total moving time laps·lap_time + ramp_s.
double SquarePathDistance(const WristPathMotionSpec& spec, double t_s);

}  // namespace armsim::sim
