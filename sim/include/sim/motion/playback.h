#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <vector>

#include "sim/model/arm_model.h"
#include "sim/model/mujoco_model.h"
#include "sim/motion/motion.h"
#include "sim/sensors/magnetic_field.h"
#include "sim/sensors/sensor_model.h"
#include "sim/sensors/soft_tissue.h"

/// Kinematic playback: at every internal step the motion's q, q̇, q̈ are written into mjData and
/// MuJoCo computes the kinematics and the sensors (exact specific force, rate and field at the
/// IMU sites; sim/model/sensor_step.h: the kinematic stages, or mj_inverse for other sensors).
/// Ground truth is taken at the truth rate, in the tracker's world (NED, origin at the shoulder,
/// sim/model/frames.h).
namespace armsim::sim {

struct TruthSample {
  double t_s = 0.0;
  Eigen::Quaterniond q_world_upper, q_world_fore;          ///< segment → NED
  Eigen::Quaterniond q_world_imu_upper, q_world_imu_fore;  ///< sensor (site) → NED
  Eigen::Vector3d elbow_m, wrist_m;                        ///< NED, relative to the shoulder
  double flexion_rad = 0.0, carrying_rad = 0.0, pronation_rad = 0.0;  ///< joint values
  std::array<double, kArmDof> q_rad{};  ///< every joint, ArmJoint order (replays the pose exactly)
};

struct PlaybackResult {
  IdealImuSignal upper, fore;      ///< internal-rate exact signals (empty when streamed to a sink)
  std::vector<TruthSample> truth;  ///< at t = k / truth_rate_hz
  double simulated_s = 0.0;
  std::size_t steps = 0;  ///< internal steps (SensorStep calls)
};

/// Plays `motion` from t = 0 to its end at `internal_rate_hz` (an integer multiple of
/// truth_rate_hz). `m` may have been edited (e.g. an IMU site moved) after loading. With
/// soft-tissue parameters the IMU moves on its site (sim/sensors/soft_tissue.h): its signals and
/// its true orientation are then those of the displaced sensor. `data`: an mjData made for a model
/// of m's sizes, reset and reused (a sweep worker keeps one); null: the playback makes its own.
PlaybackResult Play(const mjModel* m, const Motion& motion, double internal_rate_hz,
                    double truth_rate_hz, const SoftTissueParams& tissue_upper = {},
                    const SoftTissueParams& tissue_fore = {}, mjData* data = nullptr);

/// Receives one internal step's exact signals: the upper-arm IMU's, then the forearm IMU's.
using PlaybackSink = std::function<void(const IdealImuPoint& upper, const IdealImuPoint& fore)>;

/// Receives each truth sample (t = k / truth_rate_hz) as the playback passes it.
using TruthSink = std::function<void(const TruthSample&)>;

/// The streaming form: every internal step goes to `sink` as it is computed and is not kept
/// (the result's upper and fore signals stay empty), so a run's memory does not grow with the
/// internal rate (sim/src/run/run.cc feeds the sensor models' MeasureStreams). With a `truth_sink`,
/// the truth goes there and the result's truth stays empty too.
/// With `field` (sim/sensors/magnetic_field.h), each magnetometer also measures the sources' field
/// at its site's position, in its frame.
PlaybackResult Play(const mjModel* m, const Motion& motion, double internal_rate_hz,
                    double truth_rate_hz, const SoftTissueParams& tissue_upper,
                    const SoftTissueParams& tissue_fore, mjData* data, const PlaybackSink& sink,
                    const TruthSink& truth_sink = {}, const FieldSources* field = nullptr);

/// How many internal steps Play makes of `motion`: t = 0 to its end inclusive.
std::size_t PlaybackSteps(const Motion& motion, double internal_rate_hz);

}  // namespace armsim::sim
