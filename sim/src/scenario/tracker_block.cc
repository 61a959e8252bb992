#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <variant>

#include "scenario/blocks.h"
#include "sim/external/external_tracker.h"
#include "sim/io/one_line.h"
#include "tracker/variants.h"

namespace armsim::sim::scenario_blocks {
namespace fs = std::filesystem;

namespace {

// Reads [low, high] in degrees into radians.
void GetRangeDeg(MapReader& r, const char* key, double& lo_rad, double& hi_rad) {
  if (!r.Has(key)) return;
  const YAML::Node n = r.At(key);
  if (!n.IsSequence() || n.size() != 2)
    r.ctx().Fail(n, r.Key(key), "expected [low, high] in degrees");
  lo_rad = r.Number(n[0], r.Key(key) + "[0]") * kRadPerDeg;
  hi_rad = r.Number(n[1], r.Key(key) + "[1]") * kRadPerDeg;
}

void GetDeg(MapReader& r, const char* key, double& out_rad) {
  if (!r.Has(key)) return;
  double deg = 0.0;
  r.Get(key, deg);
  out_rad = deg * kRadPerDeg;
}

// `tracker.quat:` — QuatFilterParams, the same for both IMUs (angles in degrees in files).
void ReadQuatFilter(MapReader& r, tracker::QuatFilterParams& q) {
  r.Get("gravity_mps2", q.gravity_mps2);
  if (r.Has("gyro_samples")) {
    std::string samples;
    r.Get("gyro_samples", samples);
    r.Check(tracker::GyroSamplesFromString(samples, q.gyro_samples), "gyro_samples",
            "unknown gyro_samples " + Quoted(samples) + " (known: instantaneous, interval_mean)");
  }
  r.Get("gyro_noise_radps", q.gyro_noise_radps);
  r.Get("gyro_bias_walk_radps2", q.gyro_bias_walk_radps2);
  r.Get("gyro_bias_init_radps", q.gyro_bias_init_radps);
  r.Get("estimate_gyro_bias", q.estimate_gyro_bias);
  r.Get("acc_noise_mps2", q.acc_noise_mps2);
  r.Get("acc_gate_mps2", q.acc_gate_mps2);
  r.Get("heading_noise_rad", q.heading_noise_rad);
  r.Get("use_mag", q.use_mag);
  r.Get("estimate_mag_delay", q.estimate_mag_delay);
  r.Get("mag_delay_s", q.mag_delay_s);
  r.Get("mag_norm_tol", q.mag_norm_tol);
  GetDeg(r, "mag_dip_tol_deg", q.mag_dip_tol_rad);
  r.Get("rest_gyro_radps", q.rest_gyro_radps);
  r.Get("rest_acc_mps2", q.rest_acc_mps2);
  r.Get("rest_mag_uT", q.rest_mag_uT);
  r.Get("rest_bias_noise_radps", q.rest_bias_noise_radps);
  r.Get("gyro_scale_noise", q.gyro_scale_noise);
  r.Get("acc_lp_tau_s", q.acc_lp_tau_s);
  r.Get("mag_ref_tau_s", q.mag_ref_tau_s);
  r.Get("mag_new_ref_s", q.mag_new_ref_s);
  r.Get("mag_ref_settle_s", q.mag_ref_settle_s);
  r.Get("estimate_hard_iron", q.estimate_hard_iron);
  r.Get("hard_iron_memory", q.hard_iron_memory);
  r.Get("hard_iron_step_rad", q.hard_iron_step_rad);
  r.Get("hard_iron_min_spread", q.hard_iron_min_spread);
  r.Get("hard_iron_max_rms_uT", q.hard_iron_max_rms_uT);
  r.Get("rest_lp_tau_s", q.rest_lp_tau_s);
  r.Get("rest_min_s", q.rest_min_s);
  r.Get("max_gap_s", q.max_gap_s);
  ValidateAt(r, [&] { q.Validate(); }, {{"mag_dip_tol_rad", "mag_dip_tol_deg", kDegPerRad, "°"}});
}

// `tracker.constraints:` — the elbow constraints (tracker/elbow_constraints.h), degrees in files.
void ReadConstraints(MapReader& r, TrackerConfig& t) {
  if (r.Has("mode")) {
    std::string mode;
    r.Get("mode", mode);
    r.Check(tracker::ConstraintModeFromString(mode, t.params.constraint), "mode",
            "unknown mode " + Quoted(mode) + " (known: none, reject, project, pseudo_measurement)");
  }
  tracker::ElbowRanges& g = t.params.ranges;
  GetRangeDeg(r, "flexion_deg", g.flexion_min_rad, g.flexion_max_rad);
  GetRangeDeg(r, "pronation_deg", g.pronation_min_rad, g.pronation_max_rad);
  GetDeg(r, "carrying_deg", g.carrying_nominal_rad);
  GetDeg(r, "carrying_tol_deg", g.carrying_tol_rad);
  GetDeg(r, "noise_deg", t.params.pseudo.noise_rad);
  r.Get("clamp_ranges", t.params.pseudo.clamp_ranges);
  auto check_range = [&](const char* key, double lo, double hi) {
    r.Check(lo < hi, key, "low must be below high");
  };
  check_range("flexion_deg", g.flexion_min_rad, g.flexion_max_rad);
  check_range("pronation_deg", g.pronation_min_rad, g.pronation_max_rad);
  ValidateAt(r, [&] { g.Validate(); },
             {{"flexion_min_rad", "flexion_deg", kDegPerRad, "°"},
              {"flexion_max_rad", "flexion_deg", kDegPerRad, "°"},
              {"pronation_min_rad", "pronation_deg", kDegPerRad, "°"},
              {"pronation_max_rad", "pronation_deg", kDegPerRad, "°"},
              {"carrying_nominal_rad", "carrying_deg", kDegPerRad, "°"},
              {"carrying_tol_rad", "carrying_tol_deg", kDegPerRad, "°"}});
  r.Check(t.params.pseudo.noise_rad > 0.0, "noise_deg", "must be > 0");
}

// `tracker.external:` — a program of its own (sim/external/external_tracker.h). Beside it the
// tracker block takes only the keys that are not a built-in filter's: the segment lengths the
// program is given and `calibrate`.
void ReadExternal(MapReader& outer, TrackerConfig& t) {
  MapReader r(outer.ctx(), outer.Node("external"), outer.Key("external"), "command");
  ExternalTrackerSpec& e = t.external.emplace();
  const YAML::Node cmd = r.Node("command");
  if (!cmd) r.Check(false, "command", "required: [PROGRAM, ARG...]");
  if (!cmd.IsSequence() || cmd.size() == 0)
    r.ctx().Fail(cmd, r.Key("command"), "expected a non-empty list [PROGRAM, ARG...]");
  for (std::size_t i = 0; i < cmd.size(); ++i) {
    const std::string key = r.Key("command") + "[" + std::to_string(i) + "]";
    if (!cmd[i].IsScalar()) r.ctx().Fail(cmd[i], key, "expected a string");
    e.command.push_back(cmd[i].Scalar());
    if (e.command.back().find('\0') != std::string::npos || (i == 0 && e.command[0].empty()))
      r.ctx().Fail(cmd[i], key, i == 0 ? "the program is empty" : "holds a NUL byte");
  }
  r.Get("timeout_s", e.timeout_s);
  r.Check(e.timeout_s > 0.0 && e.timeout_s <= 86400.0, "timeout_s", "must be in (0, 86400] s");
  r.Get("name", e.name);
  r.Check(e.name.size() <= 80, "name", "at most 80 bytes");
  e.scenario_dir = AbsoluteFolder(r.ctx().dir());
  r.Finish();
  t.variant = "external";
  outer.Get("upper_length_m", t.params.geometry.upper_length_m);
  outer.Get("fore_length_m", t.params.geometry.fore_length_m);
  outer.Get("calibrate", t.calibrate);
  ValidateAt(outer, [&] { t.params.geometry.Validate(); }, {});
}

}  // namespace

void ReadTracker(MapReader& r, TrackerConfig& t) {
  if (r.Has("external")) {
    r.Check(!r.Has("variant"), "variant", "not with external: (the program is the tracker)");
    ReadExternal(r, t);
    return;
  }
  r.Get("variant", t.variant);
  const std::optional<tracker::ArmTrackerParams> preset = tracker::ArmTrackerVariant(t.variant);
  r.Check(preset.has_value(), "variant",
          "unknown variant " + Quoted(t.variant) + " (known: " + tracker::ArmTrackerVariantList() +
              ")");
  t.params = *preset;
  // the keys below tune either filter; `filter:` (default: the variant's) picks the one that runs
  tracker::FilterKind kind = tracker::KindOf(t.params.upper);
  const auto* preset_kf = std::get_if<tracker::EulerKfParams>(&t.params.upper);
  const auto* preset_q = std::get_if<tracker::QuatFilterParams>(&t.params.upper);
  tracker::EulerKfParams kf = preset_kf != nullptr ? *preset_kf : tracker::EulerKfParams{};
  tracker::QuatFilterParams q = preset_q != nullptr ? *preset_q : tracker::QuatFilterParams{};
  if (r.Has("filter")) {
    std::string f;
    r.Get("filter", f);
    r.Check(tracker::FilterKindFromString(f, kind), "filter",
            "unknown filter " + Quoted(f) + " (known: euler, quat)");
  }
  if (r.Has("heading")) {
    std::string h;
    r.Get("heading", h);
    if (h == "paper")
      kf.heading = tracker::HeadingMode::kPaper;
    else if (h == "tilt_compensated")
      kf.heading = tracker::HeadingMode::kTiltCompensated;
    else
      r.Check(false, "heading",
              "unknown heading " + Quoted(h) + " (known: paper, tilt_compensated)");
  }
  std::string integration = "trapezoidal";
  r.Get("integration", integration);
  r.Get("gyro_noise_radps", kf.gyro_noise_radps);
  r.Get("tilt_noise_rad", kf.tilt_noise_rad);
  r.Get("heading_noise_rad", kf.heading_noise_rad);
  r.Get("acc_gate_mps2", kf.acc_gate_mps2);
  GetDeg(r, "gimbal_guard_deg", kf.gimbal_guard_rad);  // degrees in files
  r.Get("max_gap_s", kf.max_gap_s);
  r.Get("gravity_mps2", kf.gravity_mps2);
  r.Get("upper_length_m", t.params.geometry.upper_length_m);
  r.Get("fore_length_m", t.params.geometry.fore_length_m);
  r.Get("calibrate", t.calibrate);
  if (integration == "first_order")
    kf.integration = tracker::GyroIntegration::kFirstOrder;
  else if (integration == "trapezoidal")
    kf.integration = tracker::GyroIntegration::kTrapezoidal;
  else
    r.Check(false, "integration",
            "unknown integration " + Quoted(integration) + " (known: first_order, trapezoidal)");
  ValidateAt(r,
             [&] {
               kf.Validate();
               t.params.geometry.Validate();
             },
             {{"gimbal_guard_rad", "gimbal_guard_deg", kDegPerRad, "°"}});
  if (r.Has("quat")) {
    MapReader qr(r.ctx(), r.Node("quat"), r.Key("quat"));
    ReadQuatFilter(qr, q);
  }
  // the same filter, with the same parameters, on both IMUs
  if (kind == tracker::FilterKind::kQuatFilter)
    t.params.upper = t.params.fore = q;
  else
    t.params.upper = t.params.fore = kf;
  if (r.Has("constraints")) {
    MapReader c(r.ctx(), r.Node("constraints"), r.Key("constraints"), "mode");
    ReadConstraints(c, t);
  }
  r.Get("warm_start_s", t.params.warm_start_s);
  r.Get("smoothing_s", t.params.smoothing_s);
  if (r.Has("alignment")) {
    std::string a;
    r.Get("alignment", a);
    r.Check(tracker::AlignmentModeFromString(a, t.params.alignment), "alignment",
            "unknown alignment " + Quoted(a) + " (known: none, posture)");
  }
  ValidateAt(r, [&] { t.params.Validate(); }, {{"constraint", "constraints"}});
}

}  // namespace armsim::sim::scenario_blocks
