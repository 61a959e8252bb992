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
#include <system_error>
#include <tuple>

#include "run/run_csv.h"
#include "sim/calibration/bench_calibration.h"
#include "sim/calibration/calibration_run.h"
#include "sim/external/child_process.h"
#include "sim/metrics/metric_catalogue.h"
#include "sim/model/arm_model.h"
#include "sim/model/frames.h"
#include "sim/model/mujoco_model.h"
#include "sim/motion/motion_builder.h"
#include "sim/run/provenance.h"
#include "sim/run/seed_streams.h"
#include "sim/run/tracker_report.h"
#include "sim/sensors/sensor_errors.h"
#include "sim/sensors/sensor_model.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

using run_csv::AppendImuRow;
using run_csv::AppendTimeseriesRow;
using run_csv::CsvStream;
using run_csv::TimeseriesHeader;

constexpr double kGravity_mps2 = kStandardGravity_mps2;  // the unit of the fits: g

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
    // an IMU moved along its segment (e.g. the paper's mid-forearm placement, Fig. 8), on it
    for (auto [imu, length, key] :
         {std::tuple{&sc.upper, arm.upper_length_m, "imu.upper.position_m"},
          std::tuple{&sc.fore, arm.fore_length_m, "imu.fore.position_m"}})
      if (imu->position_m && *imu->position_m > length + 1e-12) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s: %.3g m is beyond the segment (%.3g m in this model)",
                      key, *imu->position_m, length);
        throw std::runtime_error(buf);
      }
    if (sc.upper.position_m) p.model->site_pos[3 * arm.site_imu_upper] = *sc.upper.position_m;
    if (sc.fore.position_m) p.model->site_pos[3 * arm.site_imu_fore] = *sc.fore.position_m;
    // the sensor's mounting rotation on its segment:
    // q_segment_sensor = q_site · Rx·Ry·Rz (mounting_deg) · Rot(random axis, mounting_random_deg)
    int unit = 0;
    for (auto [imu, site] :
         {std::pair{&sc.upper, arm.site_imu_upper}, std::pair{&sc.fore, arm.site_imu_fore}}) {
      mjtNum* qs = p.model->site_quat + 4 * site;
      const Eigen::Vector3d& r = imu->mounting_rad;
      Eigen::Quaterniond q_mount = Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ());
      // the axis from a stream of its own per IMU: --seed changes it
      if (imu->mounting_random_rad > 0.0)
        q_mount = q_mount * RandomMounting(imu->mounting_random_rad,
                                           DeriveSeed(seed, seed_stream::kMountingAxis + unit));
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
          DeriveSeed(seed, seed_stream::kLaxity));
      // the wandering hinge must stay inside its range (checked every 10 ms of the motion)
      const ArmModel arm(p.model.get());
      const int id = arm.jnt_id[kElbowCarrying];
      const double lo = p.model->jnt_range[2 * id], hi = p.model->jnt_range[2 * id + 1];
      double q[kArmDof], qd[kArmDof], qdd[kArmDof];
      for (double t = 0.0; t <= p.motion->duration_s(); t += 0.01) {
        p.motion->Evaluate(t, q, qd, qdd);
        if (q[kElbowCarrying] < lo || q[kElbowCarrying] > hi) {
          char buf[200];
          std::snprintf(
              buf, sizeof buf,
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
  std::unique_ptr<tracker::ArmTracker> tracker;  // a built-in tracker, or
  std::unique_ptr<ExternalTracker> external;     // a program (tracker.external)
  std::deque<tracker::ArmEstimate> waiting;
  TrackScorer scorer;
  std::size_t paired = 0;  // estimates paired so far: the next one's truth tick is ≥ this
  std::function<void(const TruthSample&, const tracker::ArmEstimate&)> on_pair;  // the main one
  tracker::ArmTrack summary;

  bool live() const { return tracker || external; }
  void AddUpper(const tracker::ImuSample& x) {
    tracker ? tracker->AddUpper(x) : external->AddUpper(x);
  }
  void AddFore(const tracker::ImuSample& x) {
    tracker ? tracker->AddFore(x) : external->AddFore(x);
  }
  void Finish() { tracker ? tracker->Finish() : external->Finish(); }
  const tracker::ArmTrack& Summary() const {
    return tracker ? tracker->summary() : external->summary();
  }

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

// One run, phase by phase: the parts and their calibrations, the trackers, the playback with the
// sensors measuring and the live trackers tracking as the arm moves, the trackers that need the
// run's own fit, then the metrics.
class ScenarioRun {
 public:
  ScenarioRun(const Scenario& sc, const RunOptions& options)
      : sc_(sc), options_(options), t0_(std::chrono::steady_clock::now()) {
    run_.scenario = sc;
    run_.seed = options.seed.value_or(sc.seed);
    CheckRunSize(sc, options.limits);  // before anything of that size is built
    p_ = Prepare(sc, run_.seed, options.model);
  }

  RunResult Run() {
    MakeParts();
    BenchCalibrate();
    MakeTrackers();
    OpenStreams();
    Play();
    FitAndTrackCalibrated();
    for (auto& t : trackers_)
      if (t->live()) t->summary = t->Summary();
    if (!options_.keep_series) {
      run_.upper.clear(), run_.upper.shrink_to_fit(), run_.fore.clear(), run_.fore.shrink_to_fit();
    }
    if (csv_imu_[0]) csv_imu_[0]->Finish(), csv_imu_[1]->Finish(), csv_timeseries_->Finish();
    WriteMetrics();
    return std::move(run_);
  }

 private:
  std::uint64_t Seed(std::uint64_t stream) const { return DeriveSeed(run_.seed, stream); }
  const ImuConfig& Imu(int unit) const { return unit == 0 ? sc_.upper : sc_.fore; }

  // each unit's sensor model; its tolerances are drawn from a stream of their own, apart from its
  // noise, and kept (drawn_) as the calibration's truth
  void MakeParts() {
    for (int unit = 0; unit < 2; ++unit) {
      const ImuConfig& imu = Imu(unit);
      if (imu.IsIdeal()) {
        part_[unit] = std::make_unique<IdealSensorModel>();
        continue;
      }
      auto model = std::make_unique<ErrorSensorModel>(
          imu.errors, Seed(seed_stream::kUnitTolerances + static_cast<std::uint64_t>(unit)));
      drawn_[unit] = model->unit();
      part_[unit] = std::move(model);
    }
  }

  // each IMU's bench calibration: the same drawn unit turned on a bench, with noise of its own;
  // sim/calibration/bench_calibration.h. Done first, so that the samples are corrected as they
  // come.
  void BenchCalibrate() {
    const mjModel* m = p_.model.get();
    for (int unit = 0; unit < 2; ++unit) {
      const ImuConfig& imu = Imu(unit);
      if (!imu.bench_calibration.enabled) continue;
      const auto u = static_cast<std::uint64_t>(unit);
      bench_cal_[unit] = RunBenchCalibration(
          imu.bench_calibration, imu.errors, Seed(seed_stream::kUnitTolerances + u),
          Seed(seed_stream::kSoftTissue + u), imu.rate_hz,
          NedFromMj(Eigen::Vector3d(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2])),
          NedFromMj(Eigen::Vector3d(m->opt.magnetic[0], m->opt.magnetic[1], m->opt.magnetic[2])));
      bench_[unit == 0 ? "upper" : "fore"] = bench_cal_[unit]->metrics;
    }
  }

  // The trackers: every one that needs no fit to the run's own samples runs while the arm plays;
  // those with tracker.calibrate run after it, on the samples corrected by that fit, which needs
  // the whole recording (and then so does the truth they are paired with).
  void MakeTrackers() {
    trackers_.push_back(std::make_unique<TrackerRun>(sc_.tracker, sc_));
    for (const ComparisonEntry& c : sc_.compare)
      trackers_.push_back(std::make_unique<TrackerRun>(c.tracker, sc_));
    for (auto& t : trackers_) {
      any_calibrate_ |= t->cfg->calibrate;
      if (!t->cfg->calibrate) Start(*t);
    }
    // the measured samples whole: for RunResult, or for the `calibration:` fit; the corrected
    // ones and the truth whole (any_calibrate_): for the trackers that use the fit
    keep_raw_ = options_.keep_series || sc_.calibration.enabled;
    trackers_.front()->on_pair = [this](const TruthSample& t, const tracker::ArmEstimate& e) {
      if (csv_timeseries_)
        AppendTimeseriesRow(csv_timeseries_->text(), t, e), csv_timeseries_->RowDone();
      if (options_.keep_series) run_.truth.push_back(t), run_.estimate.push_back(e);
    };
  }

  // the tracker's ArmTracker, or its program started (sim/external/external_tracker.h)
  void Start(TrackerRun& r) {
    TrackerRun* p = &r;
    auto sink = [p](const tracker::ArmEstimate& e) { p->waiting.push_back(e); };
    if (!r.cfg->external) {
      r.tracker = std::make_unique<tracker::ArmTracker>(r.cfg->params, sink);
      return;
    }
    ExternalRunInfo info;
    info.scenario = sc_.name;
    info.upper_rate_hz = sc_.upper.rate_hz;
    info.fore_rate_hz = sc_.fore.rate_hz;
    info.geometry = r.cfg->params.geometry;
    info.ranges = r.cfg->params.ranges;
    info.gravity_mps2 = kGravity_mps2;
    if (options_.out) info.run_dir = options_.out->dir();
    r.external = std::make_unique<ExternalTracker>(*r.cfg->external, info, sink);
  }

  // outputs written as the run goes
  void OpenStreams() {
    if (!options_.out) return;
    OutputFolder& out = *options_.out;
    const std::string header = std::string(kImuCsvHeader) + "\n";
    csv_imu_[0].emplace(out.Stage("imu_upper.csv"), header);
    csv_imu_[1].emplace(out.Stage("imu_fore.csv"), header);
    csv_timeseries_.emplace(out.Stage("timeseries.csv"), TimeseriesHeader());
    run_.streamed_to = out.dir();
  }

  template <class F>
  void ForLive(F&& f) {  // the trackers that run during the playback
    for (auto& t : trackers_)
      if (t->live()) f(*t);
  }

  void PairLive(bool ended) {
    std::size_t keep_from = std::numeric_limits<std::size_t>::max();
    ForLive([&](TrackerRun& t) {
      t.Pair(truth_, rate_hz_, ended);
      keep_from = std::min(keep_from, t.paired);
    });
    if (!any_calibrate_) truth_.DropBefore(keep_from);
  }

  // the new samples: written, corrected (calibration file, bench calibration), given to the
  // live trackers — an upper-arm sample once every forearm sample up to its time has been
  void Take(bool ended) {
    for (int unit : {1, 0}) {
      const ImuConfig& imu = Imu(unit);
      for (const tracker::ImuSample& raw : fresh_[unit]) {
        ++samples_[unit];
        if (!imu.IsIdeal()) {
          saturated_[unit][0] += AtFullScale(drawn_[unit].acc, raw.acc_mps2);
          saturated_[unit][1] += AtFullScale(drawn_[unit].gyr, raw.gyr_radps);
          saturated_[unit][2] += AtFullScale(drawn_[unit].mag, raw.mag_uT);
        }
        if (csv_imu_[unit]) AppendImuRow(csv_imu_[unit]->text(), raw), csv_imu_[unit]->RowDone();
        if (keep_raw_) (unit == 0 ? run_.upper : run_.fore).push_back(raw);
        tracker::ImuSample x = raw;
        if (imu.file_calibration) imu.file_calibration->Correct(x, kGravity_mps2);
        if (bench_cal_[unit]) CorrectBenchSample(*bench_cal_[unit], x);
        if (any_calibrate_) corrected_[unit].push_back(x);
        if (unit == 1) {
          fore_newest_s_ = std::max(fore_newest_s_, x.t_s);
          ForLive([&](TrackerRun& t) { t.AddFore(x); });
        } else {
          upper_waiting_.push_back(x);
        }
      }
      fresh_[unit].clear();
    }
    while (!upper_waiting_.empty() && (ended || upper_waiting_.front().t_s < fore_newest_s_)) {
      ForLive([&](TrackerRun& t) { t.AddUpper(upper_waiting_.front()); });
      upper_waiting_.pop_front();
    }
    PairLive(false);
  }

  // the sensors measure while the arm plays: the internal-rate signals are never held whole
  // (an hour at 1 kHz would be ~0.5 GB), and with keep_series false nor are the samples
  void Play() {
    // the soft tissue's random motion: a stream of its own per IMU, so --seed changes it and no
    // other draw moves
    SoftTissueParams tissue[2] = {sc_.upper.soft_tissue, sc_.fore.soft_tissue};
    for (int unit = 0; unit < 2; ++unit)
      tissue[unit].random_seed = Seed(seed_stream::kSoftTissue + static_cast<std::uint64_t>(unit));
    // one generator per sensor: adding a sensor error to one IMU does not change the other's draws
    Rng rng[2] = {Rng(Seed(seed_stream::kSensorNoise)), Rng(Seed(seed_stream::kSensorNoise + 1))};
    const std::size_t steps = PlaybackSteps(*p_.motion, sc_.internal_rate_hz);
    const std::unique_ptr<MeasureStream> measure[2] = {
        part_[0]->Start(sc_.internal_rate_hz, steps, sc_.upper.rate_hz, rng[0], fresh_[0]),
        part_[1]->Start(sc_.internal_rate_hz, steps, sc_.fore.rate_hz, rng[1], fresh_[1])};
    pb_ = sim::Play(
        p_.model.get(), *p_.motion, sc_.internal_rate_hz, rate_hz_, tissue[0], tissue[1],
        options_.model != nullptr ? options_.data : nullptr,
        [&](const IdealImuPoint& upper, const IdealImuPoint& fore) {
          measure[0]->Push(upper);
          measure[1]->Push(fore);
          if (!fresh_[0].empty() || !fresh_[1].empty()) Take(false);
        },
        [&](const TruthSample& t) { truth_.Push(t); }, &sc_.magnetic);
    measure[0]->Finish();
    measure[1]->Finish();
    Take(true);
    ForLive([&](TrackerRun& t) { t.Finish(); });
    PairLive(true);
    run_.steps = pb_.steps;
    p_.motion.reset();  // a long square's IK knots are tens of MB, and nothing after this plays
  }

  // the run's own fit (the `calibration:` block) to the whole recording, and the trackers that
  // use it (tracker.calibrate), on the fitted unit's samples corrected by it
  void FitAndTrackCalibrated() {
    const bool cal_fore = sc_.calibration.imu == "fore";
    std::optional<tracker::AccelCalibration> fitted;
    if (sc_.calibration.enabled) {
      calibration_ =
          RunCalibration(sc_.calibration, cal_fore ? run_.fore : run_.upper,
                         drawn_[cal_fore ? 1 : 0].acc, Seed(seed_stream::kCalibration), &fitted);
    }
    if (!any_calibrate_) return;
    // without a fit (status ill_conditioned or diverged) the tracker sees the samples
    // uncorrected, and metrics say so
    calibration_["applied"] = fitted.has_value();
    if (fitted)
      for (tracker::ImuSample& x : corrected_[cal_fore ? 1 : 0])
        CorrectAccelSample(*fitted, x, kGravity_mps2);
    for (auto& t : trackers_) {
      if (!t->cfg->calibrate) continue;
      if (t->cfg->external) {  // fed as a live one would have been, then finished
        Start(*t);
        std::size_t f = 0;
        const std::vector<tracker::ImuSample>& fore = corrected_[1];
        for (const tracker::ImuSample& u : corrected_[0]) {
          while (f < fore.size() && fore[f].t_s <= u.t_s) t->AddFore(fore[f++]);
          t->AddUpper(u);
        }
        while (f < fore.size()) t->AddFore(fore[f++]);
        t->Finish();
        t->Pair(truth_, rate_hz_, true);
        t->summary = t->Summary();
        t->external.reset();
        continue;
      }
      tracker::ArmTrack track =
          tracker::RunArmTracker(corrected_[0], corrected_[1], t->cfg->params);
      t->waiting.assign(track.estimates.begin(), track.estimates.end());
      track.estimates = {};
      t->Pair(truth_, rate_hz_, true);
      t->summary = std::move(track);
    }
  }

  void WriteMetrics() {
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    Json& m = run_.metrics;
    m["scenario"] = sc_.name;
    m["scenario_file"] = sc_.file;
    // provenance: enough to run it again from any folder (armsim rerun, render, plot)
    {
      m["scenario_dir"] = sc_.dir;
      m["scenario_yaml"] = sc_.resolved_yaml;
      m["scenario_source"] = sc_.source_text;
      m["scenario_overrides"] = sc_.overrides;
      m["armsim"] = Json{{"version", ArmsimVersion()}, {"git", ArmsimGitDescribe()}};
      m["command_line"] = CommandLine();
    }
    m["scoring"] = Json{{"scored_from_s", ScoredFrom(sc_)}};
    m["description"] = sc_.description;
    m["seed"] = run_.seed;
    m["tracker"] = TrackerBlock(sc_.tracker);
    m["imu"] = Json{{"upper",
                     {{"rate_hz", sc_.upper.rate_hz},
                      {"sensors", sc_.upper.Description()},
                      {"samples", samples_[0]}}},
                    {"fore",
                     {{"rate_hz", sc_.fore.rate_hz},
                      {"sensors", sc_.fore.Description()},
                      {"samples", samples_[1]}}}};
    for (auto [name, imu] : {std::pair{"upper", &sc_.upper}, std::pair{"fore", &sc_.fore}})
      if (!imu->calibration_file.empty())
        m["imu"][name]["calibration_file"] = imu->calibration_file;
    SaturationBlocks(m);
    // a joint-angle file's block: what its samples needed to fit the model's joint ranges
    auto file_block = [&](const JointAnglesMotionSpec& ja) {
      Json clamped = Json::object();
      const auto clamps = JointAngleClamps(p_.model.get(), ja);
      for (int j = 0; j < kArmDof; ++j)
        if (ja.track->has[j])
          clamped[kArmJointNames[j]] =
              Json{{"samples", clamps[j].samples}, {"max_deg", clamps[j].max_deg}};
      return Json{{"kind", "joint_angles"},
                  {"file", ja.track->path},
                  {"file_samples", ja.track->t_s.size()},
                  {"clamped", std::move(clamped)}};
    };
    if (const auto* ja = std::get_if<JointAnglesMotionSpec>(&sc_.motion)) {
      m["motion"] = file_block(*ja);
    } else if (const auto* seq = std::get_if<SequenceMotionSpec>(&sc_.motion)) {
      Json parts = Json::array();
      for (std::size_t k = 0; k < seq->parts.size(); ++k) {
        const auto* part = std::get_if<JointAnglesMotionSpec>(&seq->parts[k]);
        parts.push_back(part ? file_block(*part) : Json{{"kind", seq->kinds[k]}});
      }
      m["motion"] = Json{{"kind", "sequence"}, {"parts", std::move(parts)}};
    }
    for (int unit = 0; unit < 2; ++unit) {  // the injected mounting, segment ← sensor, w ≥ 0
      Eigen::Quaterniond q = p_.q_segment_sensor[unit];
      if (q.w() < 0.0) q.coeffs() = -q.coeffs();
      m["imu"][unit == 0 ? "upper" : "fore"]["mounting_true_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
    }
    // the tracker's own blocks: score (the calibration posture is not scored: warmup_s counts from
    // the motion's own start), then the constraint, alignment, filter and magnetic blocks
    auto blocks = [&](const TrackerRun& t) {
      return t.scorer.Blocks(t.summary, p_.q_segment_sensor[0], p_.q_segment_sensor[1]);
    };
    const Json main_blocks = blocks(*trackers_.front());
    for (auto it = main_blocks.begin(); it != main_blocks.end(); ++it) m[it.key()] = *it;
    std::vector<Json> variant_blocks;  // with options_.variant_metrics, one per compare: entry
    if (!sc_.compare.empty()) {
      // every variant on the very same measured signals (sim/scenario/scenario.h, ComparisonEntry)
      Json rows = Json::array();
      for (std::size_t k = 0; k < sc_.compare.size(); ++k) {
        const TrackerRun& t = *trackers_[k + 1];
        rows.push_back(t.scorer.Row(sc_.compare[k], t.summary));
        if (options_.variant_metrics) variant_blocks.push_back(blocks(t));
      }
      m["comparison"] = rows;
    }
    m["timing"] = Json{{"wall_s", wall_s},
                       {"simulated_s", pb_.simulated_s},
                       {"realtime_factor", wall_s > 0.0 ? pb_.simulated_s / wall_s : 0.0},
                       {"internal_rate_hz", sc_.internal_rate_hz},
                       {"internal_steps", pb_.steps}};
    if (sc_.calibration.enabled) m["calibration"] = calibration_;
    if (!bench_.is_null()) m["bench_calibration"] = bench_;
    run_.failures = CheckExpectations(sc_.expect, m);
    m["expect"] = Json{{"passed", run_.failures.empty()}, {"failures", run_.failures}};
    for (std::size_t k = 0; k < variant_blocks.size(); ++k) {
      // the scenario-level blocks as they are, the tracker's own replaced by the variant's
      Json v;
      for (auto it = m.begin(); it != m.end(); ++it) {
        if (it.key() == "tracker") {
          v["tracker"] = TrackerBlock(sc_.compare[k].tracker);
        } else if (main_blocks.contains(it.key())) {
          if (variant_blocks[k].contains(it.key())) v[it.key()] = variant_blocks[k][it.key()];
        } else if (it.key() != "comparison" && it.key() != "expect") {
          v[it.key()] = *it;
        }
      }
      for (auto it = variant_blocks[k].begin(); it != variant_blocks[k].end(); ++it)
        if (!v.contains(it.key())) v[it.key()] = *it;
      run_.variant_metrics.push_back(std::move(v));
    }
  }

  // the share of each sensor's samples at full scale, and a warning for each that the motion
  // saturated: the tracker then sees a clipped signal, whatever its quality
  void SaturationBlocks(Json& m) {
    static const char* kSensor[3] = {"accel", "gyro", "mag"};
    static const char* kUnit[3] = {"m/s²", "rad/s", "µT"};
    for (int unit = 0; unit < 2; ++unit) {
      const char* name = unit == 0 ? "upper" : "fore";
      const TriadErrors* triad[3] = {&drawn_[unit].acc, &drawn_[unit].gyr, &drawn_[unit].mag};
      Json block = Json::object();
      for (int j = 0; j < 3; ++j) {
        const double share = samples_[unit] == 0 ? 0.0
                                                 : static_cast<double>(saturated_[unit][j]) /
                                                       static_cast<double>(samples_[unit]);
        block[kSensor[j]] = share;
        if (saturated_[unit][j] == 0) continue;
        char line[256];
        std::snprintf(line, sizeof line,
                      "imu.%s.%s (%s) is at full scale (±%.6g %s) on %zu of %zu samples (%.2f %%): "
                      "the motion exceeds its range; choose a wider-range part "
                      "(docs/sensor-models.md, Presets)",
                      name, kSensor[j],
                      (j == 0   ? Imu(unit).accel_preset
                       : j == 1 ? Imu(unit).gyro_preset
                                : Imu(unit).mag_preset)
                          .c_str(),
                      triad[j]->range, kUnit[j], saturated_[unit][j], samples_[unit],
                      100.0 * share);
        run_.warnings.emplace_back(line);
      }
      m["imu"][name]["saturated_fraction"] = std::move(block);
    }
    m["warnings"] = run_.warnings;
  }

  const Scenario& sc_;
  const RunOptions& options_;
  const std::chrono::steady_clock::time_point t0_;
  RunResult run_;
  Prepared p_;
  const double rate_hz_ = sc_.upper.rate_hz;  // the truth's and the estimates' rate
  std::unique_ptr<SensorModel> part_[2];
  ImuErrors drawn_[2];  // each unit's drawn instance (tolerances applied): the calibration's truth
  Json bench_, calibration_;
  std::optional<BenchCalibrationResult> bench_cal_[2];
  std::vector<std::unique_ptr<TrackerRun>> trackers_;  // the scenario's own first, then compare:
  bool any_calibrate_ = false, keep_raw_ = false;
  std::optional<CsvStream> csv_imu_[2], csv_timeseries_;
  std::vector<tracker::ImuSample> fresh_[2];      // each stream's newest samples, not yet taken
  std::vector<tracker::ImuSample> corrected_[2];  // any_calibrate_: what the trackers saw
  std::deque<tracker::ImuSample> upper_waiting_;  // until the forearm has passed its time
  double fore_newest_s_ = -std::numeric_limits<double>::infinity();
  std::size_t samples_[2] = {0, 0};
  std::size_t saturated_[2][3] = {};  // samples at full scale on any axis: acc, gyr, mag
  TruthWindow truth_;
  PlaybackResult pb_;
};

}  // namespace

void CheckScenarioRunnable(const Scenario& scenario, const RunLimits& limits) {
  CheckRunSize(scenario, limits);
  Prepare(scenario, scenario.seed);
  // an external tracker's program must be there (it is not started)
  auto check = [&](const TrackerConfig& t, const std::string& key) {
    if (!t.external) return;
    try {
      ResolveProgram(t.external->command.front(), t.external->scenario_dir);
    } catch (const std::runtime_error& e) {
      throw ScenarioError(scenario.file + ": " + key + ".external.command[0]: " + e.what());
    }
  };
  check(scenario.tracker, "tracker");
  for (std::size_t k = 0; k < scenario.compare.size(); ++k)
    check(scenario.compare[k].tracker, "compare[" + std::to_string(k) + "].tracker");
}

RunResult RunScenario(const Scenario& sc, std::optional<std::uint64_t> seed) {
  RunOptions o;
  o.seed = seed;
  return RunScenario(sc, o);
}

RunResult RunScenario(const Scenario& sc, const RunOptions& options) {
  return ScenarioRun(sc, options).Run();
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

}  // namespace armsim::sim
