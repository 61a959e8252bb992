#include "sim/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sim/arm_model.h"
#include "sim/atomic_file.h"
#include "sim/bench_calibration.h"
#include "sim/frames.h"
#include "sim/calibration_run.h"
#include "sim/motion_builder.h"
#include "sim/mujoco_model.h"
#include "sim/sensor_errors.h"
#include "sim/sensor_model.h"
#include "sim/tracker_report.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

struct Prepared {
  ModelPtr model;
  std::unique_ptr<Motion> motion;
  /// the mounting actually used, segment ← sensor (the site's quaternion in its body): upper, fore
  Eigen::Quaterniond q_segment_sensor[2] = {Eigen::Quaterniond::Identity(),
                                            Eigen::Quaterniond::Identity()};
};

/// imu.*.mounting_random_deg: `angle_rad` about an axis uniform on the sphere, from its own stream.
Eigen::Quaterniond RandomMounting(double angle_rad, std::uint64_t seed) {
  Rng rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), phi(0.0, 2.0 * tracker::kPi);
  const double z = u(rng), a = phi(rng), r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z)));
}

Prepared Prepare(const Scenario& sc, std::uint64_t seed, const mjModel* shared = nullptr) {
  Prepared p;
  try {
    if (shared != nullptr) {
      p.model.reset(mj_copyModel(nullptr, shared));
      if (!p.model) throw std::runtime_error(sc.model + ": cannot copy the compiled model");
    } else {
      p.model = LoadModel(sc.model);
    }
    const ArmModel arm(p.model.get());
    // an IMU moved along its segment (e.g. the paper's mid-forearm placement, Fig. 8)
    if (sc.upper.position_m) p.model->site_pos[3 * arm.site_imu_upper] = *sc.upper.position_m;
    if (sc.fore.position_m) p.model->site_pos[3 * arm.site_imu_fore] = *sc.fore.position_m;
    // the sensor's mounting rotation on its segment:
    // q_segment_sensor = q_site · Rx·Ry·Rz (mounting_deg) · Rot(random axis, mounting_random_deg)
    int unit = 0;
    for (auto [imu, site] : {std::pair{&sc.upper, arm.site_imu_upper}, std::pair{&sc.fore, arm.site_imu_fore}}) {
      mjtNum* qs = p.model->site_quat + 4 * site;
      const Eigen::Vector3d& r = imu->mounting_rad;
      Eigen::Quaterniond q_mount = Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ());
      // the axis from a stream of its own per IMU (400 upper, 401 fore): --seed changes it
      if (imu->mounting_random_rad > 0.0)
        q_mount = q_mount * RandomMounting(imu->mounting_random_rad, DeriveSeed(seed, 400 + unit));
      if (!r.isZero(0.0) || imu->mounting_random_rad > 0.0) {
        const Eigen::Quaterniond q = (tracker::QuatFromWxyz(qs) * q_mount).normalized();
        tracker::QuatToWxyz(q, qs);
      }
      p.q_segment_sensor[unit++] = tracker::QuatFromWxyz(qs).normalized();
    }
  } catch (const std::runtime_error& e) {
    throw ScenarioError(sc.file + ": model: " + e.what());
  }
  try {
    p.motion = BuildMotion(p.model.get(), sc.motion, sc.calibration_posture);
    if (sc.arm.laxity_rms_deg > 0.0) {
      // the carrying hinge wanders a few degrees: eq. (16) then holds only approximately
      p.motion = std::make_unique<LaxityMotion>(
          std::move(p.motion), kElbowCarrying, sc.arm.laxity_rms_deg * tracker::kRadPerDeg,
          sc.arm.laxity_band_hz[0], sc.arm.laxity_band_hz[1], sc.arm.laxity_components,
          DeriveSeed(seed, 200));
      // the wandering hinge must stay inside its range (checked every 10 ms of the motion)
      const ArmModel arm(p.model.get());
      const int id = arm.jnt_id[kElbowCarrying];
      const double lo = p.model->jnt_range[2 * id], hi = p.model->jnt_range[2 * id + 1];
      double q[kArmDof], qd[kArmDof], qdd[kArmDof];
      for (double t = 0.0; t <= p.motion->duration_s(); t += 0.01) {
        p.motion->Evaluate(t, q, qd, qdd);
        if (q[kElbowCarrying] < lo || q[kElbowCarrying] > hi) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "arm.laxity_rms_deg: the carrying hinge reaches %.1f° at t = %.2f s, outside "
                        "its range %.0f…%.0f°",
                        q[kElbowCarrying] * tracker::kDegPerRad, t, lo * tracker::kDegPerRad,
                        hi * tracker::kDegPerRad);
          throw MotionError(buf);
        }
      }
    }
  } catch (const std::exception& e) {
    throw ScenarioError(sc.motion_where + ": motion: " + e.what());
  }
  return p;
}

}  // namespace

void CheckScenarioRunnable(const Scenario& scenario) { Prepare(scenario, scenario.seed); }

RunResult RunScenario(const Scenario& sc, std::optional<std::uint64_t> seed) {
  RunOptions o;
  o.seed = seed;
  return RunScenario(sc, o);
}

RunResult RunScenario(const Scenario& sc, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult run;
  run.scenario = sc;
  run.seed = options.seed.value_or(sc.seed);
  Prepared p = Prepare(sc, run.seed, options.model);

  // the soft tissue's random motion: a stream of its own per IMU (500 upper, 501 fore), so
  // --seed changes it and no other draw moves
  SoftTissueParams tissue[2] = {sc.upper.soft_tissue, sc.fore.soft_tissue};
  for (int unit = 0; unit < 2; ++unit) tissue[unit].random_seed = DeriveSeed(run.seed, 500 + unit);
  // one generator per sensor, derived from the run seed: adding a sensor error to one IMU does
  // not change the other's draws
  Rng rng_upper(DeriveSeed(run.seed, 0)), rng_fore(DeriveSeed(run.seed, 1));
  ImuErrors drawn[2];  // each unit's drawn instance (tolerances applied): the calibration's truth
  auto make = [&](const ImuConfig& imu, std::uint64_t unit) -> std::unique_ptr<SensorModel> {
    if (imu.IsIdeal()) return std::make_unique<IdealSensorModel>();
    // the unit's tolerances come from their own stream, apart from its noise
    auto model = std::make_unique<ErrorSensorModel>(imu.errors, DeriveSeed(run.seed, 100 + unit));
    drawn[unit] = model->unit();
    return model;
  };
  const std::unique_ptr<SensorModel> part_upper = make(sc.upper, 0), part_fore = make(sc.fore, 1);
  // the sensors measure while the arm plays: the internal-rate signals are never held whole
  // (an hour at 1 kHz would be ~0.5 GB), only the output-rate samples
  const std::size_t steps = PlaybackSteps(*p.motion, sc.internal_rate_hz);
  const std::unique_ptr<MeasureStream> measure_upper = part_upper->Start(
      sc.internal_rate_hz, steps, sc.upper.rate_hz, rng_upper, run.upper);
  const std::unique_ptr<MeasureStream> measure_fore =
      part_fore->Start(sc.internal_rate_hz, steps, sc.fore.rate_hz, rng_fore, run.fore);
  PlaybackResult pb =
      Play(p.model.get(), *p.motion, sc.internal_rate_hz, sc.upper.rate_hz, tissue[0], tissue[1],
           options.model != nullptr ? options.data : nullptr,
           [&](const IdealImuPoint& upper, const IdealImuPoint& fore) {
             measure_upper->Push(upper);
             measure_fore->Push(fore);
           });
  measure_upper->Finish();
  measure_fore->Finish();
  run.steps = pb.steps;
  p.motion.reset();  // a long square's IK knots are tens of MB, and nothing after this plays

  Json calibration;  // `calibration:` block (sim/calibration_run.h)
  const bool cal_fore = sc.calibration.imu == "fore";
  std::optional<tracker::AccelCalibration> fitted;
  if (sc.calibration.enabled) {
    calibration = RunCalibration(sc.calibration, cal_fore ? run.fore : run.upper,
                                 drawn[cal_fore ? 1 : 0].acc, DeriveSeed(run.seed, 300), &fitted);
  }
  // what the tracker sees: each IMU's samples, corrected by its calibration file if it has one,
  // and by the run's own fit with tracker.calibrate. Copies are made only where a correction
  // applies: an hour of samples is tens of MB.
  const double g = 9.80665;  // the unit of the fits: g, as in PoseAveragesG
  std::vector<tracker::ImuSample> corrected[2];
  const std::vector<tracker::ImuSample>* in[2] = {&run.upper, &run.fore};
  auto correct = [&](int unit, auto&& apply) {
    corrected[unit] = apply(in[unit] == &corrected[unit] ? std::move(corrected[unit]) : *in[unit]);
    in[unit] = &corrected[unit];
  };
  for (int unit = 0; unit < 2; ++unit) {
    const ImuConfig& imu = unit == 0 ? sc.upper : sc.fore;
    if (imu.accel_calibration)
      correct(unit, [&](std::vector<tracker::ImuSample> x) {
        return ApplyAccelCalibration(*imu.accel_calibration, std::move(x), g);
      });
  }
  // … and by its bench calibration: the same drawn unit (stream 100 + unit) turned on a bench,
  // with noise of its own (stream 500 + unit); sim/bench_calibration.h
  Json bench;
  for (int unit = 0; unit < 2; ++unit) {
    const ImuConfig& imu = unit == 0 ? sc.upper : sc.fore;
    if (!imu.bench_calibration.enabled) continue;
    const BenchCalibrationResult b = RunBenchCalibration(
        imu.bench_calibration, imu.errors, DeriveSeed(run.seed, 100 + unit),
        DeriveSeed(run.seed, 500 + unit), imu.rate_hz,
        NedFromMj(Eigen::Vector3d(p.model->opt.gravity[0], p.model->opt.gravity[1],
                                  p.model->opt.gravity[2])),
        NedFromMj(Eigen::Vector3d(p.model->opt.magnetic[0], p.model->opt.magnetic[1],
                                  p.model->opt.magnetic[2])));
    correct(unit, [&](std::vector<tracker::ImuSample> x) {
      return ApplyBenchCalibration(b, std::move(x));
    });
    bench[unit == 0 ? "upper" : "fore"] = b.metrics;
  }
  // … and with the run's own fit (a copy of the fitted unit's samples only)
  std::vector<tracker::ImuSample> fit_corrected;
  const std::vector<tracker::ImuSample>* cal[2] = {in[0], in[1]};
  const bool any_calibrate =
      sc.tracker.calibrate ||
      std::any_of(sc.compare.begin(), sc.compare.end(),
                  [](const ComparisonEntry& c) { return c.tracker.calibrate; });
  if (any_calibrate) {
    // a fit to those same samples; without a fit (status ill_conditioned or diverged) the tracker
    // sees them uncorrected, and metrics say so
    calibration["applied"] = fitted.has_value();
    if (fitted) {
      const int unit = cal_fore ? 1 : 0;
      fit_corrected = ApplyAccelCalibration(*fitted, *in[unit], g);
      cal[unit] = &fit_corrected;
    }
  }
  auto track = [&](const TrackerConfig& cfg) {
    return cfg.calibrate ? tracker::RunArmTracker(*cal[0], *cal[1], cfg.params)
                         : tracker::RunArmTracker(*in[0], *in[1], cfg.params);
  };
  tracker::ArmTrack main_track = track(sc.tracker);
  const std::vector<tracker::ArmEstimate>& estimates = main_track.estimates;
  // pair each estimate (at an upper-arm timestamp) with the truth at that time: a dropped sample
  // has no estimate, and a unit's clock error shows as the error it causes. The estimates come
  // in time order, one per tick at most, so tick i ≥ k and the truth is paired in place.
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    const auto i = static_cast<std::size_t>(std::llround(estimates[k].t_s * sc.upper.rate_hz));
    if (i >= pb.truth.size()) throw std::runtime_error("estimate time outside the recording");
    if (i < k) throw std::logic_error("tracker estimates out of time order");
    if (i != k) pb.truth[k] = pb.truth[i];
  }
  pb.truth.resize(estimates.size());
  run.truth = std::move(pb.truth);

  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json& m = run.metrics;
  m["scenario"] = sc.name;
  m["scenario_file"] = sc.file;
  m["description"] = sc.description;
  m["seed"] = run.seed;
  m["tracker"] = TrackerBlock(sc.tracker);
  m["imu"] = Json{{"upper",
                   {{"rate_hz", sc.upper.rate_hz}, {"sensors", sc.upper.Description()},
                    {"samples", run.upper.size()}}},
                  {"fore",
                   {{"rate_hz", sc.fore.rate_hz}, {"sensors", sc.fore.Description()},
                    {"samples", run.fore.size()}}}};
  for (auto [name, imu] : {std::pair{"upper", &sc.upper}, std::pair{"fore", &sc.fore}})
    if (!imu->calibration_file.empty()) m["imu"][name]["calibration_file"] = imu->calibration_file;
  for (int unit = 0; unit < 2; ++unit) {  // the injected mounting, segment ← sensor, w ≥ 0
    Eigen::Quaterniond q = p.q_segment_sensor[unit];
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    m["imu"][unit == 0 ? "upper" : "fore"]["mounting_true_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  }
  // the tracker's own blocks: score (the calibration posture is not scored: warmup_s counts from
  // the motion's own start), then the constraint, alignment, filter and magnetic blocks
  auto tracker_blocks = [&](const tracker::ArmTrack& t, const std::vector<TruthSample>& truth) {
    Json b = Score(truth, t.estimates, ScoredFrom(sc));
    const Json stages = TrackBlocks(sc, t, truth, ScoredFrom(sc), p.q_segment_sensor[0],
                                    p.q_segment_sensor[1]);
    for (auto it = stages.begin(); it != stages.end(); ++it) b[it.key()] = *it;
    return b;
  };
  const Json main_blocks = tracker_blocks(main_track, run.truth);
  run.estimate = std::move(main_track.estimates);  // not copied: an hour is ~16 MB at 25 Hz
  for (auto it = main_blocks.begin(); it != main_blocks.end(); ++it) m[it.key()] = *it;
  std::vector<Json> variant_blocks;  // with options.variant_metrics, one per compare: entry
  if (!sc.compare.empty()) {
    // every variant on the very same measured signals (sim/scenario.h, ComparisonEntry)
    Json rows = Json::array();
    for (const ComparisonEntry& c : sc.compare) {
      const tracker::ArmTrack t = track(c.tracker);
      rows.push_back(ComparisonRow(c, t, run.truth, ScoredFrom(sc)));
      if (options.variant_metrics) variant_blocks.push_back(tracker_blocks(t, run.truth));
    }
    m["comparison"] = rows;
  }
  m["timing"] = Json{{"wall_s", wall_s},
                     {"simulated_s", pb.simulated_s},
                     {"realtime_factor", wall_s > 0.0 ? pb.simulated_s / wall_s : 0.0},
                     {"internal_rate_hz", sc.internal_rate_hz},
                     {"internal_steps", pb.steps}};
  if (sc.calibration.enabled) m["calibration"] = calibration;
  if (!bench.is_null()) m["bench_calibration"] = bench;
  run.failures = CheckExpectations(sc.expect, m);
  m["expect"] = Json{{"passed", run.failures.empty()}, {"failures", run.failures}};
  for (std::size_t k = 0; k < variant_blocks.size(); ++k) {
    // the scenario-level blocks as they are, the tracker's own replaced by the variant's
    Json v;
    for (auto it = m.begin(); it != m.end(); ++it) {
      if (it.key() == "tracker") {
        v["tracker"] = TrackerBlock(sc.compare[k].tracker);
      } else if (main_blocks.contains(it.key())) {
        if (variant_blocks[k].contains(it.key())) v[it.key()] = variant_blocks[k][it.key()];
      } else if (it.key() != "comparison" && it.key() != "expect") {
        v[it.key()] = *it;
      }
    }
    for (auto it = variant_blocks[k].begin(); it != variant_blocks[k].end(); ++it)
      if (!v.contains(it.key())) v[it.key()] = *it;
    run.variant_metrics.push_back(std::move(v));
  }
  return run;
}

std::vector<std::string> CheckExpectations(const std::vector<Expectation>& expect,
                                           const Json& metrics) {
  std::vector<std::string> out;
  for (const Expectation& e : expect) {
    const Json* v = FindMetric(metrics, e.metric);
    if (v == nullptr) {
      out.push_back(e.metric + ": missing from metrics (" + e.where + ")");
      continue;
    }
    const double x = v->get<double>();
    char buf[512];
    if (e.max && !(x <= *e.max)) {
      std::snprintf(buf, sizeof buf, "%s = %.6g > max %.6g (%s)", e.metric.c_str(), x, *e.max,
                    e.where.c_str());
      out.emplace_back(buf);
    }
    if (e.min && !(x >= *e.min)) {
      std::snprintf(buf, sizeof buf, "%s = %.6g < min %.6g (%s)", e.metric.c_str(), x, *e.min,
                    e.where.c_str());
      out.emplace_back(buf);
    }
  }
  return out;
}

const char* const kImuCsvHeader =
    "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,"
    "mag_z_uT";

namespace {
void Append(std::string& s, double v) { s += FormatDouble(v); }
void AppendVec(std::string& s, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) s += ',', Append(s, v[i]);
}
void AppendQuat(std::string& s, const Eigen::Quaterniond& q) {
  double wxyz[4];
  tracker::QuatToWxyz(q, wxyz);
  for (double c : wxyz) s += ',', Append(s, c);
}
}  // namespace

namespace {

void AppendImuRow(std::string& s, const tracker::ImuSample& x) {
  Append(s, x.t_s);
  AppendVec(s, x.gyr_radps);
  AppendVec(s, x.acc_mps2);
  AppendVec(s, x.mag_uT);
  s += '\n';
}

std::string TimeseriesHeader() {
  std::string s = "t_s";
  for (const char* who : {"true", "est"}) {
    for (const char* seg : {"upper", "fore"})
      for (const char* c : {"w", "x", "y", "z"})
        s += std::string(",") + who + "_q_world_" + seg + "_" + c;
    for (const char* joint : {"elbow", "wrist"})
      for (const char* c : {"x", "y", "z"})
        s += std::string(",") + who + "_" + joint + "_" + c + "_m";
    for (const char* a : {"flexion", "carrying", "pronation"})
      s += std::string(",") + who + "_" + a + "_deg";
  }
  s += ",err_upper_deg,err_fore_deg,err_elbow_cm,err_wrist_cm";
  for (const char* joint : kArmJointNames) s += std::string(",true_") + joint + "_deg";
  s += '\n';
  return s;
}

void AppendTimeseriesRow(std::string& s, const TruthSample& t, const tracker::ArmEstimate& e) {
  using tracker::kDegPerRad;
  Append(s, t.t_s);
  AppendQuat(s, t.q_world_upper);
  AppendQuat(s, t.q_world_fore);
  AppendVec(s, t.elbow_m);
  AppendVec(s, t.wrist_m);
  for (double a : {t.flexion_rad, t.carrying_rad, t.pronation_rad})
    s += ',', Append(s, a * kDegPerRad);
  AppendQuat(s, e.q_world_upper);
  AppendQuat(s, e.q_world_fore);
  AppendVec(s, e.pose.elbow_m);
  AppendVec(s, e.pose.wrist_m);
  for (double a : {e.angles.flexion_rad, e.angles.carrying_rad, e.angles.pronation_rad})
    s += ',', Append(s, a * kDegPerRad);
  s += ',',
      Append(s, tracker::ErrorBetween(e.q_world_upper, t.q_world_upper).total_rad * kDegPerRad);
  s += ',', Append(s, tracker::ErrorBetween(e.q_world_fore, t.q_world_fore).total_rad * kDegPerRad);
  s += ',', Append(s, 100.0 * (e.pose.elbow_m - t.elbow_m).norm());
  s += ',', Append(s, 100.0 * (e.pose.wrist_m - t.wrist_m).norm());
  for (double q : t.q_rad) s += ',', Append(s, q * kDegPerRad);
  s += '\n';
}

/// Writes `rows` rows through `append(text, i)` into `path` atomically, a block of rows at a
/// time: a long run's CSV is never held whole in memory (an hour at 25 Hz is ~60 MB of text).
template <typename AppendRow>
void WriteCsvAtomic(const std::string& path, const std::string& header, std::size_t rows,
                    AppendRow&& append) {
  AtomicFileWriter w(path);
  std::string block = header;
  for (std::size_t i = 0; i < rows; ++i) {
    append(block, i);
    if (block.size() >= (1u << 16)) {
      w.Write(block);
      block.clear();
    }
  }
  w.Write(block);
  w.Commit();
}

}  // namespace

std::string ImuCsv(const std::vector<tracker::ImuSample>& samples) {
  std::string s = kImuCsvHeader;
  s += '\n';
  s.reserve(samples.size() * 200);
  for (const auto& x : samples) AppendImuRow(s, x);
  return s;
}

std::string TimeseriesCsv(const RunResult& run) {
  std::string s = TimeseriesHeader();
  s.reserve(run.truth.size() * 700);
  for (std::size_t i = 0; i < run.truth.size(); ++i)
    AppendTimeseriesRow(s, run.truth[i], run.estimate[i]);
  return s;
}

void WriteRunOutputs(const RunResult& run, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create output folder: " + ec.message());
  const std::string imu_header = std::string(kImuCsvHeader) + "\n";
  for (auto [name, samples] : {std::pair{"imu_upper.csv", &run.upper}, std::pair{"imu_fore.csv", &run.fore}})
    WriteCsvAtomic((fs::path(dir) / name).string(), imu_header, samples->size(),
                   [&](std::string& s, std::size_t i) { AppendImuRow(s, (*samples)[i]); });
  WriteCsvAtomic((fs::path(dir) / "timeseries.csv").string(), TimeseriesHeader(), run.truth.size(),
                 [&](std::string& s, std::size_t i) {
                   AppendTimeseriesRow(s, run.truth[i], run.estimate[i]);
                 });
  if (run.metrics.contains("comparison"))
    WriteFileAtomic((fs::path(dir) / "comparison.md").string(),
                    ComparisonMarkdown(run.scenario.name, run.metrics["comparison"]));
  // metrics last: its presence marks a complete run folder
  WriteFileAtomic((fs::path(dir) / "metrics.json").string(), run.metrics.dump(2) + "\n");
}

}  // namespace armsim::sim
