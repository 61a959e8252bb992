#include "tracker/arm_pipeline.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>

namespace armsim::tracker {
namespace {

// validates one sub-struct and prefixes its complaint with the sub-struct's name ("upper.").
template <typename Validatable>
void ValidateField(const char* prefix, const Validatable& field) {
  try {
    field.Validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string(prefix) + error.what());
  }
}

// One segment's attitude filter, whichever kind the parameters ask for.
class SegmentFilter {
 public:
  SegmentFilter(FilterKind kind, const EulerKfParams& euler, const QuatFilterParams& quat) {
    if (kind == FilterKind::kQuatFilter)
      filter_.emplace<QuatFilter>(quat);
    else
      filter_.emplace<EulerKf>(euler);
  }
  // true when the sample was accepted (the filter's sample counter moved).
  bool Update(const ImuSample& sample) {
    return std::visit(
        [&](auto& f) {
          const std::uint64_t before = f.state().samples;
          f.Update(sample);
          return f.state().samples != before;
        },
        filter_);
  }
  Eigen::Quaterniond q_world_sensor() const {
    return std::visit([](const auto& f) { return f.q_world_sensor(); }, filter_);
  }
  double t_s() const {
    return std::visit([](const auto& f) { return f.state().t_s; }, filter_);
  }
  bool initialised() const {
    return std::visit([](const auto& f) { return f.state().initialised; }, filter_);
  }
  // trace of the attitude covariance, rad² (the share of a projection each segment takes).
  double attitude_variance() const {
    if (const auto* q = std::get_if<QuatFilter>(&filter_)) return q->state().P.topLeftCorner<3, 3>().trace();
    return std::get<EulerKf>(filter_).state().P.trace();
  }
  QuatFilter* quat() { return std::get_if<QuatFilter>(&filter_); }
  bool mag_disturbed() const {
    const auto* q = std::get_if<QuatFilter>(&filter_);
    return q != nullptr && q->state().mag_disturbed;
  }
  void Report(SegmentReport& r) const {
    if (const auto* q = std::get_if<QuatFilter>(&filter_)) {
      const QuatFilterState& s = q->state();
      r.samples = s.samples, r.rejected = s.rejected;
      r.mag_rejected = s.mag_rejected, r.rest_samples = s.rest_samples;
      r.gyr_bias_radps = s.gyr_bias_radps;
    } else {
      const EulerKfState& s = std::get<EulerKf>(filter_).state();
      r.samples = s.samples, r.rejected = s.rejected;
    }
  }

 private:
  std::variant<EulerKf, QuatFilter> filter_{std::in_place_type<EulerKf>};
};

// The filter output of one stream: accepted sample times and sensor orientations.
struct Track {
  std::vector<double> t_s;
  std::vector<Eigen::Quaterniond> q_world_sensor;
  std::vector<char> mag_disturbed;
  std::vector<double> attitude_variance;  ///< rad², trace of the attitude covariance
  std::vector<double> violation_before;   ///< upper track, pseudo_measurement: before the update
};

// the stream at `t_s`: slerp between the bracketing outputs, held before the first and after the
// last. `times_s` is strictly increasing (the filter rejects anything else) and not empty.
std::size_t Bracket(double t_s, const std::vector<double>& times_s, double& s) {
  s = 0.0;
  const auto after = std::upper_bound(times_s.begin(), times_s.end(), t_s);
  if (after == times_s.begin()) return 0;
  if (after == times_s.end()) return times_s.size() - 1;
  const std::size_t i1 = static_cast<std::size_t>(after - times_s.begin());
  const std::size_t i0 = i1 - 1;
  // equal timestamps pair exactly, not through slerp's rounding.
  if (t_s != times_s[i0]) s = (t_s - times_s[i0]) / (times_s[i1] - times_s[i0]);
  return i0;
}

Eigen::Quaterniond At(const Track& track, double t_s, bool* disturbed) {
  double s = 0.0;
  const std::size_t i0 = Bracket(t_s, track.t_s, s);
  if (disturbed != nullptr) *disturbed = track.mag_disturbed[i0] != 0;
  if (s == 0.0) return track.q_world_sensor[i0];
  return track.q_world_sensor[i0].slerp(s, track.q_world_sensor[i0 + 1]);
}

void Record(Track& track, const SegmentFilter& f) {
  track.t_s.push_back(f.t_s());
  track.q_world_sensor.push_back(f.q_world_sensor());
  track.mag_disturbed.push_back(f.mag_disturbed() ? 1 : 0);
  track.attitude_variance.push_back(f.attitude_variance());
}

}  // namespace

bool FilterKindFromString(const std::string& name, FilterKind& out) {
  if (name == "euler") return out = FilterKind::kEulerKf, true;
  if (name == "quat") return out = FilterKind::kQuatFilter, true;
  return false;
}
const char* ToString(FilterKind kind) {
  return kind == FilterKind::kQuatFilter ? "quat" : "euler";
}

bool AlignmentModeFromString(const std::string& name, AlignmentMode& out) {
  if (name == "none") return out = AlignmentMode::kNone, true;
  if (name == "posture") return out = AlignmentMode::kPosture, true;
  return false;
}
const char* ToString(AlignmentMode mode) {
  return mode == AlignmentMode::kPosture ? "posture" : "none";
}

void ArmTrackerParams::Validate() const {
  if (filter != FilterKind::kEulerKf && filter != FilterKind::kQuatFilter)
    throw std::invalid_argument("filter must be kEulerKf or kQuatFilter");
  if (filter == FilterKind::kEulerKf) {
    ValidateField("upper.", upper);
    ValidateField("fore.", fore);
  } else {
    ValidateField("upper_q.", upper_q);
    ValidateField("fore_q.", fore_q);
  }
  ValidateField("geometry.", geometry);
  ValidateField("ranges.", ranges);
  if (constraint == ConstraintMode::kPseudoMeasurement) {
    ValidateField("pseudo.", pseudo);
    if (filter != FilterKind::kQuatFilter)
      throw std::invalid_argument(
          "filter must be quat for constraint mode pseudo_measurement (it updates the filters' error "
          "states)");
  }
  if (alignment == AlignmentMode::kPosture) ValidateField("alignment_params.", alignment_params);
}

ArmTrack RunArmTracker(const std::vector<ImuSample>& upper, const std::vector<ImuSample>& fore,
                       const ArmTrackerParams& params) {
  params.Validate();
  if (fore.empty()) throw std::invalid_argument("fore stream is empty");
  ArmTrack out;
  if (upper.empty()) return out;  // nothing to estimate at

  // segment ← sensor for each IMU: estimated from the posture, or identity (sensor = segment).
  Eigen::Quaterniond q_upper_sensor = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_fore_sensor = Eigen::Quaterniond::Identity();
  if (params.alignment == AlignmentMode::kPosture) {
    out.upper.mounting = EstimateMounting(upper, params.alignment_params);
    out.fore.mounting = EstimateMounting(fore, params.alignment_params);
    if (out.upper.mounting.valid) q_upper_sensor = out.upper.mounting.q_segment_sensor;
    if (out.fore.mounting.valid) q_fore_sensor = out.fore.mounting.q_segment_sensor;
  }

  // Both filters step in time order: before each upper-arm sample, every forearm sample up to
  // its time. The pseudo-measurement then couples the two current states.
  SegmentFilter upper_f(params.filter, params.upper, params.upper_q);
  SegmentFilter fore_f(params.filter, params.fore, params.fore_q);
  Track upper_track, fore_track;
  upper_track.t_s.reserve(upper.size());
  fore_track.t_s.reserve(fore.size());
  std::vector<std::size_t> upper_of_sample;  // upper_track index behind each upper sample
  upper_of_sample.reserve(upper.size());
  std::size_t next_fore = 0;
  auto advance_fore = [&](double until_s, bool all) {
    while (next_fore < fore.size() && (all || fore[next_fore].t_s <= until_s)) {
      if (fore_f.Update(fore[next_fore])) Record(fore_track, fore_f);
      ++next_fore;
    }
  };
  double pseudo_before = 0.0;
  for (const ImuSample& sample : upper) {
    advance_fore(sample.t_s, false);
    pseudo_before = -1.0;  // no update at this sample
    const bool accepted = upper_f.Update(sample);
    if (accepted && params.constraint == ConstraintMode::kPseudoMeasurement &&
        upper_f.initialised() && fore_f.initialised() && !fore_track.t_s.empty()) {
      QuatFilterState su = upper_f.quat()->state(), sf = fore_f.quat()->state();
      pseudo_before = CheckElbow(su.q_world_sensor * q_upper_sensor.conjugate(),
                                 sf.q_world_sensor * q_fore_sensor.conjugate(), params.ranges)
                          .violation_rad;
      // a skipped update leaves both states as they were, so writing them back is harmless
      const double innovation = PseudoMeasurementUpdate(su, sf, q_upper_sensor, q_fore_sensor,
                                                        params.ranges, params.pseudo);
      upper_f.quat()->set_state(su);
      fore_f.quat()->set_state(sf);
      fore_track.q_world_sensor.back() = sf.q_world_sensor;  // the corrected forearm output
      if (innovation != 0.0) ++out.pseudo_updates;
    }
    if (accepted || upper_track.t_s.empty()) {
      Record(upper_track, upper_f);
      upper_track.violation_before.push_back(pseudo_before);
    }
    upper_of_sample.push_back(upper_track.t_s.size() - 1);
  }
  advance_fore(0.0, true);
  upper_f.Report(out.upper);
  fore_f.Report(out.fore);
  if (fore_track.t_s.empty()) throw std::invalid_argument("fore stream has no valid sample");

  const Eigen::Quaterniond q_sensor_upper = q_upper_sensor.conjugate();
  const Eigen::Quaterniond q_sensor_fore = q_fore_sensor.conjugate();
  out.estimates.reserve(upper.size());
  SegmentPair last_feasible;
  bool have_feasible = false;
  for (std::size_t k = 0; k < upper.size(); ++k) {
    const std::size_t iu = upper_of_sample[k];
    ArmEstimate e;
    e.t_s = upper[k].t_s;
    e.upper_mag_disturbed = upper_track.mag_disturbed[iu] != 0;
    // a rejected upper sample repeats the last accepted estimate, paired at that estimate's time.
    SegmentPair pair;
    pair.q_world_upper = upper_track.q_world_sensor[iu];
    pair.q_world_fore = At(fore_track, upper_track.t_s[iu], &e.fore_mag_disturbed);
    // sensor → segment only where a mounting was estimated (identity stays bit-exact)
    if (out.upper.mounting.valid)
      pair.q_world_upper = (pair.q_world_upper * q_sensor_upper).normalized();
    if (out.fore.mounting.valid)
      pair.q_world_fore = (pair.q_world_fore * q_sensor_fore).normalized();
    const ConstraintCheck before = CheckElbow(pair.q_world_upper, pair.q_world_fore, params.ranges);
    e.violation_before_rad = before.violation_rad;
    // pseudo_measurement: "before" is the filters' pair before the joint update moved it
    if (params.constraint == ConstraintMode::kPseudoMeasurement &&
        upper_track.violation_before[iu] >= 0.0)
      e.violation_before_rad = upper_track.violation_before[iu];
    if (e.violation_before_rad > 0.0) ++out.infeasible;
    switch (params.constraint) {
      case ConstraintMode::kReject:
        // the paper (§4): an infeasible pair is dropped; the last feasible one stands in for it.
        if (before.feasible()) {
          last_feasible = pair, have_feasible = true;
        } else if (have_feasible) {
          pair = last_feasible, e.held = true, ++out.held;
        }
        break;
      case ConstraintMode::kProject:
        if (!before.feasible()) {
          double s_fore = 0.0;
          const std::size_t jf = Bracket(upper_track.t_s[iu], fore_track.t_s, s_fore);
          const double vu = upper_track.attitude_variance[iu];
          const double vf = fore_track.attitude_variance[jf];
          const double share = vu + vf > 0.0 ? vu / (vu + vf) : 0.5;
          pair = ProjectElbow(pair, params.ranges, share);
          ++out.projected;
        }
        break;
      case ConstraintMode::kNone:
      case ConstraintMode::kPseudoMeasurement:
        break;
    }
    e.q_world_upper = pair.q_world_upper;
    e.q_world_fore = pair.q_world_fore;
    // only reject and project change the output pair; otherwise the check above stands for it
    const bool output_changed = params.constraint == ConstraintMode::kReject ||
                                params.constraint == ConstraintMode::kProject;
    const ConstraintCheck after =
        output_changed ? CheckElbow(e.q_world_upper, e.q_world_fore, params.ranges) : before;
    e.violation_after_rad = after.violation_rad;
    e.pose = ForwardKinematics(e.q_world_upper, e.q_world_fore, params.geometry);
    e.angles = after.angles;  // ElbowAnglesFrom of the output pair (CheckElbow computes it)
    out.estimates.push_back(e);
  }
  return out;
}

std::vector<ArmEstimate> TrackArm(const std::vector<ImuSample>& upper,
                                  const std::vector<ImuSample>& fore,
                                  const ArmTrackerParams& params) {
  return RunArmTracker(upper, fore, params).estimates;
}

}  // namespace armsim::tracker
