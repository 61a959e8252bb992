#include "sim/track/single_imu.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "sim/calibration/calibration_run.h"
#include "sim/io/atomic_file.h"
#include "sim/io/csv_format.h"
#include "sim/io/errors.h"
#include "sim/model/frames.h"
#include "tracker/euler_kf.h"
#include "tracker/quat_filter.h"
#include "tracker/quat_smoother.h"
#include "tracker/rotation.h"
#include "tracker/sample_health.h"

namespace armsim::sim {
namespace {

using tracker::ImuSample;

constexpr double kGravity_mps2 = kStandardGravity_mps2;  // calibrations are in g
constexpr double kReferenceTimeTol_s = 1e-6;    // reference and IMU rows pair at equal times
constexpr std::size_t kProgressRows = 1000000;  // a progress call per this many rows

std::uint64_t AccUpdates(const tracker::EulerKfState& s) { return s.tilt_updates; }
unsigned FilterFlags(const tracker::EulerKfState&) { return 0u; }
std::uint64_t AccUpdates(const tracker::QuatFilterState& s) { return s.acc_updates; }
void MagDelayOf(const tracker::EulerKf&, SingleImuResult&) {}
void MagDelayOf(const tracker::QuatFilter& f, SingleImuResult& r) {
  const bool estimated = f.params().estimate_mag_delay && f.params().use_mag;
  r.mag_delay_s = estimated ? f.state().mag_delay.delay_s() : f.params().mag_delay_s;
  r.mag_delay_sd_s = estimated ? f.state().mag_delay.sd_s() : 0.0;
}
unsigned FilterFlags(const tracker::QuatFilterState& s) {
  return (s.mag_disturbed ? kFlagMagDisturbed : 0u) | (s.at_rest ? kFlagAtRest : 0u);
}

struct Pass {
  SingleImuResult result;
  bool gaps_consistent = true;  // false: the early estimate of the median misjudged a step
};

// One pass over the recording. Gaps are judged against the median of the first kBlockRows steps
// (the first rows wait for it) or `known_median_s` when given; if the final median would have
// judged any step differently, the pass says so and its output is dropped.
template <class Filter>
Pass TrackPass(Filter& filter, const SingleImuOptions& o, double known_median_s) {
  constexpr std::size_t kBlockRows = 4096;
  constexpr std::size_t kMaxRow = 6 * (kMaxCsvField + 1);
  Pass pass;
  SingleImuResult& res = pass.result;
  const OrientationReference* ref = o.reference;
  AtomicFileWriter out(o.out_path);
  out.Write("t_s,qw,qx,qy,qz,flags\n");

  const double max_gap_s = filter.params().max_gap_s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Quaterniond q_nan(nan, nan, nan, nan);
  const auto& state = filter.state();
  double gap_limit_s = known_median_s > 0.0 ? kGapFactor * known_median_s : 0.0;
  bool have_limit = known_median_s > 0.0;
  std::size_t row = 0;
  double prev_t = 0.0;

  // one output row: scored against the reference row of the same index, then formatted
  std::size_t emitted = 0;
  auto emit = [&](double t_s, const Eigen::Quaterniond* q_ned, unsigned flags, std::size_t line) {
    Eigen::Quaterniond q_enu = q_nan, q_out = q_nan;
    if (q_ned != nullptr) {
      q_enu = QuatEnuFromNed() * *q_ned;
      q_out = o.enu ? q_enu : *q_ned;
    }
    if (ref != nullptr && emitted < ref->csv.rows.size()) {
      const ReferenceRow& r = ref->csv.rows[emitted];
      if (!(std::abs(r.t_s - t_s) <= kReferenceTimeTol_s)) {
        throw InputError(ref->path + ":" + std::to_string(ref->csv.lines[emitted]) + ": time " +
                         FormatDouble(r.t_s) + " s differs from " + o.imu_path + ":" +
                         std::to_string(line) + "'s " + FormatDouble(t_s) +
                         " s: the reference needs one row per IMU row, at the same times (±1 µs)");
      }
      if (r.movement && !std::isnan(ref->q[emitted].w())) {
        if (q_ned == nullptr) {
          ++res.score.no_estimate;
        } else {
          const tracker::OrientationError e = tracker::ErrorBetween(q_enu, ref->q[emitted]);
          ++res.score.scored;
          res.score.sum_total += e.total_rad * e.total_rad;
          res.score.sum_heading += e.heading_rad * e.heading_rad;
          res.score.sum_inclination += e.inclination_rad * e.inclination_rad;
        }
      }
    }
    char* p = out.Reserve(kMaxRow);
    p = WriteShortest(p, t_s);
    p = WriteQuatWxyz(p, q_out);
    *p++ = ',';
    p = std::to_chars(p, p + 4, flags).ptr;
    *p++ = '\n';
    out.Advance(p);
    ++emitted;
  };

  // offline (QuatFilter only): every accepted sample's step is kept and the rows wait for the
  // backward pass; `step` is the index in filter_steps of the row's estimate (−1: none yet).
  constexpr bool kSmoothable = std::is_same_v<Filter, tracker::QuatFilter>;
  struct HeldRow {
    double t_s;
    unsigned flags;
    std::size_t line;
    std::ptrdiff_t step;
  };
  std::vector<HeldRow> held;
  std::vector<tracker::QuatFilterStep> filter_steps;

  tracker::SampleHealth health;
  auto track = [&](ImuSample s, std::size_t line) {
    unsigned flags = res.faults.Add(health.Check(s), line);
    if (row > 0 && s.t_s - prev_t > gap_limit_s) {
      flags |= kFlagGap;
      res.gaps.Add(s.t_s - prev_t, line);
    }
    prev_t = s.t_s;
    if (o.calibration != nullptr) o.calibration->Correct(s, kGravity_mps2);
    const std::uint64_t accepted0 = state.samples, acc0 = AccUpdates(state),
                        head0 = state.heading_updates;
    const bool was_initialised = state.initialised;
    const double t_prev = state.t_s;
    if constexpr (kSmoothable) {
      if (o.offline) {
        filter_steps.emplace_back();  // filled in place: a step is 0.7 KB
        if (!filter.Update(s, filter_steps.back())) filter_steps.pop_back();
      } else {
        filter.Update(s);
      }
    } else {
      filter.Update(s);
    }
    if (state.samples == accepted0) {
      flags |= kFlagNotFinite;
    } else {
      if (!was_initialised || s.t_s - t_prev > max_gap_s) {
        flags |= kFlagInitialised;
      } else {
        if (AccUpdates(state) == acc0) flags |= kFlagAccSkipped;
        if (state.heading_updates == head0) flags |= kFlagHeadingSkipped;
      }
      flags |= FilterFlags(state);
    }
    if (!state.initialised) flags |= kFlagNotInitialised;
    if (kSmoothable && o.offline) {
      held.push_back({s.t_s, flags, line, static_cast<std::ptrdiff_t>(filter_steps.size()) - 1});
    } else {
      const Eigen::Quaterniond q_ned = filter.q_world_sensor();
      emit(s.t_s, state.initialised ? &q_ned : nullptr, flags, line);
    }
    ++row;
  };

  ImuUnitsCheck units(o.imu_path, &res.report.short_names);
  std::vector<double> steps;  // every time step, for the median
  // rows are parsed a block at a time, then tracked: two tight loops run faster than one that
  // interleaves parser, filter and formatter (and the first block waits for the gap limit)
  std::vector<std::pair<ImuSample, std::size_t>> block;
  block.reserve(kBlockRows);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next_progress = kProgressRows;
  double last_t = 0.0;
  const auto release_block = [&] {
    if (!have_limit) {
      std::vector<double> first = steps;
      gap_limit_s = kGapFactor * MedianInPlace(first);
      have_limit = true;
    }
    for (const auto& [s, line] : block) track(s, line);
    block.clear();
    if (o.progress && row >= next_progress) {
      o.progress(row, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      next_progress += kProgressRows;
    }
  };
  try {
    ForEachImuSample(
        o.imu_path, TrackedRecordingCsvOptions(o.format), &res.report,
        [&](const ImuSample& s, std::size_t line) {
          units.Add(s, line);
          if (res.rows++ == 0)
            res.t_first_s = s.t_s;
          else
            steps.push_back(s.t_s - last_t);
          last_t = s.t_s;
          block.emplace_back(s, line);
          if (block.size() == kBlockRows) release_block();
        },
        [&](std::size_t rows) {  // address space only: untouched pages cost nothing
          steps.reserve(rows);
          AdviseHugePages(steps.data(), rows * sizeof(double));
          if (kSmoothable && o.offline) {
            held.reserve(rows);
            filter_steps.reserve(rows);
            AdviseHugePages(filter_steps.data(), rows * sizeof(tracker::QuatFilterStep));
          }
          units.Reserve(rows);
        });
  } catch (const InputError&) {
    throw;
  } catch (const OutputError&) {
    throw;
  } catch (const std::runtime_error& e) {  // the reader's "FILE:LINE: column 'x': what"
    throw InputError(e.what());
  }
  release_block();
  res.t_last_s = last_t;
  try {
    units.Finish();
  } catch (const ImuUnitsError& e) {
    throw InputError(e.what());
  }
  CheckSomeFinite(o.imu_path, res.report, res.rows);
  if (ref != nullptr && ref->csv.rows.size() != res.rows) {
    throw InputError(ref->path + ": " + std::to_string(ref->csv.rows.size()) + " rows, but " +
                     o.imu_path + " has " + std::to_string(res.rows) +
                     ": the reference needs one row per IMU row, at the same times");
  }

  // the median of every step: does it judge the same steps as gaps? (a question of counts, so
  // the order nth_element leaves does not matter)
  res.median_step_s = MedianInPlace(steps);
  CheckPlausibleStep(o.imu_path, res.median_step_s,
                     o.format.time_unit_s);  // before OUT.csv is kept
  const double limit = kGapFactor * res.median_step_s;
  const double lo = std::min(limit, gap_limit_s), hi = std::max(limit, gap_limit_s);
  pass.gaps_consistent =
      std::none_of(steps.begin(), steps.end(), [&](double dt) { return dt > lo && !(dt > hi); });
  if (!pass.gaps_consistent) return pass;  // the output is dropped; run again with the median
  if constexpr (kSmoothable) {
    if (o.offline) {
      tracker::SmoothSteps(filter_steps, filter.params().estimate_gyro_bias, o.offline_heading);
      for (const HeldRow& h : held) {
        const auto i = static_cast<std::size_t>(h.step);
        emit(h.t_s, h.step >= 0 ? &filter_steps[i].q : nullptr, h.flags, h.line);
      }
    }
  }
  out.Commit();
  res.bytes = out.bytes();
  MagDelayOf(filter, res);
  return pass;
}

template <class Filter>
SingleImuResult TrackExact(const Filter& prototype, const SingleImuOptions& o) {
  Filter filter = prototype;
  Pass pass = TrackPass(filter, o, 0.0);
  if (pass.gaps_consistent) return pass.result;
  Filter again = prototype;  // rare: the first rows' rate was not the recording's
  return TrackPass(again, o, pass.result.median_step_s).result;
}

}  // namespace

OrientationReference LoadOrientationReference(const std::string& path) {
  OrientationReference ref;
  ref.path = path;
  try {
    ref.csv = ReadReferenceCsv(path);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const auto& rows = ref.csv.rows;
  ref.q.resize(rows.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Quaterniond q = tracker::QuatFromWxyz(rows[i].wxyz);
    const double norm = q.norm();
    const bool usable = std::isfinite(norm) && norm > 0.5 && norm < 1.5;
    ref.q[i] =
        usable ? Eigen::Quaterniond(q.coeffs() / norm) : Eigen::Quaterniond(nan, nan, nan, nan);
    if (rows[i].movement) {
      ++ref.movement;
      if (usable) ++ref.scorable;
    }
  }
  if (ref.scorable == 0) {
    throw InputError(path + ": no row with movement = 1 and a finite quaternion (" +
                     std::to_string(ref.movement) + " with movement = 1): nothing to score");
  }
  return ref;
}

double BroadScore::Rmse(double sum_rad2) const {
  return scored > 0 ? std::sqrt(sum_rad2 / static_cast<double>(scored)) * tracker::kDegPerRad
                    : std::numeric_limits<double>::quiet_NaN();  // null in the JSON
}

const std::vector<std::string>& SingleImuFilterNames() {
  static const std::vector<std::string> kNames = {"quat", "euler", "euler_paper"};
  return kNames;
}

std::vector<std::string> SingleImuResult::Warnings(const std::string& path) const {
  std::vector<std::string> out;
  for (std::string w : {NonFiniteWarning(path, report), GapWarning(path, gaps, median_step_s)})
    if (!w.empty()) out.push_back(std::move(w));
  for (std::string& w : FaultWarnings(path, faults)) out.push_back(std::move(w));
  return out;
}

SingleImuResult TrackSingleImu(const SingleImuOptions& o) {
  if (o.filter == "euler" || o.filter == "euler_paper") {
    tracker::EulerKfParams params;
    if (o.filter == "euler_paper") {
      params.heading = tracker::HeadingMode::kPaper;
      params.integration = tracker::GyroIntegration::kFirstOrder;
    }
    return TrackExact(tracker::EulerKf(params), o);
  }
  if (o.filter == "quat") return TrackExact(tracker::QuatFilter(o.quat), o);
  throw InputError("--filter " + o.filter + ": unknown (known: quat, euler, euler_paper)");
}

nlohmann::json SingleImuScoreJson(const SingleImuOptions& o, const SingleImuResult& res,
                                  const std::string& calibration_path) {
  const BroadScore& score = res.score;
  nlohmann::json j;
  j["imu"] = o.imu_path;
  j["reference"] = o.reference != nullptr ? o.reference->path : std::string();
  j["filter"] = o.filter;
  if (o.filter == "quat") {
    j["gyro_samples"] = tracker::GyroSamplesName(o.quat.gyro_samples);
    j["mag_delay_s"] = res.mag_delay_s;
    j["mag_delay_sd_s"] = res.mag_delay_sd_s;
    j["mag_delay_estimated"] = o.quat.estimate_mag_delay && o.quat.use_mag;
    j["offline"] = o.offline;
    j["offline_heading"] = o.offline
                               ? nlohmann::json(tracker::OfflineHeadingName(o.offline_heading))
                               : nlohmann::json();
  }
  j["calibration"] = calibration_path.empty() ? nlohmann::json() : nlohmann::json(calibration_path);
  j["metric"] =
      "BROAD (Laidig et al. 2021): q_err = q_est * q_ref^-1 in ENU; total = 2 acos|w|, heading = "
      "2 atan(|z|/|w|), inclination = 2 acos sqrt(w^2 + z^2); RMSE over rows with movement = 1 "
      "and a reference";
  j["samples"] = res.rows;
  j["movement_samples"] = o.reference != nullptr ? o.reference->movement : 0;
  j["reference_missing"] =
      o.reference != nullptr ? o.reference->movement - o.reference->scorable : 0;
  j["no_estimate"] = score.no_estimate;
  j["scored_samples"] = score.scored;
  j["rmse_deg"] = {{"total", score.Rmse(score.sum_total)},
                   {"heading", score.Rmse(score.sum_heading)},
                   {"inclination", score.Rmse(score.sum_inclination)}};
  return j;
}

}  // namespace armsim::sim
