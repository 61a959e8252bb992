#include "tracker/variants.h"

namespace armsim::tracker {
namespace {

// The armsim variant's own choices (docs/tracker.md, "The armsim variant"). A segment's
// accelerations come and go within a fraction of a second, so its low-pass is short (a hand-held
// single IMU keeps QuatFilterParams' 1 s); the wobble of skin-mounted sensors (0.5–5 Hz) is
// smoothed with σ = 0.15 s. No warm start: a slow turn can pass for rest in its backward pass.
constexpr double kArmsimAccLpTau_s = 0.1;
constexpr double kArmsimSmoothing_s = 0.15;

}  // namespace

const std::vector<std::string>& ArmTrackerVariantNames() {
  static const std::vector<std::string> kNames = {"paper", "tilt_compensated", "armsim"};
  return kNames;
}

std::string ArmTrackerVariantList() {
  std::string out;
  for (const std::string& name : ArmTrackerVariantNames()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

std::optional<ArmTrackerParams> ArmTrackerVariant(std::string_view name) {
  ArmTrackerParams p;
  if (name == "paper") {
    EulerKfParams kf;
    kf.heading = HeadingMode::kPaper;
    p.upper = p.fore = kf;
    p.constraint = ConstraintMode::kReject;
  } else if (name == "tilt_compensated") {
    EulerKfParams kf;
    kf.heading = HeadingMode::kTiltCompensated;
    p.upper = p.fore = kf;
    p.constraint = ConstraintMode::kNone;
  } else if (name == "armsim") {
    QuatFilterParams q;
    q.acc_lp_tau_s = kArmsimAccLpTau_s;
    p.upper = p.fore = q;
    p.constraint = ConstraintMode::kProject;
    p.smoothing_s = kArmsimSmoothing_s;
  } else {
    return std::nullopt;
  }
  return p;
}

std::vector<NamedTracker> Ablations(const ArmTrackerParams& base) {
  std::vector<NamedTracker> out;
  const bool quat = base.UsesQuatFilters();
  for (ConstraintMode mode : {ConstraintMode::kNone, ConstraintMode::kReject,
                              ConstraintMode::kProject, ConstraintMode::kPseudoMeasurement}) {
    if (mode == base.constraint) continue;
    if (mode == ConstraintMode::kPseudoMeasurement && !quat) continue;
    ArmTrackerParams p = base;
    p.constraint = mode;
    out.push_back({std::string("constraints: ") + ToString(mode), p});
  }
  if (quat) {
    ArmTrackerParams p = base;
    for (SegmentFilterParams* s : {&p.upper, &p.fore})
      std::get<QuatFilterParams>(*s).estimate_gyro_bias = false;
    out.push_back({"no gyro-bias estimation", p});
  }
  if (base.alignment != AlignmentMode::kNone) {
    ArmTrackerParams p = base;
    p.alignment = AlignmentMode::kNone;
    out.push_back({"no alignment", p});
  }
  if (base.warm_start_s > 0.0) {
    ArmTrackerParams p = base;
    p.warm_start_s = 0.0;
    out.push_back({"no warm start", p});
  }
  if (base.smoothing_s > 0.0) {
    ArmTrackerParams p = base;
    p.smoothing_s = 0.0;
    out.push_back({"no smoothing", p});
  }
  return out;
}

}  // namespace armsim::tracker
