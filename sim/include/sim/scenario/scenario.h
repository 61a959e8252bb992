#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/calibration/bench_calibration.h"
#include "sim/calibration/calibration_file.h"
#include "sim/calibration/calibration_run.h"
#include "sim/external/external_tracker.h"
#include "sim/io/errors.h"
#include "sim/motion/motion_spec.h"
#include "sim/sensors/magnetic_field.h"
#include "sim/sensors/sensor_errors.h"
#include "sim/sensors/soft_tissue.h"
#include "tracker/accel_calibration.h"
#include "tracker/arm_pipeline.h"

/// A scenario file (YAML): the model, the motion, the two IMUs, the tracker and the expectations.
/// Every key is documented in docs/scenarios.md; the keys are the C++ field names below.
namespace armsim::sim {

struct ImuConfig {
  std::string site;                  ///< MuJoCo site of the IMU (fixed: imu_upper / imu_fore)
  double rate_hz = 25.0;             ///< output data rate (the paper: 25 Hz)
  std::optional<double> position_m;  ///< distance along the segment from its proximal joint
  Eigen::Vector3d mounting_rad =
      Eigen::Vector3d::Zero();  ///< mounting_deg: sensor rotation on
                                ///< the segment, about its x, y, z (R = Rx·Ry·Rz)
  /// mounting_random_deg: a further rotation of this angle about an axis drawn from the run's
  /// seed (sim/src/run/run.cc), after mounting_deg: q_segment_sensor = Rx·Ry·Rz · Rot(axis, angle)
  double mounting_random_rad = 0.0;
  ImuErrors errors;              ///< accel / gyro / mag / timing blocks
  SoftTissueParams soft_tissue;  ///< soft_tissue: the sensor moving on the skin
  /// calibration_file: a calibration file (`armsim calibrate`: the accelerometer's K, b_g and,
  /// where fitted, the gyroscope's and magnetometer's corrections) applied to this IMU's samples
  /// before the tracker sees them
  std::string calibration_file;
  std::optional<CalibrationFile> file_calibration;  ///< that file, read
  /// bench_calibration: before the run this very unit (same drawn tolerances) is turned through
  /// static poses on a bench and its accelerometer and magnetometer are fitted; the corrections
  /// are applied to its samples before the tracker sees them (sim/calibration/bench_calibration.h)
  BenchCalibrationConfig bench_calibration;
  std::string soft_tissue_preset = "none";
  std::string accel_preset = "ideal", gyro_preset = "ideal", mag_preset = "ideal";
  bool IsIdeal() const {
    return errors.acc.IsIdeal() && errors.gyr.IsIdeal() && errors.mag.IsIdeal() &&
           errors.timing.IsIdeal();
  }
  /// "ideal" or e.g. "adxl345+l3g4200d+hmc5883l" (with "*" when a preset was modified)
  std::string Description() const;
  static ImuConfig Named(const char* site) {
    ImuConfig c;
    c.site = site;
    return c;
  }
};

struct TrackerConfig {
  /// paper (Euler KF, eq. 9 heading, reject) | tilt_compensated (Euler KF, levelled heading) |
  /// armsim (quaternion filter, project, smoothing): tracker/variants.h; the keys beside it
  /// override its defaults
  std::string variant = "tilt_compensated";
  /// the same filter, with the same parameters, on both IMUs
  tracker::ArmTrackerParams params;
  /// tracker.calibrate: the run's `calibration:` fit corrects that IMU's accelerometer samples
  /// before tracking (imu_*.csv keep the measured samples)
  bool calibrate = false;
  /// tracker.external: the tracker is a program of its own (variant "external"; params then
  /// give only the segment lengths it is told): sim/external/external_tracker.h
  std::optional<ExternalTrackerSpec> external;
};

/// One tracker of a comparison: run on the very same measured signals as the scenario's own.
struct ComparisonEntry {
  std::string name;
  TrackerConfig tracker;
};

/// A bound on one metric, checked after the run.
struct Expectation {
  std::string metric;         ///< dotted path into metrics.json
  std::optional<double> min;  ///< metric ≥ min
  std::optional<double> max;  ///< metric ≤ max
  std::string where;          ///< "file:line:col" of the entry, for messages
};

/// `arm:` — properties of the arm beyond the model file.
struct ArmConfig {
  double laxity_rms_deg = 0.0;                     ///< RMS of the carrying/laxity hinge's motion
  std::array<double, 2> laxity_band_hz{0.1, 1.0};  ///< its flat spectrum's band
  int laxity_components = 8;                       ///< sinusoids making up that spectrum
};

struct Scenario {
  std::string file;  ///< path as given
  std::string dir;   ///< the file's folder, absolute: where its relative paths start
  /// the file's YAML as run: every --set applied, comments dropped (metrics.json's
  /// scenario_yaml; LoadScenarioText reads it back to the same scenario)
  std::string resolved_yaml;
  /// the file's own text and the --set overrides applied to it, in order: LoadScenarioText of
  /// them (with `dir`) gives this scenario again, locations in messages included
  std::string source_text;
  std::vector<std::string> overrides;
  std::string name;  ///< defaults to the file's stem
  std::string description;
  std::string model;  ///< resolved path of the MJCF model
  std::uint64_t seed = 1;
  double internal_rate_hz = 1000.0;  ///< sim.internal_rate_hz (≥ 1000)
  double warmup_s = 0.0;             ///< scoring.warmup_s: samples before this are not scored
  std::string motion_kind;           ///< keyframes | elbow_cycles | wrist_path
  MotionSpec motion;
  /// motion.calibration_posture: the posture played before the motion (scored after it, see
  /// ScoredFrom)
  CalibrationPostureSpec calibration_posture;
  std::string motion_where;  ///< location of the motion block, for motion errors
  ImuConfig upper = ImuConfig::Named("imu_upper");
  ImuConfig fore = ImuConfig::Named("imu_fore");
  TrackerConfig tracker;
  ArmConfig arm;
  FieldSources magnetic;  ///< `magnetic:` — field sources in the room (none: a uniform field)
  CalibrationConfig calibration;         ///< `calibration:` (sim/calibration/calibration_run.h)
  std::vector<ComparisonEntry> compare;  ///< `compare:` — trackers run beside `tracker:`
  std::vector<Expectation> expect;
};

/// Time from which samples are scored: scoring.warmup_s counted from the start of the motion
/// proper, i.e. after the calibration posture when there is one.
inline double ScoredFrom(const Scenario& sc) {
  return sc.calibration_posture.duration_s() + sc.warmup_s;
}

/// Reads and checks a scenario. `overrides` are "dotted.key=value" strings applied on top of the
/// file before it is checked (value parsed as YAML). Throws ScenarioError.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
/// `dir` absolute and normalised, without a trailing '/' ("" is the current folder).
std::string AbsoluteFolder(const std::string& dir);
/// The same with the file's text given (a scenario kept in a run folder's metrics.json):
/// `path` names it in messages; its relative paths start at `dir` (default: path's folder).
Scenario LoadScenarioText(const std::string& path, const std::string& text,
                          const std::vector<std::string>& overrides = {},
                          const std::string& dir = {});

}  // namespace armsim::sim
