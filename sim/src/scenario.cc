#include "sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/arm_model.h"
#include "sim/scoring.h"
#include "yaml_reader.h"

#ifndef ARMSIM_SOURCE_DIR
#define ARMSIM_SOURCE_DIR ""
#endif
#ifndef ARMSIM_INSTALL_DATADIR
#define ARMSIM_INSTALL_DATADIR ""
#endif

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

using yaml_reader::Context;
using yaml_reader::Join;
using yaml_reader::Exists;
using yaml_reader::IsDirectory;
using yaml_reader::IsFile;
using yaml_reader::MapReader;

/// Runs a `…Params::Validate()`-style check and turns its std::invalid_argument — whose message
/// starts with the field name, which is the scenario key — into a ScenarioError at that key.
template <class Fn>
void ValidateAt(MapReader& r, Fn&& validate, const char* renamed_from = nullptr,
                const char* renamed_to = nullptr) {
  try {
    validate();
  } catch (const std::invalid_argument& ex) {
    std::string msg = ex.what();
    // "StaticDetectorParams.window_s must …": the part after "Params." is the key
    if (const auto dot = msg.find("Params."); dot != std::string::npos && dot < msg.find(' '))
      msg = msg.substr(dot + 7);
    std::string field = msg.substr(0, msg.find(' '));
    if (renamed_from != nullptr && field == renamed_from) field = renamed_to;
    r.Check(false, field.c_str(), msg.substr(msg.find(' ') + 1));
  }
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void ReadKeyframes(MapReader& r, KeyframesMotionSpec& spec) {
  if (!r.Has("keyframes")) r.Check(false, "keyframes", "required for kind keyframes");
  const YAML::Node list = r.Node("keyframes");
  if (!list.IsSequence() || list.size() == 0)
    r.ctx().Fail(list, r.Key("keyframes"), "expected a non-empty list of keyframes");
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader k(r.ctx(), list[i], r.Key("keyframes") + "[" + std::to_string(i) + "]");
    KeyframeSpec kf;
    k.Get("joints_deg", kf.joints_deg);
    k.Get("move_s", kf.move_s);
    k.Get("hold_s", kf.hold_s);
    k.Check(kf.move_s > 0.0 || i == 0, "move_s", "must be > 0 (got " + Num(kf.move_s) + ")");
    k.Check(kf.hold_s >= 0.0, "hold_s", "must be ≥ 0 (got " + Num(kf.hold_s) + ")");
    spec.keyframes.push_back(kf);
  }
}

void ReadElbowCycles(MapReader& r, ElbowCyclesMotionSpec& s) {
  r.Get("posture_deg", s.posture_deg);
  r.Get("flexion_min_deg", s.flexion_min_deg);
  r.Get("flexion_max_deg", s.flexion_max_deg);
  r.Get("count", s.count);
  r.Get("period_s", s.period_s);
  r.Get("hold_start_s", s.hold_start_s);
  r.Get("hold_end_s", s.hold_end_s);
  r.Check(s.posture_deg.count("elbow_flexion") == 0, "posture_deg",
          "elbow_flexion is set by flexion_min_deg/flexion_max_deg, not the posture");
  r.Check(s.flexion_max_deg > s.flexion_min_deg, "flexion_max_deg", "must exceed flexion_min_deg");
  // the upper ends keep the motion's length finite and its time stamps exact (a period of
  // 1e300 s used to surface as "waypoint times must increase")
  r.Check(s.count >= 1 && s.count <= 100000, "count", "must be in [1, 100000]");
  r.Check(s.period_s > 0.0 && s.period_s <= 3600.0, "period_s", "must be in (0, 3600] s");
  r.Check(s.hold_start_s >= 0.0 && s.hold_start_s <= 3600.0, "hold_start_s",
          "must be in [0, 3600] s");
  r.Check(s.hold_end_s >= 0.0 && s.hold_end_s <= 3600.0, "hold_end_s", "must be in [0, 3600] s");
}

void ReadWristPath(MapReader& r, WristPathMotionSpec& s) {
  r.Get("path", s.path);
  r.Get("side_m", s.side_m);
  r.Get("center_m", s.center_m);
  r.Get("corner_radius_m", s.corner_radius_m);
  r.Get("clockwise", s.clockwise);
  r.Get("lap_time_s", s.lap_time_s);
  r.Get("laps", s.laps);
  r.Get("ramp_s", s.ramp_s);
  r.Get("hold_start_s", s.hold_start_s);
  r.Get("hold_end_s", s.hold_end_s);
  r.Get("swivel_deg", s.swivel_deg);
  r.Get("pronation_deg", s.pronation_deg);
  r.Get("carrying_deg", s.carrying_deg);
  r.Get("ik_rate_hz", s.ik_rate_hz);
  r.Check(s.path == "square", "path", "unknown path '" + s.path + "' (known: square)");
  r.Check(s.side_m > 0.0 && s.side_m <= 1.0, "side_m", "must be in (0, 1] m");
  r.Check(s.corner_radius_m >= 0.0 && s.corner_radius_m < 0.5 * s.side_m, "corner_radius_m",
          "must be in [0, side_m/2)");
  r.Check(s.lap_time_s > 0.0, "lap_time_s", "must be > 0");
  r.Check(s.laps >= 1, "laps", "must be ≥ 1");
  r.Check(s.ramp_s >= 0.0 && s.ramp_s <= s.laps * s.lap_time_s, "ramp_s",
          "must be in [0, laps·lap_time_s]");
  r.Check(s.hold_start_s >= 0.0, "hold_start_s", "must be ≥ 0");
  r.Check(s.hold_end_s >= 0.0, "hold_end_s", "must be ≥ 0");
  r.Check(std::abs(s.swivel_deg) <= 90.0, "swivel_deg", "must be within ±90°");
  r.Check(s.ik_rate_hz >= 10.0 && s.ik_rate_hz <= 10000.0, "ik_rate_hz",
          "must be in [10, 10000] Hz");
}

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

enum class TriadKind { kAccelerometer, kGyroscope, kMagnetometer };
const char* KindName(TriadKind k) {
  switch (k) {
    case TriadKind::kAccelerometer: return "accelerometer";
    case TriadKind::kGyroscope: return "gyroscope";
    default: return "magnetometer";
  }
}

/// A per-axis value: a list of 3 numbers, or one number for all three axes.
void GetAxes(MapReader& r, const char* key, Eigen::Vector3d& out) {
  if (!r.Has(key)) return;
  const YAML::Node n = r.At(key);
  if (n.IsScalar()) {
    out.setConstant(r.Number(n, r.Key(key)));
    return;
  }
  r.Get(key, out);
}

void GetMatrix(MapReader& r, const char* key, Eigen::Matrix3d& out) {
  if (!r.Has(key)) return;
  const YAML::Node n = r.At(key);
  if (!n.IsSequence() || n.size() != 3) r.ctx().Fail(n, r.Key(key), "expected 3 rows of 3 numbers");
  for (int i = 0; i < 3; ++i) {
    if (!n[i].IsSequence() || n[i].size() != 3) r.ctx().Fail(n[i], r.Key(key), "expected 3 rows of 3 numbers");
    for (int j = 0; j < 3; ++j) out(i, j) = r.Number(n[i][j], r.Key(key) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
  }
}

void ReadTriadKeys(MapReader& r, TriadErrors& e, TriadKind kind);

/// Loads presets/<name>.yaml into e (a preset is a triad block plus `kind:`).
void LoadPreset(const Context& ctx, const YAML::Node& at, const std::string& key, const std::string& name,
                TriadKind kind, TriadErrors& e) {
  if (name == "ideal") {
    e = TriadErrors{};
    return;
  }
  const fs::path file = fs::path(PresetDir()) / (name + ".yaml");
  if (name.find('/') != std::string::npos || !IsFile(file)) {
    std::vector<std::string> names;
    if (IsDirectory(PresetDir()))
      for (const auto& f : fs::directory_iterator(PresetDir()))
        if (f.path().extension() == ".yaml") names.push_back(f.path().stem().string());
    std::sort(names.begin(), names.end());
    std::string known = "ideal";
    for (const auto& n : names) known += ", " + n;
    ctx.Fail(at, key, "unknown preset '" + name + "' (known: " + known + ")");
  }
  const Context pctx(file.string());
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& ex) {
    throw ScenarioError(file.string() + ": " + ex.what());
  }
  MapReader pr(pctx, root, "");
  std::string pkind;
  pr.Get("kind", pkind);
  if (pkind != KindName(kind))
    ctx.Fail(at, key, "preset '" + name + "' is a " + (pkind.empty() ? "part of no kind" : pkind) + ", not a " + KindName(kind));
  e = TriadErrors{};
  ReadTriadKeys(pr, e, kind);
}

void ReadTriadKeys(MapReader& r, TriadErrors& e, TriadKind kind) {
  GetAxes(r, "scale", e.scale);
  if (r.Has("misalignment_deg")) {
    const YAML::Node n = r.At("misalignment_deg");
    if (!n.IsSequence() || n.size() != 6)
      r.ctx().Fail(n, r.Key("misalignment_deg"), "expected 6 angles [t_xy, t_xz, t_yx, t_yz, t_zx, t_zy]");
    for (int i = 0; i < 6; ++i) e.misalignment_rad[i] = r.Number(n[i], r.Key("misalignment_deg")) * kRadPerDeg;
  }
  if (r.Has("K")) {
    Eigen::Matrix3d K;
    GetMatrix(r, "K", K);
    e.K = K;
  }
  GetAxes(r, "bias", e.bias);
  GetAxes(r, "noise_density", e.noise_density);
  GetAxes(r, "bias_instability", e.bias_instability);
  r.Get("bias_correlation_time_s", e.bias_correlation_time_s);
  r.Get("bias_decades", e.bias_decades);
  GetAxes(r, "random_walk", e.random_walk);
  r.Get("resolution", e.resolution);
  r.Get("range", e.range);
  if (r.Has("overflow_value")) {
    r.Get("overflow_value", e.overflow_value);
    e.overflow_value_set = true;
  }
  r.Get("bandwidth_hz", e.bandwidth_hz);
  r.Get("bandwidth_odr_ratio", e.bandwidth_odr_ratio);
  GetAxes(r, "bias_tolerance", e.bias_tolerance);
  GetAxes(r, "scale_tolerance", e.scale_tolerance);
  if (r.Has("misalignment_tolerance_deg")) {
    r.Get("misalignment_tolerance_deg", e.misalignment_tolerance_rad);
    e.misalignment_tolerance_rad *= kRadPerDeg;
  }
  if (kind == TriadKind::kGyroscope) GetMatrix(r, "g_sensitivity", e.g_sensitivity);
  if (kind == TriadKind::kMagnetometer) {
    GetAxes(r, "hard_iron", e.hard_iron);
    GetMatrix(r, "soft_iron", e.soft_iron);
    if (r.Has("disturbances")) {
      const YAML::Node list = r.At("disturbances");
      if (!list.IsSequence()) r.ctx().Fail(list, r.Key("disturbances"), "expected a list of {start_s, end_s, ramp_s, field}");
      for (std::size_t i = 0; i < list.size(); ++i) {
        MapReader d(r.ctx(), list[i], r.Key("disturbances") + "[" + std::to_string(i) + "]");
        TriadErrors::Disturbance dist;
        d.Get("start_s", dist.start_s);
        d.Get("end_s", dist.end_s);
        d.Get("ramp_s", dist.ramp_s);
        d.Get("field", dist.field);
        e.disturbances.push_back(dist);
      }
    }
  }
  ValidateAt(r, [&] { e.Validate(); });
}

/// `accel: adxl345` or `accel: {preset: adxl345, bias: [...], ...}`.
void ReadTriad(MapReader& parent, const char* key, TriadKind kind, TriadErrors& e, std::string& preset) {
  if (!parent.Has(key)) return;
  const YAML::Node n = parent.At(key);
  const Context& ctx = parent.ctx();
  if (n.IsScalar()) {
    preset = n.Scalar();
    LoadPreset(ctx, n, parent.Key(key), preset, kind, e);
    return;
  }
  MapReader r(ctx, n, parent.Key(key));
  preset = "ideal";
  if (r.Has("preset")) {
    r.Get("preset", preset);
    LoadPreset(ctx, r.At("preset"), r.Key("preset"), preset, kind, e);
  }
  ReadTriadKeys(r, e, kind);
  const std::size_t own_keys = n.size() - (r.Has("preset") ? 1 : 0);
  if (own_keys > 0) preset += "*";  // a preset (or ideal) with scenario values on top
}

/// `bench_calibration: true | false` or a mapping of BenchCalibrationConfig's keys (enables it).
void ReadBenchCalibration(MapReader& r, BenchCalibrationConfig& b) {
  const YAML::Node n = r.Node("bench_calibration");
  if (n.IsScalar()) {
    r.Get("bench_calibration", b.enabled);
  } else {
    MapReader m(r.ctx(), n, r.Key("bench_calibration"));
    b.enabled = true;
    m.Get("accel", b.accel);
    m.Get("mag", b.mag);
    m.Get("gyro", b.gyro);
    m.Get("align_mag", b.align_mag);
    m.Get("gyro_misalignment", b.gyro_misalignment);
    m.Get("poses", b.poses);
    m.Get("hold_s", b.hold_s);
    m.Get("move_s", b.move_s);
    m.Get("rate_hz", b.rate_hz);
    m.Get("solver", b.solver);
    ValidateAt(m, [&] { b.Validate(); });
  }
}

void ReadImu(MapReader& r, ImuConfig& imu) {
  r.Get("rate_hz", imu.rate_hz);
  if (r.Has("position_m")) {
    double p = 0.0;
    r.Get("position_m", p);
    imu.position_m = p;
    r.Check(p > 0.0 && p <= 0.30, "position_m", "must be in (0, 0.30] m along the segment");
  }
  if (r.Has("mounting_deg")) {
    r.Get("mounting_deg", imu.mounting_rad);
    r.Check((imu.mounting_rad.array().abs() <= 180.0).all(), "mounting_deg", "must be within ±180°");
    imu.mounting_rad *= kRadPerDeg;
  }
  if (r.Has("mounting_random_deg")) {
    double deg = 0.0;
    r.Get("mounting_random_deg", deg);
    r.Check(deg >= 0.0 && deg <= 90.0, "mounting_random_deg", "must be in [0, 90]° (got " + Num(deg) + ")");
    imu.mounting_random_rad = deg * kRadPerDeg;
  }
  r.Check(imu.rate_hz > 0.0 && imu.rate_hz <= 1000.0, "rate_hz", "must be in (0, 1000] Hz");
  ReadTriad(r, "accel", TriadKind::kAccelerometer, imu.errors.acc, imu.accel_preset);
  ReadTriad(r, "gyro", TriadKind::kGyroscope, imu.errors.gyr, imu.gyro_preset);
  ReadTriad(r, "mag", TriadKind::kMagnetometer, imu.errors.mag, imu.mag_preset);
  if (r.Has("calibration_file")) {
    r.Get("calibration_file", imu.calibration_file);
    const fs::path cp(imu.calibration_file);
    const std::string path =
        cp.is_absolute() ? cp.string() : (fs::path(r.ctx().file()).parent_path() / cp).lexically_normal().string();
    std::ifstream in(path);
    if (!in) r.Check(false, "calibration_file", "cannot open " + path);
    try {
      // "PATH: not a calibration (need K [3][3] and b_g [3]): what" (sim/calibration_run.h)
      imu.accel_calibration = LoadAccelCalibrationJson(path);
      imu.calibration_file = path;
    } catch (const std::exception& e) {
      r.Check(false, "calibration_file", e.what());
    }
  }
  if (r.Has("bench_calibration")) {
    ReadBenchCalibration(r, imu.bench_calibration);
    r.Check(!(imu.bench_calibration.enabled && imu.bench_calibration.accel && imu.accel_calibration),
            "bench_calibration",
            "corrects the accelerometer, and calibration_file already does: it would be corrected "
            "twice (set bench_calibration: {accel: false} to leave the accelerometer to the file)");
  }
  if (r.Has("soft_tissue")) {
    const YAML::Node n = r.At("soft_tissue");
    SoftTissueParams& st = imu.soft_tissue;
    auto preset = [&](const YAML::Node& at, const std::string& key, const std::string& name) {
      if (!SoftTissuePreset(name, st))
        r.ctx().Fail(at, key, "unknown soft-tissue preset '" + name + "' (known: none, upper_arm, forearm)");
      imu.soft_tissue_preset = name;
    };
    if (n.IsScalar()) {
      preset(n, r.Key("soft_tissue"), n.Scalar());
    } else {
      MapReader t(r.ctx(), n, r.Key("soft_tissue"));
      if (t.Has("preset")) {
        std::string name;
        t.Get("preset", name);
        preset(t.At("preset"), t.Key("preset"), name);
      }
      t.Get("frequency_hz", st.frequency_hz);
      t.Get("damping_ratio", st.damping_ratio);
      t.Get("gain", st.gain);
      double v = st.rocking_rad_per_m * 1e-3 / kRadPerDeg;  // °/mm in the file
      t.Get("rocking_deg_per_mm", v);
      st.rocking_rad_per_m = v * kRadPerDeg * 1e3;
      v = st.slide_m_per_rad * 1e3 * kRadPerDeg;  // mm/° in the file
      t.Get("slide_mm_per_deg", v);
      st.slide_m_per_rad = v * 1e-3 / kRadPerDeg;
      v = st.twist_rad_per_rad;  // °/° = rad/rad
      t.Get("twist_deg_per_deg", v);
      st.twist_rad_per_rad = v;
      // the band-limited random motion: degrees and millimetres in the file, per axis
      if (t.Has("random_rot_rms_deg")) {
        Eigen::Vector3d deg = Eigen::Vector3d::Zero();
        t.Get("random_rot_rms_deg", deg);
        st.random_rot_rms_rad = deg * kRadPerDeg;
      }
      if (t.Has("random_disp_rms_mm") && t.Has("random_disp_rms_3d_mm"))
        t.Check(false, "random_disp_rms_3d_mm",
                "give random_disp_rms_mm (per axis) or random_disp_rms_3d_mm (3-D total), not both");
      if (t.Has("random_disp_rms_mm")) {
        Eigen::Vector3d mm = Eigen::Vector3d::Zero();
        t.Get("random_disp_rms_mm", mm);
        st.random_disp_rms_m = mm * 1e-3;
      }
      if (t.Has("random_disp_rms_3d_mm")) {  // a total √(E|d|²), shared equally by x, y, z
        double mm = 0.0;
        t.Get("random_disp_rms_3d_mm", mm);
        t.Check(mm >= 0.0 && mm <= 50.0, "random_disp_rms_3d_mm",
                "must be in [0, 50] mm (got " + Num(mm) + ")");
        st.random_disp_rms_m.setConstant(mm * 1e-3 / std::sqrt(3.0));
      }
      if (t.Has("random_band_hz")) {
        const YAML::Node b = t.At("random_band_hz");
        if (!b.IsSequence() || b.size() != 2)
          r.ctx().Fail(b, t.Key("random_band_hz"), "expected [low, high] in Hz");
        st.random_band_hz = {t.Number(b[0], t.Key("random_band_hz") + "[0]"),
                             t.Number(b[1], t.Key("random_band_hz") + "[1]")};
      }
      t.Get("random_components", st.random_components);
      if (n.size() > (t.Has("preset") ? 1u : 0u)) imu.soft_tissue_preset += "*";
      ValidateAt(t, [&] { st.Validate(); });
    }
  }
  if (r.Has("timing")) {
    MapReader t(r.ctx(), r.At("timing"), r.Key("timing"));
    TimingErrors& tm = imu.errors.timing;
    t.Get("clock_offset_s", tm.clock_offset_s);
    t.Get("clock_drift_ppm", tm.clock_drift_ppm);
    t.Get("jitter_s", tm.jitter_s);
    t.Get("drop_probability", tm.drop_probability);
    ValidateAt(t, [&] { tm.Validate(); });
  }
}

// Reads [low, high] in degrees into radians.
void GetRangeDeg(MapReader& r, const char* key, double& lo_rad, double& hi_rad) {
  if (!r.Has(key)) return;
  const YAML::Node n = r.At(key);
  if (!n.IsSequence() || n.size() != 2) r.ctx().Fail(n, r.Key(key), "expected [low, high] in degrees");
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
  r.Get("gyro_noise_radps", q.gyro_noise_radps);
  r.Get("gyro_bias_walk_radps2", q.gyro_bias_walk_radps2);
  r.Get("gyro_bias_init_radps", q.gyro_bias_init_radps);
  r.Get("estimate_gyro_bias", q.estimate_gyro_bias);
  r.Get("acc_noise_mps2", q.acc_noise_mps2);
  r.Get("acc_gate_mps2", q.acc_gate_mps2);
  r.Get("heading_noise_rad", q.heading_noise_rad);
  r.Get("use_mag", q.use_mag);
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
  ValidateAt(r, [&] { q.Validate(); }, "mag_dip_tol_rad", "mag_dip_tol_deg");
}

// `tracker.constraints:` — the elbow constraints (tracker/elbow_constraints.h), degrees in files.
void ReadConstraints(MapReader& r, TrackerConfig& t) {
  if (r.Has("mode")) {
    std::string mode;
    r.Get("mode", mode);
    r.Check(tracker::ConstraintModeFromString(mode, t.params.constraint), "mode",
            "unknown mode '" + mode + "' (known: none, reject, project, pseudo_measurement)");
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
  ValidateAt(r, [&] { g.Validate(); }, "carrying_tol_rad", "carrying_tol_deg");
  r.Check(t.params.pseudo.noise_rad > 0.0, "noise_deg", "must be > 0");
}

}  // namespace

// The armsim variant's own choices (docs/tracker.md, "The armsim variant"). A segment's
// accelerations come and go within a fraction of a second, so its low-pass is short (BROAD's
// hand-held single IMU keeps QuatFilterParams' 1 s); the wobble of skin-mounted sensors
// (0.5–5 Hz) is smoothed with σ = 0.15 s, which costs an arm without soft tissue ≤ 0.012 cm at
// the wrist (long_reaching). No warm start: it buys ≤ 0.05 cm on skin and can cost more where a
// slow turn passes for rest (tracker.md).
constexpr double kArmsimAccLpTau_s = 0.1;
constexpr double kArmsimSmoothing_s = 0.15;

bool ApplyVariant(const std::string& name, TrackerConfig& t) {
  tracker::ArmTrackerParams& p = t.params;
  if (name == "paper") {
    // the paper as printed: Euler-angle KF, eq. 9 heading, infeasible orientations dropped (§4)
    p.filter = tracker::FilterKind::kEulerKf;
    p.upper.heading = p.fore.heading = tracker::HeadingMode::kPaper;
    p.constraint = tracker::ConstraintMode::kReject;
  } else if (name == "tilt_compensated") {
    p.filter = tracker::FilterKind::kEulerKf;
    p.upper.heading = p.fore.heading = tracker::HeadingMode::kTiltCompensated;
    p.constraint = tracker::ConstraintMode::kNone;
  } else if (name == "armsim") {
    // ours: the quaternion filter with bias estimation, the nearest feasible elbow, and the
    // skin's wobble smoothed out (docs/tracker.md, "The armsim variant": each choice measured
    // against its alternatives on both error sets)
    p.filter = tracker::FilterKind::kQuatFilter;
    p.constraint = tracker::ConstraintMode::kProject;
    p.smoothing_s = kArmsimSmoothing_s;
    p.upper_q.acc_lp_tau_s = p.fore_q.acc_lp_tau_s = kArmsimAccLpTau_s;
  } else {
    return false;
  }
  return true;
}

namespace {

void ReadTracker(MapReader& r, TrackerConfig& t) {
  r.Get("variant", t.variant);
  r.Check(ApplyVariant(t.variant, t), "variant",
          "unknown variant '" + t.variant + "' (known: paper, tilt_compensated, armsim)");
  tracker::EulerKfParams kf = t.params.upper;
  if (r.Has("filter")) {
    std::string f;
    r.Get("filter", f);
    r.Check(tracker::FilterKindFromString(f, t.params.filter), "filter",
            "unknown filter '" + f + "' (known: euler, quat)");
  }
  if (r.Has("heading")) {
    std::string h;
    r.Get("heading", h);
    if (h == "paper")
      kf.heading = tracker::HeadingMode::kPaper;
    else if (h == "tilt_compensated")
      kf.heading = tracker::HeadingMode::kTiltCompensated;
    else
      r.Check(false, "heading", "unknown heading '" + h + "' (known: paper, tilt_compensated)");
  }
  std::string integration = "trapezoidal";
  r.Get("integration", integration);
  r.Get("gyro_noise_radps", kf.gyro_noise_radps);
  r.Get("tilt_noise_rad", kf.tilt_noise_rad);
  r.Get("heading_noise_rad", kf.heading_noise_rad);
  r.Get("acc_gate_mps2", kf.acc_gate_mps2);
  GetDeg(r, "gimbal_guard_deg", kf.gimbal_guard_rad);  // degrees in files (STYLE.md)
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
            "unknown integration '" + integration + "' (known: first_order, trapezoidal)");
  t.params.upper = kf;
  t.params.fore = kf;
  ValidateAt(
      r,
      [&] {
        kf.Validate();
        t.params.geometry.Validate();
      },
      "gimbal_guard_rad", "gimbal_guard_deg");
  if (r.Has("quat")) {
    MapReader q(r.ctx(), r.Node("quat"), r.Key("quat"));
    ReadQuatFilter(q, t.params.upper_q);
    t.params.fore_q = t.params.upper_q;
  }
  if (r.Has("constraints")) {
    MapReader c(r.ctx(), r.Node("constraints"), r.Key("constraints"));
    ReadConstraints(c, t);
  }
  r.Get("warm_start_s", t.params.warm_start_s);
  r.Get("smoothing_s", t.params.smoothing_s);
  if (r.Has("alignment")) {
    std::string a;
    r.Get("alignment", a);
    r.Check(tracker::AlignmentModeFromString(a, t.params.alignment), "alignment",
            "unknown alignment '" + a + "' (known: none, posture)");
  }
  ValidateAt(r, [&] { t.params.Validate(); });
}

void ReadCalibration(MapReader& r, CalibrationConfig& c) {
  c.enabled = true;
  r.Get("solver", c.solver);
  if (r.Has("objective")) {
    std::string o;
    r.Get("objective", o);
    tracker::CalibObjective v{};
    r.Check(tracker::FromString(o, v), "objective", "unknown objective '" + o + "' (known: signed, abs, squared)");
    c.objective = v;
  }
  if (r.Has("parameterisation")) {
    std::string p;
    r.Get("parameterisation", p);
    tracker::CalibParameterisation v{};
    r.Check(tracker::FromString(p, v), "parameterisation",
            "unknown parameterisation '" + p + "' (known: full12, upper9)");
    c.parameterisation = v;
  }
  r.Get("imu", c.imu);
  r.Check(c.imu == "upper" || c.imu == "fore", "imu", "unknown imu '" + c.imu + "' (known: upper, fore)");
  r.Get("folds", c.folds);
  tracker::StaticDetectorParams& d = c.detector;
  r.Get("window_s", d.window_s);
  r.Get("acc_noise_mps2", d.acc_noise_mps2);
  r.Get("threshold_factor", d.threshold_factor);
  r.Get("gyr_noise_radps", d.gyr_noise_radps);
  r.Get("min_interval_s", d.min_interval_s);
  ValidateAt(r, [&] { c.Validate(); });
}

void ReadExpect(const Context& ctx, const YAML::Node& list, std::vector<Expectation>& out) {
  if (!list.IsSequence()) ctx.Fail(list, "expect", "expected a list of {metric, min, max}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "expect[" + std::to_string(i) + "]";
    MapReader r(ctx, list[i], key);
    Expectation e;
    e.where = ctx.Where(list[i], key);
    r.Get("metric", e.metric);
    if (r.Has("min")) {
      double v = 0.0;
      r.Get("min", v);
      e.min = v;
    }
    if (r.Has("max")) {
      double v = 0.0;
      r.Get("max", v);
      e.max = v;
    }
    r.Finish();  // a misspelt "max" should say so, not "needs min or max"
    if (!r.Has("metric")) r.Check(false, "metric", "required");
    r.Check(IsKnownMetric(e.metric), "metric",
            "unknown metric '" + e.metric + "' (see docs/metrics.md)");
    if (!e.min && !e.max) r.Check(false, "max", "an expectation needs min or max");
    out.push_back(e);
  }
}

/// --set a.b.c=value: replaces (or adds) the node at that path.
void ApplyOverride(YAML::Node root, const std::string& text, Context& ctx) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + text + ": expected key.path=value");
  const std::string path = text.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + path + ": bad value: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ScenarioError("--set " + path + ": empty key in path");
    parts.push_back(p);
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap())
      throw ScenarioError("--set " + path + ": '" + parts[i] + "' is not a mapping");
    if (!next) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  ctx.overridden.insert(path);
}

}  // namespace

bool SoftTissuePreset(const std::string& name, SoftTissueParams& out) {
  // Order-of-magnitude estimates of ours, not values taken from one study: marker/sensor motion on
  // the upper arm of several mm to ~1 cm and an underestimated humeral axial rotation (Cutti et al.
  // 2005, Gait & Posture 21:341; review: Leardini et al. 2005, Gait & Posture 21:212), and
  // wobbling-mass frequencies of the order of 10 Hz (Pain & Challis 2001). Less on the forearm,
  // whose sensor sits near the bony wrist.
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  SoftTissueParams p;
  if (name == "none") {
    out = p;
    return true;
  }
  if (name == "upper_arm") {
    p.frequency_hz = 10.0;
    p.damping_ratio = 0.5;
    p.rocking_rad_per_m = 0.5 * kDeg * 1e3;  // 0.5°/mm
    p.slide_m_per_rad = 0.1e-3 / kDeg;        // 0.1 mm/° → 9 mm over 90° of flexion
    p.twist_rad_per_rad = 0.05;               // 4.5° over 90° of flexion
    out = p;
    return true;
  }
  if (name == "forearm") {
    p.frequency_hz = 14.0;
    p.damping_ratio = 0.5;
    p.rocking_rad_per_m = 0.3 * kDeg * 1e3;
    p.slide_m_per_rad = 0.05e-3 / kDeg;
    p.twist_rad_per_rad = 0.03;
    out = p;
    return true;
  }
  return false;
}

std::string ImuConfig::Description() const {
  std::string d = IsIdeal() ? "ideal" : accel_preset + "+" + gyro_preset + "+" + mag_preset;
  if (!errors.timing.IsIdeal()) d += "+timing";
  if (!soft_tissue.IsOff()) d += "+tissue:" + soft_tissue_preset;
  return d;
}

namespace {
/// Shipped data: the source tree this binary was built from, else <exe>/../share/armsim (an
/// installed tree, wherever it was installed), else the configured install prefix.
fs::path DataFile(const fs::path& in_source, const fs::path& installed) {
  const std::string src_dir = ARMSIM_SOURCE_DIR;
  if (!src_dir.empty() && Exists(fs::path(src_dir) / in_source)) return fs::path(src_dir) / in_source;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path rel = exe.parent_path().parent_path() / "share" / "armsim" / installed;
    if (Exists(rel)) return rel;
  }
  return fs::path(ARMSIM_INSTALL_DATADIR) / "armsim" / installed;
}
}  // namespace

std::string PresetDir() {
  if (const char* env = std::getenv("ARMSIM_PRESETS"); env && *env) return env;
  return DataFile("sim/presets", "presets").string();
}

std::string DefaultModelPath() {
  if (const char* env = std::getenv("ARMSIM_MODEL"); env && *env) return env;
  return DataFile("models/arm.xml", "models/arm.xml").string();
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  Context ctx(path);
  YAML::Node root;
  {
    if (IsDirectory(path)) throw ScenarioError(path + ": is a folder, not a scenario file");
    std::ifstream in(path);
    if (!in) throw ScenarioError(path + ": cannot open scenario file");
    std::stringstream buf;
    buf << in.rdbuf();
    if (buf.str().find_first_not_of(" \t\r\n") == std::string::npos)
      throw ScenarioError(path + ": scenario file is empty");
    try {
      root = YAML::Load(buf.str());
    } catch (const YAML::ParserException& e) {
      throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                          std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
    }
  }
  if (!root.IsMap()) ctx.Fail(root, "(top level)", "a scenario is a mapping of keys");
  for (const auto& o : overrides) ApplyOverride(root, o, ctx);

  Scenario sc;
  sc.file = path;
  sc.name = fs::path(path).stem().string();
  MapReader top(ctx, root, "");
  top.Get("name", sc.name);
  top.Get("description", sc.description);
  top.GetSeed("seed", sc.seed);
  sc.model = DefaultModelPath();
  if (top.Has("model")) {
    std::string m;
    top.Get("model", m);
    const fs::path p(m);
    // relative to the scenario file, so a scenario folder can be moved as a whole
    sc.model = p.is_absolute() ? p.string()
                               : (fs::path(path).parent_path() / p).lexically_normal().string();
    if (!IsFile(sc.model))
      ctx.Fail(top.Node("model"), "model", "model file not found: " + sc.model);
  }
  if (top.Has("sim")) {
    MapReader r(ctx, top.Node("sim"), "sim");
    r.Get("internal_rate_hz", sc.internal_rate_hz);
    r.Check(sc.internal_rate_hz >= 1000.0 && sc.internal_rate_hz <= 100000.0, "internal_rate_hz",
            "must be in [1000, 100000] Hz");
  }
  if (top.Has("scoring")) {
    MapReader r(ctx, top.Node("scoring"), "scoring");
    r.Get("warmup_s", sc.warmup_s);
    r.Check(sc.warmup_s >= 0.0, "warmup_s", "must be ≥ 0");
  }
  if (!top.Has("motion"))
    ctx.Fail(root, "motion", "required (kind: keyframes | elbow_cycles | wrist_path)");
  {
    const YAML::Node mn = top.Node("motion");
    sc.motion_where = ctx.Where(mn, "motion");
    MapReader r(ctx, mn, "motion");
    r.Get("kind", sc.motion_kind);
    if (r.Has("calibration_posture") && r.At("calibration_posture").IsMap()) {
      // the posture with its own timing: a mapping means it is played
      CalibrationPostureSpec& p = sc.calibration_posture;
      p.enabled = true;
      MapReader c(ctx, r.At("calibration_posture"), r.Key("calibration_posture"));
      c.Get("hang_s", p.hang_s);
      c.Get("move_s", p.move_s);
      c.Get("reference_s", p.reference_s);
      // the alignment looks for both holds in the first 15 s (tracker::AlignmentParams::search_s)
      // and needs each held ≥ 1 s plus its 0.5 s averaging window
      c.Check(p.hang_s >= 1.5 && p.hang_s <= 5.0, "hang_s", "must be in [1.5, 5] s");
      c.Check(p.move_s >= 0.5 && p.move_s <= 3.0, "move_s", "must be in [0.5, 3] s");
      c.Check(p.reference_s >= 1.5 && p.reference_s <= 5.0, "reference_s", "must be in [1.5, 5] s");
    } else {
      r.Get("calibration_posture", sc.calibration_posture.enabled);
    }
    if (sc.motion_kind == "keyframes") {
      KeyframesMotionSpec s;
      ReadKeyframes(r, s);
      sc.motion = s;
    } else if (sc.motion_kind == "elbow_cycles") {
      ElbowCyclesMotionSpec s;
      ReadElbowCycles(r, s);
      sc.motion = s;
    } else if (sc.motion_kind == "wrist_path") {
      WristPathMotionSpec s;
      ReadWristPath(r, s);
      sc.motion = s;
    } else {
      r.Check(false, "kind",
              "unknown motion kind '" + sc.motion_kind +
                  "' (known: keyframes, elbow_cycles, wrist_path)");
    }
  }
  if (top.Has("imu")) {
    MapReader r(ctx, top.Node("imu"), "imu");
    if (r.Has("upper")) {
      MapReader u(ctx, r.Node("upper"), "imu.upper");
      ReadImu(u, sc.upper);
    }
    if (r.Has("fore")) {
      MapReader f(ctx, r.Node("fore"), "imu.fore");
      ReadImu(f, sc.fore);
    }
  }
  for (const ImuConfig* imu : {&sc.upper, &sc.fore}) {
    const double ratio = sc.internal_rate_hz / imu->rate_hz;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      const std::string key =
          std::string("imu.") + (imu == &sc.upper ? "upper" : "fore") + ".rate_hz";
      const YAML::Node& croot = root;
      ctx.Fail(croot["imu"] ? croot["imu"] : croot, key,
               "must divide sim.internal_rate_hz (" + Num(sc.internal_rate_hz) + ") exactly");
    }
  }
  if (top.Has("arm")) {
    MapReader r(ctx, top.Node("arm"), "arm");
    ArmConfig& a = sc.arm;
    r.Get("laxity_rms_deg", a.laxity_rms_deg);
    if (r.Has("laxity_band_hz")) {
      const YAML::Node n = r.At("laxity_band_hz");
      if (!n.IsSequence() || n.size() != 2) ctx.Fail(n, "arm.laxity_band_hz", "expected [low, high] in Hz");
      a.laxity_band_hz = {r.Number(n[0], "arm.laxity_band_hz"), r.Number(n[1], "arm.laxity_band_hz")};
    }
    r.Get("laxity_components", a.laxity_components);
    r.Check(a.laxity_rms_deg >= 0.0 && a.laxity_rms_deg <= 5.0, "laxity_rms_deg", "must be in [0, 5]°");
    r.Check(a.laxity_band_hz[0] > 0.0 && a.laxity_band_hz[1] >= a.laxity_band_hz[0] && a.laxity_band_hz[1] <= 20.0,
            "laxity_band_hz", "must satisfy 0 < low ≤ high ≤ 20 Hz");
    r.Check(a.laxity_components >= 1 && a.laxity_components <= 100, "laxity_components", "must be in [1, 100]");
  }
  if (top.Has("tracker")) {
    MapReader r(ctx, top.Node("tracker"), "tracker");
    ReadTracker(r, sc.tracker);
    r.Check(!sc.tracker.calibrate || top.Has("calibration"), "calibrate",
            "needs a calibration: block (the fit it applies)");
  }
  if (top.Has("calibration")) {
    MapReader r(ctx, top.Node("calibration"), "calibration");
    ReadCalibration(r, sc.calibration);
  }
  if (sc.tracker.calibrate) {
    const ImuConfig& imu = sc.calibration.imu == "fore" ? sc.fore : sc.upper;
    if (imu.accel_calibration) {
      const YAML::Node& croot = root;
      ctx.Fail(croot["tracker"], "tracker.calibrate",
               "imu." + sc.calibration.imu + " already has a calibration_file: it would be corrected twice");
    }
  }
  if (top.Has("compare")) {
    const YAML::Node list = top.Node("compare");
    if (!list.IsSequence() || list.size() == 0)
      ctx.Fail(list, "compare", "expected a non-empty list of {name, tracker}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "compare[" + std::to_string(i) + "]";
      MapReader r(ctx, list[i], key);
      ComparisonEntry c;
      r.Get("name", c.name);
      if (c.name.empty()) r.Check(false, "name", "required (a label for the comparison table)");
      for (const ComparisonEntry& other : sc.compare)
        r.Check(other.name != c.name, "name", "duplicate name '" + c.name + "'");
      // a complete tracker block of its own: nothing is inherited from `tracker:`
      if (r.Has("tracker")) {
        MapReader t(ctx, r.Node("tracker"), key + ".tracker");
        ReadTracker(t, c.tracker);
        t.Check(!c.tracker.calibrate || top.Has("calibration"), "calibrate",
                "needs a calibration: block (the fit it applies)");
      }
      sc.compare.push_back(c);
    }
  }
  {  // the run's own fit (tracker.calibrate) is to the measured samples: not on top of a bench fit
    const ImuConfig& imu = sc.calibration.imu == "fore" ? sc.fore : sc.upper;
    const bool calibrates = sc.tracker.calibrate ||
                            std::any_of(sc.compare.begin(), sc.compare.end(),
                                        [](const ComparisonEntry& c) { return c.tracker.calibrate; });
    if (calibrates && imu.bench_calibration.enabled && imu.bench_calibration.accel) {
      const YAML::Node& croot = root;
      ctx.Fail(croot["imu"][sc.calibration.imu]["bench_calibration"],
               "imu." + sc.calibration.imu + ".bench_calibration",
               "corrects the accelerometer that tracker.calibrate corrects: it would be corrected "
               "twice (set its accel: false)");
    }
  }
  if (top.Has("expect")) ReadExpect(ctx, top.Node("expect"), sc.expect);
  top.Finish();
  return sc;
}

std::vector<ComparisonEntry> DefaultComparison(const TrackerConfig& base) {
  std::vector<ComparisonEntry> out;
  auto add = [&](std::string name, const TrackerConfig& t) {
    for (const ComparisonEntry& c : out)
      if (c.name == name) return;
    out.push_back({std::move(name), t});
  };
  add("scenario (" + base.variant + ")", base);
  for (const char* v : {"paper", "tilt_compensated", "armsim"}) {
    TrackerConfig t;  // the variant's defaults, with this setup's lengths and calibration
    ApplyVariant(v, t);
    t.variant = v;
    t.params.geometry = base.params.geometry;
    t.calibrate = base.calibrate;
    t.params.alignment = base.params.alignment;
    add(v, t);
  }
  using tracker::ConstraintMode;
  for (ConstraintMode mode : {ConstraintMode::kNone, ConstraintMode::kReject,
                              ConstraintMode::kProject, ConstraintMode::kPseudoMeasurement}) {
    if (mode == base.params.constraint) continue;
    if (mode == ConstraintMode::kPseudoMeasurement &&
        base.params.filter != tracker::FilterKind::kQuatFilter)
      continue;
    TrackerConfig t = base;
    t.params.constraint = mode;
    add(std::string("constraints: ") + tracker::ToString(mode), t);
  }
  if (base.params.filter == tracker::FilterKind::kQuatFilter) {
    TrackerConfig t = base;
    t.params.upper_q.estimate_gyro_bias = t.params.fore_q.estimate_gyro_bias = false;
    add("no gyro-bias estimation", t);
  }
  if (base.params.alignment != tracker::AlignmentMode::kNone) {
    TrackerConfig t = base;
    t.params.alignment = tracker::AlignmentMode::kNone;
    add("no alignment", t);
  }
  if (base.params.warm_start_s > 0.0) {
    TrackerConfig t = base;
    t.params.warm_start_s = 0.0;
    add("no warm start", t);
  }
  if (base.params.smoothing_s > 0.0) {
    TrackerConfig t = base;
    t.params.smoothing_s = 0.0;
    add("no smoothing", t);
  }
  if (base.calibrate) {
    TrackerConfig t = base;
    t.calibrate = false;
    add("no calibration", t);
  }
  return out;
}

}  // namespace armsim::sim
