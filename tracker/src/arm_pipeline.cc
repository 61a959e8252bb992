#include "tracker/arm_pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "tracker/orientation_smoother.h"
#include "tracker/param_error.h"

namespace armsim::tracker {
namespace {

// One segment's attitude filter, whichever kind the parameters ask for.
class SegmentFilter {
 public:
  explicit SegmentFilter(const SegmentFilterParams& params) {
    if (const auto* quat = std::get_if<QuatFilterParams>(&params))
      filter_.emplace<QuatFilter>(*quat);
    else
      filter_.emplace<EulerKf>(std::get<EulerKfParams>(params));
  }
  // true when the sample was accepted (the filter's sample counter moved); after WarmStart, the
  // warm-start's own first sample is accepted as it stands.
  bool Update(const ImuSample& sample) {
    if (primed_ && sample.t_s == primed_t_s_) {
      primed_ = false;
      return true;
    }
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
    if (const auto* q = std::get_if<QuatFilter>(&filter_))
      return q->state().P.topLeftCorner<3, 3>().trace();
    return std::get<EulerKf>(filter_).state().P.trace();
  }
  QuatFilter* quat() { return std::get_if<QuatFilter>(&filter_); }
  // quat filter only (ArmTrackerParams::Validate): warm-started on `head`, from which the replay
  // then starts again
  void WarmStart(const std::vector<ImuSample>& head) {
    primed_t_s_ = tracker::WarmStart(*quat(), head);
    primed_ = primed_t_s_ == primed_t_s_;  // not NaN: a sample was accepted
  }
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
  bool primed_ = false;
  double primed_t_s_ = 0.0;
};

// One filter output: an accepted sample's time and the filter's state after it.
struct Output {
  double t_s = 0.0;
  Eigen::Quaterniond q_world_sensor = Eigen::Quaterniond::Identity();
  bool mag_disturbed = false;
  double attitude_variance = 0.0;  ///< rad², trace of the attitude covariance
  double violation_before = -1.0;  ///< upper, pseudo_measurement: before the update (< 0: none)
};

Output Record(const SegmentFilter& f) {
  Output o;
  o.t_s = f.t_s();
  o.q_world_sensor = f.q_world_sensor();
  o.mag_disturbed = f.mag_disturbed();
  o.attitude_variance = f.attitude_variance();
  return o;
}

// the first forearm output later than t_s (outputs.size() when none is). Times strictly
// increase (the filter rejects anything else).
std::size_t FirstAfter(double t_s, const std::deque<Output>& outputs) {
  const auto after = std::upper_bound(outputs.begin(), outputs.end(), t_s,
                                      [](double t, const Output& o) { return t < o.t_s; });
  return static_cast<std::size_t>(after - outputs.begin());
}

// the forearm output at `t_s`, given FirstAfter(t_s): the bracketing pair (i0, i0 + 1) and the
// slerp fraction s, held at outputs[0] before the first and at the last after it. `outputs` is
// not empty.
std::size_t Bracket(double t_s, const std::deque<Output>& outputs, std::size_t after, double& s) {
  s = 0.0;
  if (after == 0) return 0;
  if (after == outputs.size()) return outputs.size() - 1;
  const std::size_t i0 = after - 1;
  // equal timestamps pair exactly, not through slerp's rounding.
  if (t_s != outputs[i0].t_s) s = (t_s - outputs[i0].t_s) / (outputs[after].t_s - outputs[i0].t_s);
  return i0;
}

}  // namespace

bool FilterKindFromString(const std::string& name, FilterKind& out) {
  if (name == "euler") return out = FilterKind::kEulerKf, true;
  if (name == "quat") return out = FilterKind::kQuatFilter, true;
  return false;
}
const char* ToString(FilterKind kind) { return kind == FilterKind::kQuatFilter ? "quat" : "euler"; }

bool AlignmentModeFromString(const std::string& name, AlignmentMode& out) {
  if (name == "none") return out = AlignmentMode::kNone, true;
  if (name == "posture") return out = AlignmentMode::kPosture, true;
  return false;
}
const char* ToString(AlignmentMode mode) {
  return mode == AlignmentMode::kPosture ? "posture" : "none";
}

FilterKind KindOf(const SegmentFilterParams& params) {
  return std::holds_alternative<QuatFilterParams>(params) ? FilterKind::kQuatFilter
                                                          : FilterKind::kEulerKf;
}

void ArmTrackerParams::Validate() const {
  const ParamCheck check("ArmTrackerParams");
  for (const auto& [name, segment] : {std::pair{"upper", &upper}, std::pair{"fore", &fore}})
    std::visit([&, name = name](const auto& p) { check.Nested(name, p); }, *segment);
  check.Nested("geometry", geometry);
  check.Nested("ranges", ranges);
  if (constraint == ConstraintMode::kPseudoMeasurement) {
    check.Nested("pseudo", pseudo);
    check.Require(UsesQuatFilters(), "constraint",
                  "pseudo_measurement needs filter quat on both segments (it updates the "
                  "filters' error states)");
  }
  if (alignment == AlignmentMode::kPosture) check.Nested("alignment_params", alignment_params);
  check.InClosed("warm_start_s", warm_start_s, 0.0, 600.0, "[0, 600] s");
  check.InClosed("smoothing_s", smoothing_s, 0.0, 10.0, "[0, 10] s");
  check.Require(warm_start_s == 0.0 || UsesQuatFilters(), "warm_start_s",
                "needs filter quat on both segments (EulerKf has no warm start)");
}

struct ArmTracker::Impl {
  Impl(const ArmTrackerParams& p, Sink s)
      : params(p),
        sink(std::move(s)),
        upper_f(p.upper),
        fore_f(p.fore),
        released(p.alignment != AlignmentMode::kPosture && p.warm_start_s == 0.0),
        hold_s(std::max(p.alignment == AlignmentMode::kPosture ? p.alignment_params.search_s : 0.0,
                        p.warm_start_s)) {
    if (p.smoothing_s > 0.0)
      smoother_upper.emplace(p.smoothing_s), smoother_fore.emplace(p.smoothing_s);
  }

  ArmTrackerParams params;
  Sink sink;
  SegmentFilter upper_f, fore_f;
  ArmTrack out;
  std::uint64_t upper_given = 0, fore_given = 0;
  bool finished = false;
  // alignment = posture or a warm start: the head of each stream, held until the mountings are
  // estimated and the filters warmed up
  bool released;
  double hold_s;  // how long a head is held: the posture search, the warm start, whichever longer
  std::vector<ImuSample> head_upper, head_fore;
  // segment ← sensor for each IMU: estimated from the posture, or identity (sensor = segment)
  Eigen::Quaterniond q_upper_sensor = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_fore_sensor = Eigen::Quaterniond::Identity();
  std::deque<ImuSample> fore_waiting;  // given, later than the newest upper sample processed
  std::deque<Output> fore_track;       // from the oldest output a pending estimate may need
  Output last_upper;                   // the newest upper output (a rejected sample repeats it)
  bool have_upper = false;
  struct Pending {
    double t_s;    // the upper sample's time
    Output upper;  // the upper output behind it
  };
  std::deque<Pending> pending;
  SegmentPair last_feasible;
  bool have_feasible = false;
  // smoothing_s > 0: the emitted estimates within reach of the next one to smooth, and its index
  std::deque<ArmEstimate> smoothing;
  std::size_t next_smoothed = 0;
  std::optional<OrientationSmoother> smoother_upper, smoother_fore;  // smoothing_s > 0 only

  void Given(const ImuSample& sample, bool upper) {
    if (finished) throw std::logic_error("ArmTracker: a sample after Finish");
    ++(upper ? upper_given : fore_given);
    if (!released) {
      (upper ? head_upper : head_fore).push_back(sample);
      // EstimateMounting reads t ≤ first + search_s only, the warm start t ≤ first +
      // warm_start_s: once both streams are past both, the head is all they will see
      auto past = [&](const std::vector<ImuSample>& h) {
        return !h.empty() && h.back().t_s > h.front().t_s + hold_s;
      };
      if (past(head_upper) && past(head_fore)) Release();
      return;
    }
    if (upper) {
      Step(sample);
    } else {
      fore_waiting.push_back(sample);
    }
  }

  // estimates both mountings from the held heads and warms the filters up on them, then feeds
  // them through in order.
  void Release() {
    released = true;
    if (!head_upper.empty() && params.alignment == AlignmentMode::kPosture) {
      // an empty upper stream gives no estimate at all
      out.upper.mounting = EstimateMounting(head_upper, params.alignment_params);
      out.fore.mounting = EstimateMounting(head_fore, params.alignment_params);
      if (out.upper.mounting.valid) q_upper_sensor = out.upper.mounting.q_segment_sensor;
      if (out.fore.mounting.valid) q_fore_sensor = out.fore.mounting.q_segment_sensor;
    }
    if (params.warm_start_s > 0.0) {
      auto warm = [&](SegmentFilter& f, const std::vector<ImuSample>& h) {
        if (h.empty()) return;
        const double until_s = h.front().t_s + params.warm_start_s;
        const auto end =
            std::find_if(h.begin(), h.end(), [&](const ImuSample& x) { return x.t_s > until_s; });
        f.WarmStart(std::vector<ImuSample>(h.begin(), end));
      };
      warm(upper_f, head_upper);
      warm(fore_f, head_fore);
    }
    std::vector<ImuSample> upper = std::move(head_upper), fore = std::move(head_fore);
    head_upper.clear(), head_fore.clear();
    fore_waiting.insert(fore_waiting.end(), fore.begin(), fore.end());
    for (const ImuSample& u : upper) Step(u);
  }

  // every waiting forearm sample up to until_s (all of them when `all`) through its filter
  void AdvanceFore(double until_s, bool all) {
    while (!fore_waiting.empty() && (all || fore_waiting.front().t_s <= until_s)) {
      if (fore_f.Update(fore_waiting.front())) fore_track.push_back(Record(fore_f));
      fore_waiting.pop_front();
    }
  }

  // Both filters step in time order: before each upper-arm sample, every forearm sample up to its
  // time. The pseudo-measurement then couples the two current states.
  void Step(const ImuSample& sample) {
    AdvanceFore(sample.t_s, false);
    double pseudo_before = -1.0;  // no update at this sample
    const bool accepted = upper_f.Update(sample);
    if (accepted && params.constraint == ConstraintMode::kPseudoMeasurement &&
        upper_f.initialised() && fore_f.initialised() && !fore_track.empty()) {
      QuatFilterState su = upper_f.quat()->state(), sf = fore_f.quat()->state();
      pseudo_before = CheckElbow(su.q_world_sensor * q_upper_sensor.conjugate(),
                                 sf.q_world_sensor * q_fore_sensor.conjugate(), params.ranges)
                          .violation_rad;
      // a skipped update leaves both states as they were, so writing them back is harmless
      const double innovation = PseudoMeasurementUpdate(su, sf, q_upper_sensor, q_fore_sensor,
                                                        params.ranges, params.pseudo);
      upper_f.quat()->set_state(su);
      fore_f.quat()->set_state(sf);
      fore_track.back().q_world_sensor = sf.q_world_sensor;  // the corrected forearm output
      if (innovation != 0.0) ++out.pseudo_updates;
    }
    if (accepted || !have_upper) {
      last_upper = Record(upper_f);
      last_upper.violation_before = pseudo_before;
      have_upper = true;
    }
    pending.push_back({sample.t_s, last_upper});
    EmitReady(false);
  }

  // emits the pending estimates whose forearm bracket is final: a forearm output later than the
  // pairing time exists and, with pseudo_measurement (which rewrites the newest forearm output),
  // one after that too. `all`: the streams have ended, every bracket is final.
  void EmitReady(bool all) {
    const std::size_t need_after = params.constraint == ConstraintMode::kPseudoMeasurement ? 2 : 1;
    while (!pending.empty() && !fore_track.empty()) {
      const Pending& p = pending.front();
      const std::size_t after = FirstAfter(p.upper.t_s, fore_track);
      if (!all && fore_track.size() - after < need_after) return;
      Emit(p, after);
      pending.pop_front();
    }
  }

  // `first_after`: FirstAfter(p.upper.t_s, fore_track)
  void Emit(const Pending& p, std::size_t first_after) {
    ArmEstimate e;
    e.t_s = p.t_s;
    e.upper_mag_disturbed = p.upper.mag_disturbed;
    // a rejected upper sample repeats the last accepted estimate, paired at that estimate's time.
    double s = 0.0;
    const std::size_t i0 = Bracket(p.upper.t_s, fore_track, first_after, s);
    // later estimates pair at the same time or later: nothing before i0 is needed again
    fore_track.erase(fore_track.begin(), fore_track.begin() + static_cast<std::ptrdiff_t>(i0));
    const Output& f0 = fore_track.front();
    e.fore_mag_disturbed = f0.mag_disturbed;
    SegmentPair pair;
    pair.q_world_upper = p.upper.q_world_sensor;
    pair.q_world_fore =
        s == 0.0 ? f0.q_world_sensor : f0.q_world_sensor.slerp(s, fore_track[1].q_world_sensor);
    // sensor → segment only where a mounting was estimated (identity stays bit-exact)
    if (out.upper.mounting.valid)
      pair.q_world_upper = (pair.q_world_upper * q_upper_sensor.conjugate()).normalized();
    if (out.fore.mounting.valid)
      pair.q_world_fore = (pair.q_world_fore * q_fore_sensor.conjugate()).normalized();
    const ConstraintCheck before = CheckElbow(pair.q_world_upper, pair.q_world_fore, params.ranges);
    e.violation_before_rad = before.violation_rad;
    // pseudo_measurement: "before" is the filters' pair before the joint update moved it
    if (params.constraint == ConstraintMode::kPseudoMeasurement && p.upper.violation_before >= 0.0)
      e.violation_before_rad = p.upper.violation_before;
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
          // each segment takes a share of the move in proportion to its attitude variance
          // (the variance of the bracket's earlier forearm output)
          const double vu = p.upper.attitude_variance, vf = f0.attitude_variance;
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
    if (params.smoothing_s > 0.0) {
      smoothing.push_back(e);
      Smooth(false);
    } else {
      sink(e);
    }
  }

  // smoothing_s > 0: emits each held estimate whose window (±3σ) is complete (`all`: the
  // stream has ended, every window is as complete as it gets), each segment's orientation
  // replaced by the local quadratic fit over the window (tracker/orientation_smoother.h).
  void Smooth(bool all) {
    if (!smoother_upper) return;  // smoothing off: Emit sank every estimate itself
    const double reach = smoother_upper->reach_s();
    while (next_smoothed < smoothing.size()) {
      const ArmEstimate& c = smoothing[next_smoothed];
      if (!all && !(smoothing.back().t_s > c.t_s + reach)) return;
      smoother_upper->Begin(c.t_s, c.q_world_upper);
      smoother_fore->Begin(c.t_s, c.q_world_fore);
      for (const ArmEstimate& x : smoothing) {
        smoother_upper->Add(x.t_s, x.q_world_upper);
        smoother_fore->Add(x.t_s, x.q_world_fore);
      }
      ArmEstimate e = c;
      e.q_world_upper = smoother_upper->Result();
      e.q_world_fore = smoother_fore->Result();
      const ConstraintCheck after = CheckElbow(e.q_world_upper, e.q_world_fore, params.ranges);
      e.violation_after_rad = after.violation_rad;
      e.pose = ForwardKinematics(e.q_world_upper, e.q_world_fore, params.geometry);
      e.angles = after.angles;
      sink(e);
      ++next_smoothed;
      // the next estimate's window starts later: drop what it cannot reach
      while (next_smoothed < smoothing.size() &&
             smoothing.front().t_s < smoothing[next_smoothed].t_s - reach) {
        smoothing.pop_front();
        --next_smoothed;
      }
    }
  }

  void Finish() {
    if (finished) throw std::logic_error("ArmTracker: Finish called twice");
    finished = true;
    if (fore_given == 0) throw std::invalid_argument("fore stream is empty");
    if (upper_given == 0) return;  // nothing to estimate at
    if (!released) Release();
    AdvanceFore(0.0, true);
    upper_f.Report(out.upper);
    fore_f.Report(out.fore);
    if (fore_track.empty()) throw std::invalid_argument("fore stream has no valid sample");
    EmitReady(true);
    Smooth(true);
  }
};

ArmTracker::ArmTracker(const ArmTrackerParams& params, Sink sink) {
  params.Validate();
  impl_ = std::make_unique<Impl>(params, std::move(sink));
}
ArmTracker::~ArmTracker() = default;
void ArmTracker::AddUpper(const ImuSample& sample) { impl_->Given(sample, true); }
void ArmTracker::AddFore(const ImuSample& sample) { impl_->Given(sample, false); }
void ArmTracker::Finish() { impl_->Finish(); }
const ArmTrack& ArmTracker::summary() const { return impl_->out; }
std::size_t ArmTracker::pending() const {
  return impl_->pending.size() + impl_->head_upper.size() +
         (impl_->smoothing.size() - impl_->next_smoothed);
}

ArmTrack RunArmTracker(const std::vector<ImuSample>& upper, const std::vector<ImuSample>& fore,
                       const ArmTrackerParams& params) {
  std::vector<ArmEstimate> estimates;
  estimates.reserve(upper.size());
  ArmTracker tracker(params, [&](const ArmEstimate& e) { estimates.push_back(e); });
  std::size_t next_fore = 0;
  for (const ImuSample& u : upper) {
    while (next_fore < fore.size() && fore[next_fore].t_s <= u.t_s)
      tracker.AddFore(fore[next_fore++]);
    tracker.AddUpper(u);
  }
  while (next_fore < fore.size()) tracker.AddFore(fore[next_fore++]);
  tracker.Finish();
  ArmTrack out = tracker.summary();
  out.estimates = std::move(estimates);
  return out;
}

std::vector<ArmEstimate> TrackArm(const std::vector<ImuSample>& upper,
                                  const std::vector<ImuSample>& fore,
                                  const ArmTrackerParams& params) {
  return RunArmTracker(upper, fore, params).estimates;
}

}  // namespace armsim::tracker
