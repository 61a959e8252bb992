#pragma once

#include <Eigen/Core>
#include <vector>

#include "tracker/imu_sample.h"

/// Static-interval detection (imu_tk style, Tedaldi et al. 2014): a continuous recording in which
/// the sensor is turned between held poses becomes a list of static intervals with their mean
/// specific force — the pose averages the accelerometer calibration needs.
///
/// A sample is static when the moving variance of the accelerometer, summed over the three axes
/// over a centred window of window_s, is at most threshold_factor · 3σ² (σ = the white-noise σ of
/// one axis of one sample, acc_noise_mps2) — and, if gyr_noise_radps > 0, the same test holds for
/// the gyro. Runs of static samples lasting at least min_interval_s become intervals; the
/// half-window at each end of a run (where the window straddles motion) is trimmed before
/// averaging. Successive intervals of one pose are merged (merge_angle_rad).
namespace armsim::tracker {

struct StaticDetectorParams {
  double window_s = 1.0;         ///< moving-variance window, s; default 1 s (25 samples at 25 Hz)
  double acc_noise_mps2 = 0.03;  ///< σ of one accelerometer axis per sample, m/s²; default 0.03
  double threshold_factor = 2.0;  ///< static if Σ var ≤ factor · 3σ²; default 2 (noise-only Σ var
                                  ///< is 3σ² ± ~0.5σ² for a 25-sample window)
  double gyr_noise_radps = 0.0;  ///< σ of one gyro axis per sample, rad/s; ≤ 0: gyro not used
  double min_interval_s = 2.0;   ///< shortest interval reported (after trimming), s; default 2 s
  /// two successive intervals whose mean specific forces point within this angle of each other
  /// are one pose whose hold was disturbed (a touch, a tremor) and are merged (sample-weighted
  /// mean): counted twice, it would weigh double in a fit and leak between the folds of a
  /// held-out test. Default 3°, the angle under which calibration counts two poses as one
  /// direction (CheckPoseSet); ≤ 0: never merged.
  double merge_angle_rad = 0.05235987755982988;
  void Validate() const;  ///< throws ParamError naming the field
};

struct StaticInterval {
  double t_begin_s = 0.0;                                    ///< first sample averaged
  double t_end_s = 0.0;                                      ///< last sample averaged
  int samples = 0;                                           ///< samples averaged
  Eigen::Vector3d acc_mean_mps2 = Eigen::Vector3d::Zero();   ///< mean specific force, sensor frame
  Eigen::Vector3d gyr_mean_radps = Eigen::Vector3d::Zero();  ///< mean rate, sensor frame
  double acc_var_sum_mps2sq = 0.0;  ///< Σ over axes of the sample variance inside, (m/s²)²
                                    ///< (merged: the pieces' sample-weighted mean)
};

/// Samples must be in time order with a roughly constant rate (the window length in samples is
/// taken from the median step). Non-finite samples break an interval.
std::vector<StaticInterval> DetectStatic(const std::vector<ImuSample>& samples,
                                         const StaticDetectorParams& params = {});

/// The accelerometer's noise as the recording's initial rest shows it: the detector's threshold
/// taken from the data, as IMU-TK sets its own from an initial static period (Tedaldi et al.
/// 2014).
struct InitialRest {
  std::size_t samples = 0;  ///< finite samples measured
  double duration_s = 0.0;  ///< from the first to the last of them
  /// white-noise σ of one axis, √(mean over the axes of the sample variance), m/s²; NaN with
  /// fewer than 3 samples
  double sigma_mps2 = 0.0;
  /// the smallest step between two successive readings of one axis: a quantised part's LSB (a
  /// part that is not quantised shows a step far below σ), m/s²; 0 when none moved
  double quantum_mps2 = 0.0;
  /// the rest's summed moving variance (windows of window_s) against the 10th percentile of the
  /// recording's: ≈ 1 when the recording starts at rest, far above 1 when it starts moving
  double quiet_ratio = 0.0;
  /// σ for the detector: the rest's σ with the largest variance quantisation can add in another
  /// pose, q²/4 (a reading flickering evenly between two levels), √(σ² + q²/4)
  double DetectorSigma() const;
};

/// Measures InitialRest (samples in time order, as DetectStatic) on the first init_s seconds, or
/// on the first min_samples finite samples where those last longer (a slow recording: a variance
/// needs samples). `window_s` as the detector's.
InitialRest MeasureInitialRest(const std::vector<ImuSample>& samples, double init_s,
                               double window_s, std::size_t min_samples = 0);

/// The intervals' mean specific force in g (divided by gravity_mps2): the solvers' input.
std::vector<Eigen::Vector3d> PoseAveragesG(const std::vector<StaticInterval>& intervals,
                                           double gravity_mps2 = 9.80665);

}  // namespace armsim::tracker
