#include "sim/run/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>

#include "sim/model/arm_model.h"
#include "sim/io/atomic_file.h"
#include "sim/calibration/bench_calibration.h"
#include "sim/model/frames.h"
#include "sim/calibration/calibration_run.h"
#include "sim/motion/motion_builder.h"
#include "sim/model/mujoco_model.h"
#include "sim/sensors/sensor_errors.h"
#include "sim/sensors/sensor_model.h"
#include "sim/run/tracker_report.h"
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

/// A CSV written a block of rows at a time into an AtomicFileWriter: a long run's CSV is never
/// held whole in memory (an hour at 25 Hz is ~60 MB of text), and one that is not committed
/// leaves no file. Failures throw OutputError naming the file.
class CsvStream {
 public:
  CsvStream(const std::string& path, std::string header) try : w_(path), block_(std::move(header)) {
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
  std::string& text() { return block_; }  ///< append a row, then call RowDone
  void RowDone() {
    if (block_.size() >= (1u << 16)) Flush();
  }
  void Commit() {
    Flush();
    try {
      w_.Commit();
    } catch (const std::runtime_error& e) {
      throw OutputError(e.what());
    }
  }

 private:
  void Flush() {
    try {
      w_.Write(block_);
    } catch (const std::runtime_error& e) {
      throw OutputError(e.what());
    }
    block_.clear();
  }
  AtomicFileWriter w_;
  std::string block_;
};

/// Writes `rows` rows through `append(text, i)` into `path` atomically.
template <typename AppendRow>
void WriteCsvAtomic(const std::string& path, const std::string& header, std::size_t rows,
                    AppendRow&& append) {
  CsvStream csv(path, header);
  for (std::size_t i = 0; i < rows; ++i) append(csv.text(), i), csv.RowDone();
  csv.Commit();
}

void CreateOutputFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create output folder: " + ec.message());
}

// The truth samples from the oldest one an estimate may still pair with (all of them when
// nothing is dropped): tick i is the truth at t = i / rate.
class TruthWindow {
 public:
  void Push(const TruthSample& t) { q_.push_back(t); }
  std::size_t end() const { return base_ + q_.size(); }
  const TruthSample& At(std::size_t i) const { return q_[i - base_]; }
  void DropBefore(std::size_t i) {
    while (base_ < i && !q_.empty()) q_.pop_front(), ++base_;
  }

 private:
  std::deque<TruthSample> q_;
  std::size_t base_ = 0;
};

// One tracker of the run (the scenario's own or a compare: entry): its ArmTracker, its
// estimates waiting for the truth at their time, and its scorer.
struct TrackerRun {
  TrackerRun(const TrackerConfig& c, const Scenario& sc) : cfg(&c), scorer(sc, ScoredFrom(sc)) {}
  const TrackerConfig* cfg;
  std::unique_ptr<tracker::ArmTracker> tracker;
  std::deque<tracker::ArmEstimate> waiting;
  TrackScorer scorer;
  std::size_t paired = 0;  // estimates paired so far: the next one's truth tick is ≥ this
  std::function<void(const TruthSample&, const tracker::ArmEstimate&)> on_pair;  // the main one
  tracker::ArmTrack summary;

  // pairs each waiting estimate whose truth has been played: a dropped sample has no estimate,
  // and a unit's clock error shows as the error it causes. `ended`: the playback is over.
  void Pair(const TruthWindow& truth, double rate_hz, bool ended) {
    while (!waiting.empty()) {
      const tracker::ArmEstimate& e = waiting.front();
      const auto i = static_cast<std::size_t>(std::llround(e.t_s * rate_hz));
      if (i < paired) throw std::logic_error("tracker estimates out of time order");
      if (i >= truth.end()) {
        if (ended) throw std::runtime_error("estimate time outside the recording");
        return;
      }
      scorer.Add(truth.At(i), e);
      if (on_pair) on_pair(truth.At(i), e);
      ++paired;
      waiting.pop_front();
    }
  }
};

}  // namespace

RunResult RunScenario(const Scenario& sc, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult run;
  run.scenario = sc;
  run.seed = options.seed.value_or(sc.seed);
  Prepared p = Prepare(sc, run.seed, options.model);
  const double rate_hz = sc.upper.rate_hz;  // the truth's and the estimates' rate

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

  // each IMU's bench calibration: the same drawn unit (stream 100 + unit) turned on a bench,
  // with noise of its own (stream 500 + unit); sim/bench_calibration.h. Done first, so that the
  // samples are corrected as they come.
  Json bench;
  std::optional<BenchCalibrationResult> bench_cal[2];
  for (int unit = 0; unit < 2; ++unit) {
    const ImuConfig& imu = unit == 0 ? sc.upper : sc.fore;
    if (!imu.bench_calibration.enabled) continue;
    bench_cal[unit] = RunBenchCalibration(
        imu.bench_calibration, imu.errors, DeriveSeed(run.seed, 100 + unit),
        DeriveSeed(run.seed, 500 + unit), imu.rate_hz,
        NedFromMj(Eigen::Vector3d(p.model->opt.gravity[0], p.model->opt.gravity[1],
                                  p.model->opt.gravity[2])),
        NedFromMj(Eigen::Vector3d(p.model->opt.magnetic[0], p.model->opt.magnetic[1],
                                  p.model->opt.magnetic[2])));
    bench[unit == 0 ? "upper" : "fore"] = bench_cal[unit]->metrics;
  }
  const double g = 9.80665;  // the unit of the fits: g, as in PoseAveragesG

  // The trackers: every one that needs no fit to the run's own samples runs while the arm plays;
  // those with tracker.calibrate run after it, on the samples corrected by that fit, which needs
  // the whole recording (and then so does the truth they are paired with).
  std::vector<std::unique_ptr<TrackerRun>> trackers;  // the scenario's own first, then compare:
  trackers.push_back(std::make_unique<TrackerRun>(sc.tracker, sc));
  for (const ComparisonEntry& c : sc.compare) trackers.push_back(std::make_unique<TrackerRun>(c.tracker, sc));
  bool any_calibrate = false;
  for (auto& t : trackers) {
    any_calibrate |= t->cfg->calibrate;
    TrackerRun* r = t.get();
    if (!r->cfg->calibrate)
      r->tracker = std::make_unique<tracker::ArmTracker>(
          r->cfg->params, [r](const tracker::ArmEstimate& e) { r->waiting.push_back(e); });
  }
  // the measured samples whole: for RunResult, or for the `calibration:` fit; the corrected ones
  // and the truth whole (any_calibrate): for the trackers that use the fit
  const bool keep_raw = options.keep_series || sc.calibration.enabled;

  // outputs written as the run goes
  std::optional<CsvStream> csv_imu[2], csv_timeseries;
  if (!options.stream_dir.empty()) {
    CreateOutputFolder(options.stream_dir);
    std::error_code ec;  // the folder's old results are being replaced: it no longer looks complete
    fs::remove(fs::path(options.stream_dir) / "metrics.json", ec);
    const std::string header = std::string(kImuCsvHeader) + "\n";
    csv_imu[0].emplace((fs::path(options.stream_dir) / "imu_upper.csv").string(), header);
    csv_imu[1].emplace((fs::path(options.stream_dir) / "imu_fore.csv").string(), header);
    csv_timeseries.emplace((fs::path(options.stream_dir) / "timeseries.csv").string(),
                           TimeseriesHeader());
    run.streamed_to = options.stream_dir;
  }
  trackers.front()->on_pair = [&](const TruthSample& t, const tracker::ArmEstimate& e) {
    if (csv_timeseries) AppendTimeseriesRow(csv_timeseries->text(), t, e), csv_timeseries->RowDone();
    if (options.keep_series) run.truth.push_back(t), run.estimate.push_back(e);
  };

  // the sensors measure while the arm plays: the internal-rate signals are never held whole
  // (an hour at 1 kHz would be ~0.5 GB), and with keep_series false nor are the samples
  const std::size_t steps = PlaybackSteps(*p.motion, sc.internal_rate_hz);
  std::vector<tracker::ImuSample> fresh[2];  // each stream's newest samples, not yet taken
  const std::unique_ptr<MeasureStream> measure[2] = {
      part_upper->Start(sc.internal_rate_hz, steps, sc.upper.rate_hz, rng_upper, fresh[0]),
      part_fore->Start(sc.internal_rate_hz, steps, sc.fore.rate_hz, rng_fore, fresh[1])};
  std::vector<tracker::ImuSample> corrected[2];  // any_calibrate: what the trackers saw
  std::deque<tracker::ImuSample> upper_waiting;  // until the forearm has passed its time
  double fore_newest_s = -std::numeric_limits<double>::infinity();
  std::size_t samples[2] = {0, 0};
  TruthWindow truth;
  auto live = [&](auto&& f) {  // the trackers that run during the playback
    for (auto& t : trackers)
      if (t->tracker) f(*t);
  };
  auto pair_live = [&](bool ended) {
    std::size_t keep_from = std::numeric_limits<std::size_t>::max();
    live([&](TrackerRun& t) {
      t.Pair(truth, rate_hz, ended);
      keep_from = std::min(keep_from, t.paired);
    });
    if (!any_calibrate) truth.DropBefore(keep_from);
  };
  // the new samples: written, corrected (calibration file, bench calibration), given to the
  // live trackers — an upper-arm sample once every forearm sample up to its time has been
  auto take = [&](bool ended) {
    for (int unit : {1, 0}) {
      const ImuConfig& imu = unit == 0 ? sc.upper : sc.fore;
      for (const tracker::ImuSample& raw : fresh[unit]) {
        ++samples[unit];
        if (csv_imu[unit]) AppendImuRow(csv_imu[unit]->text(), raw), csv_imu[unit]->RowDone();
        if (keep_raw) (unit == 0 ? run.upper : run.fore).push_back(raw);
        tracker::ImuSample x = raw;
        if (imu.accel_calibration) CorrectAccelSample(*imu.accel_calibration, x, g);
        if (bench_cal[unit]) CorrectBenchSample(*bench_cal[unit], x);
        if (any_calibrate) corrected[unit].push_back(x);
        if (unit == 1) {
          fore_newest_s = std::max(fore_newest_s, x.t_s);
          live([&](TrackerRun& t) { t.tracker->AddFore(x); });
        } else {
          upper_waiting.push_back(x);
        }
      }
      fresh[unit].clear();
    }
    while (!upper_waiting.empty() && (ended || upper_waiting.front().t_s < fore_newest_s)) {
      live([&](TrackerRun& t) { t.tracker->AddUpper(upper_waiting.front()); });
      upper_waiting.pop_front();
    }
    pair_live(false);
  };
  PlaybackResult pb = Play(
      p.model.get(), *p.motion, sc.internal_rate_hz, rate_hz, tissue[0], tissue[1],
      options.model != nullptr ? options.data : nullptr,
      [&](const IdealImuPoint& upper, const IdealImuPoint& fore) {
        measure[0]->Push(upper);
        measure[1]->Push(fore);
        if (!fresh[0].empty() || !fresh[1].empty()) take(false);
      },
      [&](const TruthSample& t) { truth.Push(t); });
  measure[0]->Finish();
  measure[1]->Finish();
  take(true);
  live([&](TrackerRun& t) { t.tracker->Finish(); });
  pair_live(true);
  run.steps = pb.steps;
  p.motion.reset();  // a long square's IK knots are tens of MB, and nothing after this plays

  // the run's own fit (the `calibration:` block) to the whole recording, and the trackers that
  // use it (tracker.calibrate), on the fitted unit's samples corrected by it
  Json calibration;  // `calibration:` block (sim/calibration_run.h)
  const bool cal_fore = sc.calibration.imu == "fore";
  std::optional<tracker::AccelCalibration> fitted;
  if (sc.calibration.enabled) {
    calibration = RunCalibration(sc.calibration, cal_fore ? run.fore : run.upper,
                                 drawn[cal_fore ? 1 : 0].acc, DeriveSeed(run.seed, 300), &fitted);
  }
  if (any_calibrate) {
    // without a fit (status ill_conditioned or diverged) the tracker sees the samples
    // uncorrected, and metrics say so
    calibration["applied"] = fitted.has_value();
    if (fitted)
      for (tracker::ImuSample& x : corrected[cal_fore ? 1 : 0]) CorrectAccelSample(*fitted, x, g);
    for (auto& t : trackers) {
      if (!t->cfg->calibrate) continue;
      tracker::ArmTrack track = tracker::RunArmTracker(corrected[0], corrected[1], t->cfg->params);
      t->waiting.assign(track.estimates.begin(), track.estimates.end());
      track.estimates = {};
      t->Pair(truth, rate_hz, true);
      t->summary = std::move(track);
    }
  }
  for (auto& t : trackers)
    if (t->tracker) t->summary = t->tracker->summary();
  if (!options.keep_series) run.upper.clear(), run.upper.shrink_to_fit(), run.fore.clear(), run.fore.shrink_to_fit();
  if (csv_imu[0]) csv_imu[0]->Commit(), csv_imu[1]->Commit(), csv_timeseries->Commit();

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
                    {"samples", samples[0]}}},
                  {"fore",
                   {{"rate_hz", sc.fore.rate_hz}, {"sensors", sc.fore.Description()},
                    {"samples", samples[1]}}}};
  for (auto [name, imu] : {std::pair{"upper", &sc.upper}, std::pair{"fore", &sc.fore}})
    if (!imu->calibration_file.empty()) m["imu"][name]["calibration_file"] = imu->calibration_file;
  for (int unit = 0; unit < 2; ++unit) {  // the injected mounting, segment ← sensor, w ≥ 0
    Eigen::Quaterniond q = p.q_segment_sensor[unit];
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    m["imu"][unit == 0 ? "upper" : "fore"]["mounting_true_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  }
  // the tracker's own blocks: score (the calibration posture is not scored: warmup_s counts from
  // the motion's own start), then the constraint, alignment, filter and magnetic blocks
  auto blocks = [&](const TrackerRun& t) {
    return t.scorer.Blocks(t.summary, p.q_segment_sensor[0], p.q_segment_sensor[1]);
  };
  const Json main_blocks = blocks(*trackers.front());
  for (auto it = main_blocks.begin(); it != main_blocks.end(); ++it) m[it.key()] = *it;
  std::vector<Json> variant_blocks;  // with options.variant_metrics, one per compare: entry
  if (!sc.compare.empty()) {
    // every variant on the very same measured signals (sim/scenario.h, ComparisonEntry)
    Json rows = Json::array();
    for (std::size_t k = 0; k < sc.compare.size(); ++k) {
      const TrackerRun& t = *trackers[k + 1];
      rows.push_back(t.scorer.Row(sc.compare[k], t.summary));
      if (options.variant_metrics) variant_blocks.push_back(blocks(t));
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

std::string ImuCsv(const std::vector<tracker::ImuSample>& samples) {
  std::string s = kImuCsvHeader;
  s += '\n';
  s.reserve(samples.size() * 200);
  for (const auto& x : samples) AppendImuRow(s, x);
  return s;
}

void WriteRunOutputs(const RunResult& run, const std::string& dir) {
  CreateOutputFolder(dir);
  std::error_code ec;
  const bool streamed = !run.streamed_to.empty() && fs::equivalent(run.streamed_to, dir, ec);
  if (!streamed) {
    const std::string imu_header = std::string(kImuCsvHeader) + "\n";
    for (const auto& [name, samples] :
         {std::pair{"imu_upper.csv", &run.upper}, std::pair{"imu_fore.csv", &run.fore}}) {
      const std::vector<tracker::ImuSample>& rows = *samples;  // a binding is not captured
      WriteCsvAtomic((fs::path(dir) / name).string(), imu_header, rows.size(),
                     [&rows](std::string& s, std::size_t i) { AppendImuRow(s, rows[i]); });
    }
    WriteCsvAtomic((fs::path(dir) / "timeseries.csv").string(), TimeseriesHeader(),
                   run.truth.size(), [&](std::string& s, std::size_t i) {
                     AppendTimeseriesRow(s, run.truth[i], run.estimate[i]);
                   });
  }
  try {
    if (run.metrics.contains("comparison"))
      WriteFileAtomic((fs::path(dir) / "comparison.md").string(),
                      ComparisonMarkdown(run.scenario.name, run.metrics["comparison"]));
    // metrics last: its presence marks a complete run folder
    WriteFileAtomic((fs::path(dir) / "metrics.json").string(), run.metrics.dump(2) + "\n");
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
}

}  // namespace armsim::sim
