#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "tracker/imu_sample.h"
#include "tracker/rotation.h"

/// The paper's attitude estimator for one IMU (§2): an Euler-angle Kalman filter whose process is
/// the gyro-integrated rotation (eq. 12) and whose measurements are the accelerometer's pitch and
/// roll (eqs. 7–8) and the magnetometer's heading (eq. 9). World frame north-east-down.
///
/// Design (documented in docs/tracker.md):
/// - State x = (roll, pitch, yaw) in rad, covariance P (3×3).
/// - Prediction: the state is turned into a rotation, rotated by the gyro increment and turned back
///   into angles, so the Euler-rate singularity at pitch ±90° never enters the process; F = I,
///   Q = (gyro_noise_radps · dt)² · I.
/// - Measurement: z = (roll_acc, pitch_acc, yaw_mag), H = I, R = diag(tilt², tilt², heading²),
///   applied as three sequential scalar updates with wrapped innovations. The accelerometer update
///   is skipped when | |a| − g | > acc_gate_mps2 (the arm is accelerating). Roll and heading are
///   not measurable near gimbal lock: above |pitch| = gimbal_guard_rad they are not updated.
namespace armsim::tracker {

/// Which heading measurement the filter uses.
enum class HeadingMode {
  kPaper,            ///< eq. (9) as printed: ψ from the raw m_x, m_y, no tilt compensation.
  kTiltCompensated,  ///< the field is first levelled with the current roll and pitch.
};

/// How the gyro rate is turned into a rotation between two samples.
enum class GyroIntegration {
  kFirstOrder,  ///< paper eq. (12): R ← R + R·S(ω_k)·Δt with the newest sample, not
                ///< orthonormalised.
  kTrapezoidal,  ///< exact rotation by the mean of the two bracketing samples, (ω_{k−1} + ω_k)/2.
};

struct EulerKfParams {
  HeadingMode heading = HeadingMode::kTiltCompensated;  ///< default: tilt-compensated heading
  GyroIntegration integration = GyroIntegration::kTrapezoidal;  ///< default: trapezoidal
  double gravity_mps2 = 9.80665;    ///< local gravity used for the acceleration gate, m/s²
  double gyro_noise_radps = 0.005;  ///< process noise: σ of the rate error, rad/s; Q = (σ·Δt)²
  double tilt_noise_rad = 0.10;     ///< measurement σ of accelerometer roll/pitch, rad
  double heading_noise_rad = 0.10;  ///< measurement σ of magnetometer heading, rad
  double acc_gate_mps2 = 1.0;  ///< skip tilt update if | |a| − g | exceeds this; ≤ 0: never
  double gimbal_guard_rad = 80.0 * kRadPerDeg;  ///< above this |pitch| roll/heading are not updated
  double max_gap_s = 1.0;                       ///< a larger time step re-initialises from acc/mag
  /// Throws ParamError (tracker/param_error.h) naming the offending field.
  void Validate() const;
};

/// Everything the filter remembers; readable and restorable (set_state).
struct EulerKfState {
  bool initialised = false;
  double t_s = 0.0;                                          ///< time of the last accepted sample
  EulerZyx angles;                                           ///< current estimate
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();           ///< covariance, rad²
  Eigen::Vector3d last_gyr_radps = Eigen::Vector3d::Zero();  ///< for trapezoidal integration
  std::uint64_t samples = 0;                                 ///< samples accepted
  std::uint64_t tilt_updates = 0;                            ///< accelerometer updates applied
  std::uint64_t heading_updates = 0;                         ///< magnetometer updates applied
  std::uint64_t rejected = 0;  ///< samples ignored: non-finite values or time going back
};

/// Roll and pitch from a specific-force reading (eqs. 7–8, quadrant-correct):
/// pitch = asin(a_x/|a|), roll = atan2(−a_y, −a_z). Sensor at rest, NED world.
EulerZyx TiltFromAccel(const Eigen::Vector3d& acc_mps2);
/// Magnetic heading (eq. 9) for the given roll and pitch: yaw = atan2(−m_y', m_x') where m' is the
/// field levelled by Ry(pitch)·Rx(roll) (kTiltCompensated) or the raw field (kPaper, which
/// ignores roll and pitch).
double HeadingFromMag(const Eigen::Vector3d& mag_uT, double roll_rad, double pitch_rad,
                      HeadingMode mode);

class EulerKf {
 public:
  explicit EulerKf(const EulerKfParams& params = {});  ///< validates params

  /// Feeds one sample. The first (or one after a gap > max_gap_s) initialises the angles from the
  /// accelerometer and magnetometer with P = R. Non-finite samples and samples whose time does not
  /// increase are counted in state().rejected and ignored. Does not allocate or throw.
  void Update(const ImuSample& sample);

  /// Current orientation, sensor → world (NED).
  Eigen::Quaterniond q_world_sensor() const;
  const EulerKfState& state() const { return state_; }
  void set_state(const EulerKfState& state) { state_ = state; }
  const EulerKfParams& params() const { return params_; }

 private:
  void Initialise(const ImuSample& sample);
  void Predict(const Eigen::Vector3d& gyr_radps, double dt_s);
  void Correct(const ImuSample& sample);
  void ScalarUpdate(int index, double innovation_rad, double variance_rad2);

  EulerKfParams params_;
  EulerKfState state_;
};

}  // namespace armsim::tracker
