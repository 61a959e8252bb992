#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "tracker/arm_kinematics.h"
#include "tracker/elbow_constraints.h"
#include "tracker/euler_kf.h"
#include "tracker/imu_sample.h"
#include "tracker/mounting_alignment.h"
#include "tracker/quat_filter.h"

/// The whole tracker for a two-IMU arm: one attitude filter per segment, the sensor-to-segment
/// alignment, the elbow constraints, forward kinematics and the elbow's angles.
namespace armsim::tracker {

/// Which attitude filter runs on each IMU.
enum class FilterKind {
  kEulerKf,     ///< the paper's Euler-angle Kalman filter (tracker/euler_kf.h)
  kQuatFilter,  ///< armsim's quaternion error-state filter (tracker/quat_filter.h)
};
/// "euler" | "quat"; false for anything else.
bool FilterKindFromString(const std::string& name, FilterKind& out);
const char* ToString(FilterKind kind);

/// One segment's attitude filter: the alternative held is the choice, its value the parameters.
using SegmentFilterParams = std::variant<EulerKfParams, QuatFilterParams>;
/// Which filter `params` chooses.
FilterKind KindOf(const SegmentFilterParams& params);

/// How each sensor's mounting on its segment is known.
enum class AlignmentMode {
  kNone,     ///< sensor frame = segment frame (the paper)
  kPosture,  ///< estimated from the calibration posture (tracker/mounting_alignment.h)
};
bool AlignmentModeFromString(const std::string& name, AlignmentMode& out);  ///< "none" | "posture"
const char* ToString(AlignmentMode mode);

/// The whole tracker's parameters. The named variants (paper, tilt_compensated, armsim) are
/// presets of this struct: tracker/variants.h.
struct ArmTrackerParams {
  SegmentFilterParams upper = EulerKfParams{};  ///< the upper-arm IMU's filter (default EulerKf)
  SegmentFilterParams fore = EulerKfParams{};   ///< the forearm IMU's filter
  ArmGeometry geometry;                         ///< segment lengths
  ConstraintMode constraint = ConstraintMode::kNone;
  ElbowRanges ranges;              ///< the feasible elbow (reject, project, pseudo_measurement)
  PseudoMeasurementParams pseudo;  ///< pseudo_measurement only
  AlignmentMode alignment = AlignmentMode::kNone;
  AlignmentParams alignment_params;  ///< posture only
  /// quat filter: the first warm_start_s seconds of each stream are held and each filter is
  /// warm-started on them (QuatFilter's WarmStart: forward, back, then the output from the
  /// start), so that the start is tracked with the bias and heading learned from those seconds
  /// instead of from one sample. 0: off (the filter starts cold on the first sample).
  double warm_start_s = 0.0;
  /// σ of the zero-phase smoothing of each segment's output orientation, s: a Gaussian-weighted
  /// local quadratic fit over ±3σ (tracker/orientation_smoother.h). Skin-mounted sensors wobble
  /// on their segments at 0.5–5 Hz, faster than most arm motion. The estimates then leave 3σ
  /// of input later. 0: off.
  double smoothing_s = 0.0;
  /// Both segments run the QuatFilter (pseudo_measurement and warm_start_s need it).
  bool UsesQuatFilters() const {
    return KindOf(upper) == FilterKind::kQuatFilter && KindOf(fore) == FilterKind::kQuatFilter;
  }
  /// Throws ParamError (tracker/param_error.h) naming the field ("upper.tilt_noise_rad");
  /// pseudo_measurement and warm_start_s need the quaternion filter on both segments (they use
  /// its error state and its WarmStart).
  void Validate() const;
};

/// One output sample, at an upper-arm sample time.
struct ArmEstimate {
  double t_s = 0.0;
  Eigen::Quaterniond q_world_upper = Eigen::Quaterniond::Identity();  ///< segment → NED
  Eigen::Quaterniond q_world_fore = Eigen::Quaterniond::Identity();   ///< segment → NED
  ArmPose pose;                       ///< elbow and wrist, world frame, relative to the shoulder
  ElbowAngles angles;                 ///< from q_upper_fore
  double violation_before_rad = 0.0;  ///< constraint violation of the filters' pair (CheckElbow)
  double violation_after_rad = 0.0;   ///< … of the pair output (after reject / project)
  bool held = false;                  ///< reject: this sample repeats the last feasible pair
  bool upper_mag_disturbed = false;   ///< quat filter: the field was judged disturbed
  bool fore_mag_disturbed = false;
};

/// What one segment's chain did over the run.
struct SegmentReport {
  MountingEstimate mounting;  ///< alignment = posture (valid = false and identity otherwise)
  std::uint64_t samples = 0, rejected = 0;  ///< filter counters (tracker/*_kf.h, quat_filter.h)
  std::uint64_t mag_rejected = 0, rest_samples = 0;          ///< quat filter only
  Eigen::Vector3d gyr_bias_radps = Eigen::Vector3d::Zero();  ///< final estimate (quat filter)
};

struct ArmTrack {
  std::vector<ArmEstimate> estimates;  ///< one per upper-arm sample
  SegmentReport upper, fore;
  std::size_t infeasible = 0;      ///< estimates whose filter pair violated the constraints
  std::size_t held = 0;            ///< reject: estimates holding the last feasible pair
  std::size_t projected = 0;       ///< project: estimates moved onto the feasible set
  std::size_t pseudo_updates = 0;  ///< pseudo_measurement: joint filter updates applied
};

/// The arm tracker fed as the samples arrive: RunArmTracker's estimates, bit for bit, with memory
/// bounded by how far the two streams' timestamps interleave rather than by their length (an
/// hour at 100 Hz is 360 000 estimates). Feed each stream in time order; before AddUpper(u),
/// every forearm sample with t ≤ u.t_s must have been given (later forearm samples may come
/// early: they wait). Estimates reach the sink in time order, each once the forearm outputs that
/// bracket it are final (one or two forearm samples later), the rest at Finish. With alignment =
/// posture the first search_s seconds of both streams are held until the mountings are
/// estimated from them (tracker/mounting_alignment.h reads no further), then replayed; with
/// warm_start_s > 0 the head is held that long too and warms the filters up before the replay.
class ArmTracker {
 public:
  using Sink = std::function<void(const ArmEstimate&)>;
  /// Validates params (ParamError naming the field).
  ArmTracker(const ArmTrackerParams& params, Sink sink);
  ~ArmTracker();
  ArmTracker(const ArmTracker&) = delete;
  ArmTracker& operator=(const ArmTracker&) = delete;

  void AddUpper(const ImuSample& sample);
  void AddFore(const ImuSample& sample);
  /// Processes what waits and emits the remaining estimates. Throws std::invalid_argument when
  /// the forearm stream had no sample, or none valid while the upper arm had some. Call once.
  void Finish();
  /// Counters and segment reports so far (estimates stay empty: they went to the sink); the
  /// segment reports are filled in by Finish. Empty when the upper stream had no sample.
  const ArmTrack& summary() const;
  /// Estimates not yet emitted (bounded by the interleave; a test of the streaming).
  std::size_t pending() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs both filters over their streams (each sorted by time) in time order, applies the
/// alignment and the constraints, and returns one estimate per upper-arm sample. The forearm
/// orientation at an upper-arm time is interpolated (slerp) between the two bracketing forearm
/// outputs, held at the ends; streams of equal timestamps pair exactly. With
/// pseudo_measurement, after each upper-arm sample the joint update couples both filters'
/// current states (the forearm's newest sample at or before that time).
ArmTrack RunArmTracker(const std::vector<ImuSample>& upper, const std::vector<ImuSample>& fore,
                       const ArmTrackerParams& params);

/// RunArmTracker(...).estimates.
std::vector<ArmEstimate> TrackArm(const std::vector<ImuSample>& upper,
                                  const std::vector<ImuSample>& fore,
                                  const ArmTrackerParams& params);

}  // namespace armsim::tracker
