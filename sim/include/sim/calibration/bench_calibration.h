#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/io/json.h"
#include "sim/sensors/sensor_errors.h"
#include "sim/sensors/sensor_model.h"
#include "tracker/accel_calibration.h"
#include "tracker/imu_sample.h"

/// The bench calibration session (docs/calibration.md "Bench calibration"): before a unit is
/// strapped on, the user turns it by hand through static orientations on a bench; its
/// accelerometer and magnetometer outputs are fitted (magnitudes), the magnetometer and the gyro
/// are aligned to the accelerometer (tracker/triad_alignment.h), and the corrections are applied
/// to that unit's arm recording before the tracker sees it.
///
/// The unit on the bench is the very instance on the arm: ErrorSensorModel(errors, unit_seed) with
/// the arm's unit seed draws the same tolerances (sim/run/seed_streams.h: kUnitTolerances); only
/// its noise comes from a stream of its own. The bench signal is the sensor alone (no arm), turned
/// about its own origin: specific force = −Rᵀg, field = RᵀB, rate = the slerp's body rate, exact.
/// Magnetic disturbances (`mag.disturbances`, windows of the arm recording's time) are not on the
/// bench; hard and soft iron set on the IMU travel with the unit and are fitted with it.
namespace armsim::sim {

/// The world of the harness (models/arm.xml, in NED: sim/model/frames.h): gravity (0, 0, g) and the
/// field 27.56 µT north, 44.10 µT down (|B| = 52.0 µT, dip 58.0°).
inline const Eigen::Vector3d kBenchGravityNed{0.0, 0.0, 9.80665};
inline const Eigen::Vector3d kBenchFieldNed_uT{27.56, 0.0, 44.10};

/// `imu.<which>.bench_calibration` (docs/scenarios.md): `true` for every default, or a mapping of
/// these keys (a mapping enables it).
struct BenchCalibrationConfig {
  bool enabled = false;  ///< the key is present (and not `false`)
  bool accel = true;     ///< fit and correct the accelerometer
  bool mag = true;       ///< fit and correct the magnetometer
  /// remove the gyroscope's zero-rate offset: the mean rate over the holds
  bool gyro = true;
  /// turn the corrected magnetometer into the accelerometer's frame: the rotation R_A_M that makes
  /// the angle between gravity and the field the same in every pose (tracker/triad_alignment.h);
  /// needs `mag` (ignored without it)
  bool align_mag = true;
  /// correct the gyro's scale, cross-axis coupling and rotation against the accelerometer: the
  /// 3×3 T that makes the integrated rate of each move carry one hold's gravity direction onto
  /// the next one's (tracker/triad_alignment.h). The fit removes the mean rate over the holds
  /// (the bench's zero-rate offset); the arm recording gets ω = T·ω_m, or T·(ω_m − b) with `gyro`
  bool gyro_misalignment = true;
  int poses = 26;       ///< held orientations, in [12, 500]
  double hold_s = 2.0;  ///< each held this long, s, in [1, 60]
  double move_s = 1.0;  ///< minimum-jerk slerp between holds, s, in [0.2, 30]
  /// output rate of the bench recording, Hz; 0 (default): the IMU's own `rate_hz`
  double rate_hz = 0.0;
  std::string solver = "lm";  ///< lm (upper9) | acor (upper9, squared) | aco_paper (its defaults)
  /// Throws tracker::ParamError; the field is the scenario key.
  void Validate() const;
};

/// One held pose of the bench session.
struct BenchPose {
  Eigen::Quaterniond q_world_sensor;      ///< sensor → world
  double t_begin_s = 0.0, t_end_s = 0.0;  ///< the hold (exactly static inside, ends included)
};

/// The bench recording before the sensor model: the exact signals and the poses that made them.
struct BenchSignal {
  IdealImuSignal ideal;          ///< at ideal.rate_hz (an integer multiple of the output rate)
  std::vector<BenchPose> poses;  ///< in recording order
  double duration_s = 0.0;
};

/// The poses' orientations: "up" (−ĝ) in the sensor frame on a Fibonacci sphere of `poses`
/// directions, and about up the angle (5° steps) that puts the field's sensor-frame direction
/// farthest from the field directions of the other poses (greedy in recording order, then four
/// sweeps of each pose against all others), so both the accelerometer and the magnetometer see
/// their spheres covered. Deterministic.
std::vector<Eigen::Quaterniond> BenchOrientations(int poses,
                                                  const Eigen::Vector3d& gravity = kBenchGravityNed,
                                                  const Eigen::Vector3d& field = kBenchFieldNed_uT);

/// The session's exact signals at `internal_rate_hz`: pose 0 held hold_s, then for each next pose
/// a move of move_s (q = q_i·Exp(s(τ)·φ), s the minimum-jerk blend, body rate ṡ·φ) and a hold.
BenchSignal BuildBenchSignal(const BenchCalibrationConfig& cfg, double internal_rate_hz,
                             const Eigen::Vector3d& gravity = kBenchGravityNed,
                             const Eigen::Vector3d& field = kBenchFieldNed_uT);

struct BenchCalibrationResult {
  /// the accelerometer's correction (g, as tracker::AccelCalibration): a = g·C(a_m/g − b)
  std::optional<tracker::AccelCalibration> accel;
  /// the magnetometer's, in units of mag_norm_uT: m = |B|·C(m_m/|B| − b)
  std::optional<tracker::AccelCalibration> mag;
  /// the gyroscope's zero-rate offset, rad/s: ω = ω_m − b
  std::optional<Eigen::Vector3d> gyro_bias_radps;
  /// the magnetometer → accelerometer rotation (align_mag): m_A = R_A_M·m, after `mag`
  std::optional<Eigen::Matrix3d> R_A_M;
  /// the gyro correction into the accelerometer frame (gyro_misalignment): ω = T·ω_m, or
  /// T·(ω_m − b) with gyro_bias_radps
  std::optional<Eigen::Matrix3d> gyro_T;
  /// |B| used: the mean raw field magnitude over the poses. The fit cannot know the local field's
  /// strength (and heading does not need it): the corrected field has this magnitude.
  double mag_norm_uT = 0.0;
  double gravity_mps2 = 9.80665;
  ImuErrors unit;                           ///< the drawn instance the bench measured
  std::vector<tracker::ImuSample> samples;  ///< the bench recording as the unit output it
  Json metrics;  ///< the `bench_calibration.<which>` block of metrics.json
};

/// Runs the session for one unit: builds the bench signal (internal rate: the smallest multiple of
/// the output rate ≥ 1 kHz), measures it with ErrorSensorModel(errors, unit_seed) and
/// Rng(noise_seed), detects the holds (DetectStatic on the accelerometer; window 0.2·hold_s ≤ 1 s,
/// shortest interval 0.3·hold_s, noise max(0.02 m/s², 2σ of the unit's accelerometer)), fits
/// the accelerometer's pose averages in g and the magnetometer's normalised by their mean
/// magnitude, and takes the gyro's mean over the holds as its offset; then (align_mag) the
/// magnetometer → accelerometer rotation from the corrected pose averages, and
/// (gyro_misalignment) the gyro's T from the moves between consecutive holds (offset: the mean
/// over the holds; moves with a sample at the gyro's range are dropped). `rate_hz`: the IMU's
/// output rate (used unless cfg.rate_hz > 0). `gravity`, `field`: the world's, any frame. Never
/// throws on bad data: a failed fit shows as its status and leaves its correction unset. Throws
/// std::invalid_argument for an invalid cfg.
BenchCalibrationResult RunBenchCalibration(const BenchCalibrationConfig& cfg,
                                           const ImuErrors& errors, std::uint64_t unit_seed,
                                           std::uint64_t noise_seed, double rate_hz,
                                           const Eigen::Vector3d& gravity = kBenchGravityNed,
                                           const Eigen::Vector3d& field = kBenchFieldNed_uT);

/// The samples with their magnetometer corrected, m = |B|·C(m_m/|B| − b); time, gyro and
/// accelerometer unchanged (mirrors ApplyAccelCalibration, sim/calibration/calibration_run.h).
std::vector<tracker::ImuSample> ApplyMagCalibration(const tracker::AccelCalibration& cal,
                                                    std::vector<tracker::ImuSample> samples,
                                                    double field_norm_uT);

/// Every correction of a result that was fitted: a = g·C_a(a_m/g − b_a); m = |B|·R_A_M·C_m(m_m/|B|
/// − b_m) (R_A_M = I when not fitted); ω = T·(ω_m − b) (T = I, b = 0 when not fitted).
std::vector<tracker::ImuSample> ApplyBenchCalibration(const BenchCalibrationResult& result,
                                                      std::vector<tracker::ImuSample> samples);
/// ApplyBenchCalibration of one sample, in place (a run corrects its samples as they come).
void CorrectBenchSample(const BenchCalibrationResult& result, tracker::ImuSample& sample);

/// Tilt error induced by an accelerometer calibration: over `directions` (sensor-frame "up"), the
/// angle between the corrected noise-free reading C(K·u + b − b_fit) of the unit (K, b in g) and u.
/// `cal` unset: the raw reading. remove_rotation: first undo the rotation nearest C·K (the part a
/// magnitude fit cannot see). Degrees: max and RMS.
struct AngleStats {
  double max_deg = 0.0, rms_deg = 0.0;
};
AngleStats TiltErrorInduced(const TriadErrors& unit_acc,
                            const std::optional<tracker::AccelCalibration>& cal,
                            const std::vector<Eigen::Quaterniond>& q_world_sensor,
                            const Eigen::Vector3d& gravity, bool remove_rotation);
/// Heading error induced by a magnetometer calibration: at each orientation, the unit's
/// noise-free reading K·S·RᵀB + h + b, corrected (or raw), turned into the world with the TRUE
/// orientation; the angle about the vertical between its horizontal part and the field's. The
/// tilt is exact here: this is the magnetometer's share alone.
AngleStats HeadingErrorInduced(const TriadErrors& unit_mag,
                               const std::optional<tracker::AccelCalibration>& cal,
                               double field_norm_uT,
                               const std::vector<Eigen::Quaterniond>& q_world_sensor,
                               const Eigen::Vector3d& gravity, const Eigen::Vector3d& field,
                               bool remove_rotation);

/// The numeric metric paths of the `bench_calibration` block, for both IMUs (for `expect:`).
const std::vector<std::string>& BenchCalibrationMetricPaths();

}  // namespace armsim::sim
