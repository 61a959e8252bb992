#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "scenario/blocks.h"
#include "sim/calibration/calibration_run.h"
#include "sim/io/one_line.h"
#include "sim/scenario/data_paths.h"

namespace armsim::sim::scenario_blocks {
namespace fs = std::filesystem;

namespace {

enum class TriadKind { kAccelerometer, kGyroscope, kMagnetometer };
const char* KindName(TriadKind k) {
  switch (k) {
    case TriadKind::kAccelerometer:
      return "accelerometer";
    case TriadKind::kGyroscope:
      return "gyroscope";
    default:
      return "magnetometer";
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
    if (!n[i].IsSequence() || n[i].size() != 3)
      r.ctx().Fail(n[i], r.Key(key), "expected 3 rows of 3 numbers");
    for (int j = 0; j < 3; ++j)
      out(i, j) =
          r.Number(n[i][j], r.Key(key) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
  }
}

void ReadTriadKeys(MapReader& r, TriadErrors& e, TriadKind kind);

/// Loads presets/<name>.yaml into e (a preset is a triad block plus `kind:`).
void LoadPreset(const Context& ctx, const YAML::Node& at, const std::string& key,
                const std::string& name, TriadKind kind, TriadErrors& e) {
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
    ctx.Fail(at, key, "unknown preset " + Quoted(name) + " (known: " + known + ")");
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
    ctx.Fail(at, key,
             "preset " + Quoted(name) + " is a " + (pkind.empty() ? "part of no kind" : pkind) +
                 ", not a " + KindName(kind));
  e = TriadErrors{};
  ReadTriadKeys(pr, e, kind);
}

void ReadTriadKeys(MapReader& r, TriadErrors& e, TriadKind kind) {
  GetAxes(r, "scale", e.scale);
  if (r.Has("misalignment_deg")) {
    const YAML::Node n = r.At("misalignment_deg");
    if (!n.IsSequence() || n.size() != 6)
      r.ctx().Fail(n, r.Key("misalignment_deg"),
                   "expected 6 angles [t_xy, t_xz, t_yx, t_yz, t_zx, t_zy]");
    for (int i = 0; i < 6; ++i)
      e.misalignment_rad[i] = r.Number(n[i], r.Key("misalignment_deg")) * kRadPerDeg;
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
      if (!list.IsSequence())
        r.ctx().Fail(list, r.Key("disturbances"),
                     "expected a list of {start_s, end_s, ramp_s, field}");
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
void ReadTriad(MapReader& parent, const char* key, TriadKind kind, TriadErrors& e,
               std::string& preset) {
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

}  // namespace

void ReadImu(MapReader& r, ImuConfig& imu) {
  r.Get("rate_hz", imu.rate_hz);
  if (r.Has("position_m")) {
    double p = 0.0;
    r.Get("position_m", p);
    imu.position_m = p;
    // the run checks it against the model's segment (0.30 m in arm.xml, 0.20 m in hinge_chain.xml)
    r.Check(p > 0.0 && p <= 1.0, "position_m", "must be in (0, 1] m along the segment");
  }
  if (r.Has("mounting_deg")) {
    r.Get("mounting_deg", imu.mounting_rad);
    r.Check((imu.mounting_rad.array().abs() <= 180.0).all(), "mounting_deg",
            "must be within ±180°");
    imu.mounting_rad *= kRadPerDeg;
  }
  if (r.Has("mounting_random_deg")) {
    double deg = 0.0;
    r.Get("mounting_random_deg", deg);
    // any orientation: a sensor strapped on whichever way (180° turns it over)
    r.Check(deg >= 0.0 && deg <= 180.0, "mounting_random_deg",
            "must be in [0, 180]° (got " + Num(deg) + ")");
    imu.mounting_random_rad = deg * kRadPerDeg;
  }
  // below 1 Hz no MEMS part delivers, and the anti-alias decimator's span (±8 output periods at
  // the internal rate) grows without bound
  r.Check(imu.rate_hz >= 1.0 && imu.rate_hz <= 1000.0, "rate_hz", "must be in [1, 1000] Hz");
  ReadTriad(r, "accel", TriadKind::kAccelerometer, imu.errors.acc, imu.accel_preset);
  ReadTriad(r, "gyro", TriadKind::kGyroscope, imu.errors.gyr, imu.gyro_preset);
  ReadTriad(r, "mag", TriadKind::kMagnetometer, imu.errors.mag, imu.mag_preset);
  if (r.Has("calibration_file")) {
    r.Get("calibration_file", imu.calibration_file);
    const std::string path = r.ctx().Resolve(imu.calibration_file);
    if (const std::string why = yaml_reader::NotARegularFile(path);
        !why.empty() && why.rfind("not found", 0) != 0)
      r.Check(false, "calibration_file", path + ": " + why);
    std::ifstream in(path);
    if (!in) r.Check(false, "calibration_file", "cannot open " + path);
    try {
      // "PATH: not a calibration (need K [3][3] and b_g [3]): what"
      // (sim/calibration/calibration_file.h)
      imu.file_calibration = LoadCalibrationFile(path);
      imu.calibration_file = path;
    } catch (const std::exception& e) {
      r.Check(false, "calibration_file", e.what());
    }
  }
  if (r.Has("bench_calibration")) {
    ReadBenchCalibration(r, imu.bench_calibration);
    const BenchCalibrationConfig& b = imu.bench_calibration;
    const auto& f = imu.file_calibration;
    r.Check(!(b.enabled && b.accel && f), "bench_calibration",
            "corrects the accelerometer, and calibration_file already does: it would be corrected "
            "twice (set bench_calibration: {accel: false} to leave the accelerometer to the file)");
    r.Check(!(b.enabled && (b.gyro || b.gyro_misalignment) && f && f->gyro), "bench_calibration",
            "corrects the gyroscope, and calibration_file already does: it would be corrected "
            "twice (set bench_calibration: {gyro: false, gyro_misalignment: false})");
    r.Check(!(b.enabled && b.mag && f && f->mag), "bench_calibration",
            "corrects the magnetometer, and calibration_file already does: it would be corrected "
            "twice (set bench_calibration: {mag: false})");
  }
  if (r.Has("soft_tissue")) {
    const YAML::Node n = r.At("soft_tissue");
    SoftTissueParams& st = imu.soft_tissue;
    auto preset = [&](const YAML::Node& at, const std::string& key, const std::string& name) {
      if (!SoftTissuePreset(name, st))
        r.ctx().Fail(at, key,
                     "unknown soft-tissue preset " + Quoted(name) +
                         " (known: none, upper_arm, forearm, foam)");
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
        t.Check(
            false, "random_disp_rms_3d_mm",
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

}  // namespace armsim::sim::scenario_blocks
