#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "sim/model/arm_model.h"

/// What a scenario's `motion:` block says, before it is turned into a Motion. Field names are the
/// scenario keys (docs/scenarios.md). Angles are degrees here (scenario files), radians after.
namespace armsim::sim {

/// Joint angles in degrees, by joint name; a joint not named keeps its previous (or default) value.
using JointAnglesDeg = std::map<std::string, double>;

/// `kind: keyframes`: the arm moves between poses by minimum-jerk segments.
struct KeyframeSpec {
  JointAnglesDeg joints_deg;  ///< the pose
  double move_s = 1.0;        ///< time to reach it from the previous keyframe (first: ignored)
  double hold_s = 0.0;        ///< time held after arriving
};
struct KeyframesMotionSpec {
  std::vector<KeyframeSpec> keyframes;
};

/// `kind: elbow_cycles`: flexion between two angles, upper arm still, minimum-jerk each way.
struct ElbowCyclesMotionSpec {
  JointAnglesDeg posture_deg{{"shoulder_flexion", 30.0}};  ///< the still joints
  double flexion_min_deg = 0.0;
  double flexion_max_deg = 90.0;
  int count = 4;          ///< full cycles (min → max → min)
  double period_s = 4.0;  ///< one cycle
  double hold_start_s = 1.0;
  double hold_end_s = 1.0;
};

/// `kind: wrist_path`: a task-space wrist path solved by inverse kinematics (sim/model/arm_ik.h).
/// Positions in the person frame: x forward, y left, z up, origin at the shoulder (= MuJoCo world
/// axes).
struct WristPathMotionSpec {
  std::string path = "square";  ///< the path shape; "square" (the paper's)
  double side_m = 0.25;
  Eigen::Vector3d center_m{0.33, -0.05, -0.25};
  double corner_radius_m = 0.02;  ///< corners are quarter circles (a hand cannot turn in zero time)
  bool clockwise = false;         ///< seen from above; start: middle of the side nearest the body
  double lap_time_s = 10.0;
  int laps = 2;
  double ramp_s = 1.0;  ///< speed ramps up from rest over this time, and down at the end
  double hold_start_s = 1.0;
  double hold_end_s = 1.0;
  double swivel_deg = 20.0;    ///< elbow swivel from its lowest point, + outward
  double pronation_deg = 0.0;  ///< forearm_pronation held during the path (0 = palm down)
  double carrying_deg = 0.0;   ///< elbow_carrying held during the path
  double ik_rate_hz = 100.0;   ///< inverse-kinematics knots per second (spline in between)
};

using MotionSpec = std::variant<KeyframesMotionSpec, ElbowCyclesMotionSpec, WristPathMotionSpec>;

/// `motion.calibration_posture: true` (any kind): the sensor-to-segment calibration posture
/// (tracker/mounting_alignment.h) played before the motion. The arm hangs straight down (every
/// joint 0: elbow straight, palm backward), holds hang_s, rises by a minimum-jerk move of move_s
/// to the reference pose (shoulder_flexion 90°, every other joint 0: arm forward, palm down),
/// holds reference_s, and moves (minimum jerk, move_s) to the motion's own start pose; the
/// motion then follows, shifted by duration_s().
struct CalibrationPostureSpec {
  bool enabled = false;
  double hang_s = 2.0;
  double move_s = 1.5;
  double reference_s = 2.0;
  /// the prelude's length: 0 when not enabled
  double duration_s() const { return enabled ? hang_s + move_s + reference_s + move_s : 0.0; }
};

}  // namespace armsim::sim
