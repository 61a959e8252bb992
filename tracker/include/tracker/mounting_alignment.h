#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "tracker/imu_sample.h"
#include "tracker/static_detector.h"

/// Sensor-to-segment alignment from the calibration posture at the start of a recording.
///
/// The posture (docs/tracker.md, "Calibration posture"): elbow straight throughout,
///   1. arm hanging relaxed straight down, held still ≥ 1 s  → the segment's −X points up;
///   2. arm raised forward to horizontal, palm down (the reference pose of docs/frames.md), held
///      still ≥ 1 s                                             → the segment's −Y points up.
/// Both segments take both poses, so each IMU sees the "up" direction (its accelerometer at rest)
/// along two known segment axes; the rotation segment ← sensor follows from the two vector pairs
/// (Wahba's problem, solved exactly by SVD). The heading of the person does not enter.
namespace armsim::tracker {

/// The segment's "up" direction in each pose of the posture (segment frame, unit).
inline const Eigen::Vector3d kUpSegmentHanging(-1.0, 0.0, 0.0);    ///< pose 1: −X up
inline const Eigen::Vector3d kUpSegmentReference(0.0, -1.0, 0.0);  ///< pose 2: −Y up

struct AlignmentParams {
  double search_s = 15.0;           ///< only the first search_s seconds are looked at
  double window_s = 0.5;            ///< static-detector window (tracker/static_detector.h)
  double min_static_s = 1.0;        ///< a pose must be held at least this long
  double min_separation_rad = 1.0;  ///< the two poses' up directions must differ by ≥ this (57°)
  /// the second pose must start within this long after the first ends: the posture is one raise
  /// of the arm, and a still moment later in the task (a corner of a path) is not its second pose
  double max_gap_s = 5.0;
  /// the fallback hold detector (when the variance detector finds no posture, e.g. a sensor on
  /// wobbling skin or an elbow with laxity): a hold is where the accelerometer averaged over
  /// window_s keeps its direction within this angle of the hold's mean direction
  double direction_tol_rad = 0.105;  // 6°
  /// passed on to DetectStatic (its StaticDetectorParams fields of the same names): σ of one
  /// accelerometer axis per sample, the variance threshold factor, and the gyro σ (≤ 0: the
  /// gyro is not used). Defaults as there: 0.03 m/s², 2, gyro off.
  double acc_noise_mps2 = 0.03;
  double threshold_factor = 2.0;
  double gyr_noise_radps = 0.0;
  void Validate() const;  ///< throws ParamError naming the field
};

struct MountingEstimate {
  bool valid = false;
  std::string message;  ///< why not valid, or what was used
  Eigen::Quaterniond q_segment_sensor = Eigen::Quaterniond::Identity();
  double end_s = 0.0;           ///< end of the second pose's interval
  double separation_rad = 0.0;  ///< angle between the two poses' up directions in the sensor frame
  /// misfit of the two pairs (non-orthogonality of the poses): the larger of the angles between
  /// each segment axis and its rotated measurement, = |separation − 90°| / 2
  double residual_rad = 0.0;
};

/// Finds the two poses (the first held interval, then the first later one that starts within
/// max_gap_s of its end and whose up direction is at least min_separation_rad away) and solves for
/// q_segment_sensor. Holds come from the static detector at acc_noise_mps2, retried at 2, 4, 8 and
/// 16 times that level (the per-sample noise grows with the output rate); when no level gives a
/// posture, from DetectDirectionHolds (skin wobble and elbow laxity keep a sensor from ever being
/// still, but not its averaged "up" direction from holding). Not valid (with a message) when no
/// posture is found in the search window.
MountingEstimate EstimateMounting(const std::vector<ImuSample>& samples,
                                  const AlignmentParams& params = {});

/// Holds of the accelerometer's direction: intervals of at least min_static_s + window_s (the
/// average smears each end by half a window) where the specific force averaged over window_s
/// (centred) stays within direction_tol_rad of the interval's mean direction. For sensors that are
/// never still (soft tissue, laxity) yet hold a pose on average. Each interval's acc_mean_mps2 is
/// the plain mean of its samples.
std::vector<StaticInterval> DetectDirectionHolds(const std::vector<ImuSample>& samples,
                                                 const AlignmentParams& params = {});

/// The exact solution for two (segment axis, sensor measurement) pairs of unit "up" directions:
/// the rotation R minimising Σ‖u_seg,i − R u_sensor,i‖² (SVD with det = +1).
/// Inputs are normalised here (std::invalid_argument for a zero or non-finite vector). When the
/// pairs give only one direction (both parallel), the turn about it is undetermined: the result is
/// then the shortest arc taking that sensor direction onto the segment direction. Returned with
/// w ≥ 0.
Eigen::Quaterniond SolveTwoVectorAlignment(const Eigen::Vector3d& up_segment_1,
                                           const Eigen::Vector3d& up_sensor_1,
                                           const Eigen::Vector3d& up_segment_2,
                                           const Eigen::Vector3d& up_sensor_2);

/// The segment's orientation from the sensor's: q_world_segment = q_world_sensor ⊗
/// q_segment_sensor⁻¹
/// (= q_world_sensor ⊗ q_sensor_segment).
Eigen::Quaterniond SegmentOrientation(const Eigen::Quaterniond& q_world_sensor,
                                      const Eigen::Quaterniond& q_segment_sensor);

/// The samples expressed in the segment frame (v_segment = q_segment_sensor · v_sensor for the
/// rate, the specific force and the field): after this, a tracker that assumes sensor frame =
/// segment frame estimates the segment's orientation. Times and non-finite values pass unchanged.
std::vector<ImuSample> ToSegmentFrame(std::vector<ImuSample> samples,
                                      const Eigen::Quaterniond& q_segment_sensor);

}  // namespace armsim::tracker
