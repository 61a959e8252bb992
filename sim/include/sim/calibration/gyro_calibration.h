#pragma once

#include <string>
#include <vector>

#include "sim/io/json.h"
#include "tracker/accel_calibration.h"
#include "tracker/imu_sample.h"
#include "tracker/static_detector.h"
#include "tracker/triad_alignment.h"

/// The gyroscope's calibration from a multi-position recording (`armsim calibrate`; IMU-TK's
/// protocol, Tedaldi et al. 2014, own code): the zero-rate offset from the initial rest, then the
/// scale, cross-axis coupling and rotation into the corrected accelerometer's frame, T in
/// ω = T·(ω_m − b), from the moves between consecutive static poses
/// (tracker::FitGyroToAccel: the integrated rate must carry one pose's gravity direction onto the
/// previous one's). docs/calibration.md, "Gyroscope".
namespace armsim::sim {

/// The gyro's offset during the moves the fit integrates.
enum class GyroMoveBias {
  /// each move's own: the mean of the rates of the two holds it joins, which measure the offset
  /// at either end of it, so a drifting offset is followed (the default)
  kAdjacentHolds,
  /// the initial rest's for every move (IMU-TK's choice)
  kInitialRest,
};
const char* ToString(GyroMoveBias b);  ///< "adjacent_holds", "initial_rest"
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, GyroMoveBias& out);

/// The angle between the gravity direction a move predicts and the one the accelerometer
/// measured: the rate of the move corrected with T and b and integrated (tracker::IntegrateRates)
/// turns the later pose's up, â_end, into the earlier pose's frame; the angle to â_begin, rad.
double MoveAngleError(const tracker::GyroMove& move, const Eigen::Matrix3d& T,
                      const Eigen::Vector3d& bias_radps);

/// The `gyro` block of `armsim calibrate`'s JSON, for `samples` (m/s², rad/s) and the static
/// intervals the accelerometer's fit used (in time order). `acc`: that fit, applied to each pose
/// average before its direction is taken. The offset b is the mean rate over the first interval
/// (the initial rest), the calibration's; the moves run between consecutive intervals, their
/// rates less the offset `during_moves` names; `folds`: moves are held out
/// in k folds (move i in fold i mod k), T fitted on the rest and the held-out moves' angle error
/// measured (MoveAngleError). Keys: status, message, bias_radps, bias_from {t_begin_s, t_end_s,
/// samples}, bias_during_moves, hold_mean_radps (mean over every interval, sample-weighted: a bias
/// that drifts shows as their difference), T, T_sigma, scale (T's column norms), moves_used,
/// iterations, evaluations, rcond, angle_error_deg {raw, fitted: rms and max over the moves; raw: T
/// = I with the same offsets}, heldout {folds, failed_folds, rms_deg, max_deg}, time_s (the fit
/// alone). Never throws on bad data: a fit that cannot be made shows as its status
/// (ill_conditioned, diverged) with no T.
Json RunGyroCalibration(const std::vector<tracker::ImuSample>& samples,
                        const std::vector<tracker::StaticInterval>& intervals,
                        const tracker::AccelCalibration& acc, int folds,
                        GyroMoveBias during_moves = GyroMoveBias::kAdjacentHolds);

}  // namespace armsim::sim
