#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sim/model/arm_model.h"
#include "sim/motion/joint_angle_file.h"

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

/// `kind: joint_angles`: a recorded trajectory (sim/motion/joint_angle_file.h) played through a C²
/// cubic spline, starting and ending at rest. The window [start_s, end_s] of the file is played
/// `repeat` times at `speed`; each play ramps its speed up from rest over ramp_s and down over
/// ramp_s at the end (a minimum-jerk speed profile: it adds ramp_s to the play), so velocity and
/// acceleration are continuous and zero at both ends. rest_s is held before the first play,
/// between plays and after the last; between plays the arm returns to the window's first pose by
/// a minimum-jerk move of return_s.
struct JointAnglesMotionSpec {
  std::shared_ptr<const JointAngleTrack> track;  ///< the file, read when the scenario loaded
  std::string file;                              ///< as the scenario names it
  std::string format = "armsim";
  JointAnglesDeg posture_deg;  ///< joints the file does not give (default 0)
  double start_s = 0.0;        ///< window start, file time (default: the first sample)
  double end_s = -1.0;         ///< window end, file time; < 0: the last sample
  double speed = 1.0;          ///< playback speed (2: twice as fast)
  int repeat = 1;
  double rest_s = 1.0;
  double ramp_s = 0.5;
  double return_s = 1.5;
  /// a sample beyond a joint's range by at most this much is clamped onto it (and counted); by
  /// more, the file is refused
  double clamp_tolerance_deg = 5.0;
};

/// One motion of the kinds above (a part of a sequence).
using SingleMotionSpec = std::variant<KeyframesMotionSpec, ElbowCyclesMotionSpec,
                                      WristPathMotionSpec, JointAnglesMotionSpec>;

/// `kind: sequence`: several motions one after the other — a "session" of daily activities in
/// one scenario. Every part starts and ends at rest; between two parts the arm holds the first's
/// end pose for rest_s and moves (minimum jerk, move_s) onto the next's start pose.
struct SequenceMotionSpec {
  std::vector<SingleMotionSpec> parts;  ///< ≥ 1
  std::vector<std::string> kinds;       ///< each part's kind, as the scenario names it
  double rest_s = 1.0;
  double move_s = 1.5;
};

using MotionSpec = std::variant<KeyframesMotionSpec, ElbowCyclesMotionSpec, WristPathMotionSpec,
                                JointAnglesMotionSpec, SequenceMotionSpec>;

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
