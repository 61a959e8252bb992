#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/calibration/gyro_calibration.h"
#include "sim/io/imu_csv.h"
#include "sim/io/json.h"
#include "sim/sensors/sensor_errors.h"
#include "tracker/accel_calibration.h"
#include "tracker/imu_sample.h"
#include "tracker/static_detector.h"

/// The harness side of the accelerometer calibration (the paper, §1; docs/calibration.md "In the
/// harness"): after a run, the static intervals of one IMU's measured stream are detected, a
/// solver of tracker/calib_solvers.h fits them, and the `calibration` block of metrics.json is
/// built — raw and in-sample corrected magnitude statistics, k-fold held-out statistics, the floor
/// set by the true injected errors, and the parameter error in its identifiable form.
namespace armsim::sim {

/// 1 g, m/s²: the unit of every accelerometer fit (pose averages and calibration files are in g).
constexpr double kStandardGravity_mps2 = 9.80665;

/// The scenario's `calibration:` block (docs/scenarios.md). Keys are the field names.
struct CalibrationConfig {
  bool enabled = false;       ///< a `calibration:` block is present
  std::string solver = "lm";  ///< lm | acor | aco_paper
  /// the solver's default when unset (lm: squared only; acor: squared; aco_paper: abs)
  std::optional<tracker::CalibObjective> objective;
  /// the solver's default when unset (lm, acor: upper9; aco_paper: full12)
  std::optional<tracker::CalibParameterisation> parameterisation;
  std::string imu = "fore";  ///< whose accelerometer: upper | fore
  int folds = 5;             ///< k of the k-fold held-out evaluation over poses, in [2, 50]
  tracker::StaticDetectorParams detector;  ///< window_s, acc_noise_mps2, threshold_factor, …
  /// resamples of the poses (with replacement) refitted for the parameters' uncertainty, in
  /// [0, 10000]; 0: none (`armsim calibrate --bootstrap`; scenarios do not set it)
  int bootstrap = 0;
  /// > 0: CalibrateRecording measures detector.acc_noise_mps2 on the recording's first this many
  /// seconds, or its first 10 samples where those last longer (tracker::MeasureInitialRest: σ
  /// with the quantisation a pose can add) instead of
  /// taking it as given (`armsim calibrate --acc-noise rest`, its default); s, ≤ 60
  double noise_from_rest_s = 0.0;
  /// CalibrateRecording fits the gyroscope too (sim/calibration/gyro_calibration.h: offset from
  /// the initial rest, T from the moves between poses) when the accelerometer's fit succeeds
  /// (`armsim calibrate`'s default; --sensor accel leaves it out; scenarios do not set it)
  bool gyro = false;
  /// CalibrateRecording fits the magnetometer too (sim/calibration/mag_calibration.h) when the
  /// accelerometer's fit succeeds and the recording has one; mag_required: a recording without
  /// one is refused (`armsim calibrate --sensor mag`)
  bool mag = false, mag_required = false;
  /// the gyro's offset during the moves its fit integrates (`armsim calibrate --gyro-bias`)
  GyroMoveBias gyro_move_bias = GyroMoveBias::kAdjacentHolds;
  /// The rules that combine keys (lm fits the squared residual only; folds in [2, 50]; the
  /// detector's own checks). Throws tracker::ParamError.
  void Validate() const;
};

/// Runs the calibration on `measured` (that IMU's samples, m/s²). The block lists the static
/// intervals found (`intervals`: times, samples, mean in g) and, with cfg.bootstrap > 0, the
/// bootstrap σ of the upper-triangular correction Ĉ (C made upper-triangular, ĈᵀĈ = CᵀC: what
/// magnitudes determine) and of b (`uncertainty`). `true_acc` is the unit's drawn
/// accelerometer instance (ErrorSensorModel::unit().acc; a default TriadErrors for an ideal IMU).
/// `seed` feeds the random solvers. Returns the `calibration` metrics block; `fitted` (if given)
/// receives the in-sample calibration when the fit gave a result (status converged,
/// iteration_cap or stalled) and is reset otherwise. Never throws on bad data: a failed fit shows
/// as its status and the numbers that cannot be computed are left out.
Json RunCalibration(const CalibrationConfig& cfg, const std::vector<tracker::ImuSample>& measured,
                    const TriadErrors& true_acc, std::uint64_t seed,
                    std::optional<tracker::AccelCalibration>* fitted = nullptr);

/// The samples with their accelerometer corrected, a = g·C(a_m/g − b) (`tracker.calibrate`);
/// time, gyro and magnetometer unchanged.
std::vector<tracker::ImuSample> ApplyAccelCalibration(const tracker::AccelCalibration& cal,
                                                      std::vector<tracker::ImuSample> samples,
                                                      double gravity_mps2 = kStandardGravity_mps2);
/// ApplyAccelCalibration of one sample, in place.
void CorrectAccelSample(const tracker::AccelCalibration& cal, tracker::ImuSample& sample,
                        double gravity_mps2 = kStandardGravity_mps2);

/// A user's recording fitted with `cfg` (`armsim calibrate`): reads the IMU CSV at `csv_path`
/// (magnetometer optional; a recording in g or deg/s is refused), runs RunCalibration without a
/// known truth (no floor, no parameter error) and adds the input, sample count and model to the
/// JSON, with a `warnings` list (gaps in time). `format`: --time-unit and --columns. Throws
/// InputError (one line naming file and line) for a bad recording, a median step over 1 s included
/// (CheckPlausibleStep).
Json CalibrateRecording(const std::string& csv_path, const CalibrationConfig& cfg,
                        std::uint64_t seed, const RecordingFormat& format = {});

/// The numeric metric paths RunCalibration can write (for `expect:`).
const std::vector<std::string>& CalibrationMetricPaths();

}  // namespace armsim::sim
