#pragma once

#include <vector>

#include "sim/io/json.h"
#include "tracker/accel_calibration.h"
#include "tracker/imu_sample.h"
#include "tracker/static_detector.h"

/// The magnetometer's calibration from a user's recording (`armsim calibrate --sensor mag`): hard
/// and soft iron by an ellipsoid fit of the field's samples, normalised by their mean magnitude
/// (the same LM upper9 fit as the accelerometer's: |C·(m/|B| − b)| = 1), then the rotation that
/// takes the corrected field into the corrected accelerometer's frame, from the angle between
/// gravity and the field being the same in every static pose (tracker::FitMagToAccelRotation).
/// Any unit: the field's magnitude is a normalisation, `norm` in the file. docs/calibration.md,
/// "The magnetometer".
namespace armsim::sim {

/// The `mag` block of `armsim calibrate`'s JSON. `samples`: the recording (finite mag samples are
/// used, at most kMaxMagFitSamples of them, evenly spaced); `intervals`: its static poses, whose
/// accelerometer average (corrected with `acc`) and field average give the alignment; `folds`:
/// held-out magnitude error over contiguous blocks of the samples (successive samples see
/// nearly the same direction, so interleaving would test on what was fitted). Keys: status,
/// message, norm, samples_used, K, b, C (normalised unit), raw / corrected {mean, std} of
/// |m|/norm, heldout {folds, failed_folds, std}, alignment {status, message, R_A_M, angle_deg,
/// dip_deg (the angle of the field below the horizontal), rms_residual, observability_ratio,
/// poses}, time_s. Never throws on bad data: a fit that cannot be made shows as its status.
Json RunMagCalibration(const std::vector<tracker::ImuSample>& samples,
                       const std::vector<tracker::StaticInterval>& intervals,
                       const tracker::AccelCalibration& acc, int folds);

inline constexpr std::size_t kMaxMagFitSamples = 2000;

}  // namespace armsim::sim
