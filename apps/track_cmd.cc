#include "track_cmd.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <variant>

#include "cli_checks.h"
#include "exit_codes.h"
#include "sim/calibration/calibration_file.h"
#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/json.h"
#include "sim/io/one_line.h"
#include "sim/track/arm_recording.h"
#include "sim/track/single_imu.h"
#include "tracker/quat_filter.h"
#include "tracker/quat_smoother.h"
#include "tracker/variants.h"

namespace armsim::apps {
namespace {

// "0.012" → 0.012; false for anything that is not one finite number
bool ParseDelay(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return !v.empty() && end == v.c_str() + v.size() && std::isfinite(out);
}

// --mag-delay onto the quat filter's parameters (the value was checked by its option)
void ApplyMagDelay(const std::string& v, tracker::QuatFilterParams& q) {
  double d = 0.0;
  q.estimate_mag_delay = v == "estimate";
  if (!q.estimate_mag_delay && ParseDelay(v, d)) q.mag_delay_s = d;
}

}  // namespace

namespace {

using sim::InputError;
using sim::OutputError;

constexpr std::size_t kProgressRows = 1000000;  // the closing speed line for files this long

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Warn(const std::string& what) {
  std::fprintf(stderr, "armsim track: warning: %s\n", what.c_str());
}

// true when both paths name one existing file (a link, ./x and x, …)
bool SameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

std::string DefaultScorePath(const std::string& out_path) {
  const std::filesystem::path p(out_path);
  return (p.parent_path() / (p.stem().string() + ".score.json")).string();
}

int RunSingle(const TrackCliState& st) {
  std::optional<sim::OrientationReference> ref;
  if (!st.reference_path.empty()) ref = sim::LoadOrientationReference(st.reference_path);
  std::optional<sim::CalibrationFile> cal;
  if (!st.calibration_path.empty()) {
    try {
      cal = sim::LoadCalibrationFile(st.calibration_path);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  sim::SingleImuOptions o;
  o.imu_path = st.imu_path;
  o.out_path = st.out_path;
  o.filter = st.filter.empty() ? DefaultTrackFilter() : st.filter;
  o.enu = st.frame == "enu";
  o.reference = ref ? &*ref : nullptr;
  o.calibration = cal ? &*cal : nullptr;
  o.format = FormatOf(st.time_unit, st.columns);
  tracker::GyroSamplesFromString(st.gyro_samples, o.quat.gyro_samples);  // checked by CLI11
  ApplyMagDelay(st.mag_delay, o.quat);
  o.offline = st.offline;
  tracker::OfflineHeadingFromString(st.offline_heading, o.offline_heading);  // checked by CLI11
  if (o.offline && o.filter != "quat") {
    throw InputError("--offline smooths the quat filter; --filter " + o.filter +
                     " has no offline form");
  }
  if (!st.quiet) {  // a line per million rows on long files
    o.progress = [&](std::size_t rows, double s) {
      std::fprintf(stderr, "armsim track: %s: %zu rows tracked in %.1f s\n", st.imu_path.c_str(),
                   rows, s);
    };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const sim::SingleImuResult res = sim::TrackSingleImu(o);
  for (const std::string& w : res.Warnings(st.imu_path)) Warn(w);
  if (!st.quiet && res.rows >= kProgressRows) {
    const double s = Seconds(t0);
    std::fprintf(stderr, "armsim track: %zu rows read, tracked and written in %.2f s (%.2f M/s)\n",
                 res.rows, s, static_cast<double>(res.rows) / s / 1e6);
  }
  std::printf("%s: %zu samples, %s s at %s Hz, filter %s%s: wrote %s (sensor -> %s)\n",
              st.imu_path.c_str(), res.rows, sim::FormatFixed(res.t_last_s - res.t_first_s).c_str(),
              sim::FormatFixed(res.median_step_s > 0.0 ? 1.0 / res.median_step_s : 0.0).c_str(),
              o.filter.c_str(), o.offline ? " (offline)" : "", st.out_path.c_str(),
              o.enu ? "ENU" : "NED");
  if (!ref) return kOk;

  const sim::BroadScore& score = res.score;
  const std::string json_path =
      st.score_json_path.empty() ? DefaultScorePath(st.out_path) : st.score_json_path;
  sim::WriteFileAtomic(json_path,
                       sim::DumpJson(sim::SingleImuScoreJson(o, res, st.calibration_path)) + "\n");
  std::printf(
      "score against %s (BROAD metric, %zu of %zu movement rows): RMSE total %.3f°, heading "
      "%.3f°, inclination %.3f°\n",
      st.reference_path.c_str(), score.scored, ref->movement, score.Rmse(score.sum_total),
      score.Rmse(score.sum_heading), score.Rmse(score.sum_inclination));
  std::printf("wrote %s\n", json_path.c_str());
  return kOk;
}

// ---- the arm run --------------------------------------------------------------------------------

int RunArm(const TrackCliState& st) {
  for (const auto& [name, v] : {std::pair<const char*, double>{"--upper-length", st.upper_length_m},
                                {"--fore-length", st.fore_length_m}}) {
    if (!(std::isfinite(v) && v > 0.0 && v <= 2.0))
      throw InputError(std::string(name) + " " + sim::FormatNumber(v) + ": must be in (0, 2] m");
  }
  sim::ImuRecording upper = sim::LoadImuRecording(st.upper_path, st.calibration_upper_path,
                                                  FormatOf(st.time_unit, st.columns));
  for (const std::string& w : upper.warnings) Warn(w);
  sim::ImuRecording fore = sim::LoadImuRecording(st.fore_path, st.calibration_fore_path,
                                                 FormatOf(st.time_unit, st.columns));
  for (const std::string& w : fore.warnings) Warn(w);

  // the library's named tracker, without a posture alignment: a user's recording need not
  // start with the calibration posture
  std::optional<tracker::ArmTrackerParams> params = tracker::ArmTrackerVariant(st.variant);
  if (!params) throw InputError("--variant " + st.variant + ": unknown");
  params->geometry.upper_length_m = st.upper_length_m;
  params->geometry.fore_length_m = st.fore_length_m;
  for (tracker::SegmentFilterParams* seg : {&params->upper, &params->fore})
    if (auto* q = std::get_if<tracker::QuatFilterParams>(seg))
      tracker::GyroSamplesFromString(st.gyro_samples, q->gyro_samples),
          ApplyMagDelay(st.mag_delay, *q);
  const std::string path = sim::TrackArmRecording(upper, fore, *params, st.out_path);
  std::printf(
      "arm: %zu upper samples (%s), %zu forearm samples (%s), segments %.3f m + %.3f m, tracker "
      "%s: wrote %s (positions NED, m, relative to the shoulder)\n",
      upper.samples.size(), st.upper_path.c_str(), fore.samples.size(), st.fore_path.c_str(),
      st.upper_length_m, st.fore_length_m, st.variant.c_str(), path.c_str());
  return kOk;
}

bool Given(const CLI::Option* o) { return o != nullptr && o->count() > 0; }

}  // namespace

const char* DefaultTrackFilter() { return "quat"; }

void AddTrackCommand(CLI::App& app, TrackCliState& st) {
  CLI::App* c = app.add_subcommand(
      "track",
      "Run the tracker on real recordings: one IMU's orientation (--imu), optionally scored "
      "against a reference with BROAD's metric, or a two-IMU arm (--upper, --fore)");
  st.command = c;
  c->footer(
      "Input CSV columns by header name: t_s|t (s), gyr_x_radps..|gx,gy,gz (rad/s), "
      "acc_x_mps2..|ax,ay,az (m/s^2), mag_x_uT..|mx,my,mz (uT). NaN/Inf rows are skipped and "
      "flagged; gaps (step > 5 x median) flagged; a gyro in deg/s or an accelerometer in g is "
      "refused. Output flags (bits): 1 input not finite (row "
      "holds the last estimate), 2 gap before this row, 4 not initialised (q = nan), 8 "
      "(re)initialised, 16 accelerometer update skipped, 32 heading update skipped, 64 magnetic "
      "disturbance, 128 at rest, 256 saturated, 512 frozen, 1024 all zero. Exit: 0 ok, 2 bad "
      "input, 3 output not written. See "
      "docs/track.md.\n");
  const std::string one = "One IMU";
  const std::string arm = "Arm (two IMUs)";
  st.opt_imu = c->add_option("--imu", st.imu_path, "IMU CSV of one sensor")->group(one);
  st.opt_frame = c->add_option("--frame", st.frame,
                               "World frame of the output orientation: enu (default) | ned")
                     ->check(CLI::IsMember({"enu", "ned"}))
                     ->group(one);
  st.opt_filter = c->add_option("--filter", st.filter,
                                std::string("quat | euler | euler_paper (default: ") +
                                    DefaultTrackFilter() + ")")
                      ->check(CLI::IsMember(sim::SingleImuFilterNames()))
                      ->group(one);
  st.opt_calibration =
      c->add_option(
           "--calibration", st.calibration_path,
           "Calibration JSON (armsim calibrate): its accelerometer, gyroscope and magnetometer "
           "corrections, those it holds, applied before fusion")
          ->group(one);
  st.opt_reference =
      c->add_option("--reference", st.reference_path,
                    "Reference CSV t,qw,qx,qy,qz,movement (BROAD: sensor -> ENU), one row per "
                    "IMU row at the same times; scores the estimate")
          ->group(one);
  st.opt_score_json = c->add_option("--score-json", st.score_json_path,
                                    "Score JSON (default: <OUT stem>.score.json beside OUT)")
                          ->group(one);
  st.opt_offline =
      c->add_flag("--offline", st.offline,
                  "Smooth the whole recording (quat filter): forward pass, then a "
                  "Rauch-Tung-Striebel backward pass, so every estimate uses the later samples "
                  "too; holds about 0.7 KB per row (docs/track.md)")
          ->group(one);
  st.opt_offline_heading =
      c->add_option("--offline-heading", st.offline_heading,
                    "With --offline: forward (default: the smoothed inclination, the forward "
                    "pass's heading; the magnetometer's heading errors indoors are correlated "
                    "and smoothing moves them) | smoothed (the heading smoothed too)")
          ->check(CLI::IsMember({"forward", "smoothed"}))
          ->group(one);
  st.opt_upper = c->add_option("--upper", st.upper_path, "Upper-arm IMU CSV")->group(arm);
  st.opt_fore = c->add_option("--fore", st.fore_path, "Forearm IMU CSV")->group(arm);
  st.opt_upper_length =
      c->add_option("--upper-length", st.upper_length_m, "Shoulder to elbow, m (default 0.30)")
          ->group(arm);
  st.opt_fore_length =
      c->add_option("--fore-length", st.fore_length_m, "Elbow to wrist, m (default 0.30)")
          ->group(arm);
  st.opt_cal_upper = c->add_option("--calibration-upper", st.calibration_upper_path,
                                   "Accelerometer calibration JSON of the upper-arm IMU")
                         ->group(arm);
  st.opt_cal_fore = c->add_option("--calibration-fore", st.calibration_fore_path,
                                  "Accelerometer calibration JSON of the forearm IMU")
                        ->group(arm);
  st.opt_variant =
      c->add_option("--variant", st.variant,
                    "The arm's tracker, as a scenario's tracker.variant (default armsim): " +
                        tracker::ArmTrackerVariantList() + " (docs/tracker.md)")
          ->check(CLI::IsMember(tracker::ArmTrackerVariantNames()))
          ->group(arm);
  c->add_option("-o,--out", st.out_path,
                "Output: OUT.csv (t_s,qw,qx,qy,qz,flags) with --imu; a folder for arm.csv with "
                "--upper/--fore")
      ->required();
  c->add_option("--gyro-samples", st.gyro_samples,
                "What a gyro sample is, for the quat filter (both modes): interval_mean (default: "
                "the mean rate over the interval ending at its time, as a real part's decimation "
                "filter delivers; the newest sample turns the interval) | instantaneous (the rate "
                "at its time; trapezoidal). EulerKf variants keep their own integration")
      ->check(CLI::IsMember({"interval_mean", "instantaneous"}));
  c->add_option(
       "--mag-delay", st.mag_delay,
       "How far the magnetometer's samples lag the gyro's, for the quat filter (both "
       "modes): a fixed delay in seconds, |d| <= 0.1 (default 0: the field as sampled), or "
       "estimate (from the field's turn against the gyro, tracker/mag_delay.h)")
      ->check([](const std::string& v) {
        double d = 0.0;
        return v == "estimate" || (ParseDelay(v, d) && std::abs(d) <= 0.1)
                   ? std::string()
                   : std::string("must be estimate or a number of seconds in [-0.1, 0.1]");
      });
  c->add_flag("-q,--quiet", st.quiet, "No progress lines on stderr for long files");
  AddTimeUnitOption(c, st.time_unit);
  AddColumnsOption(c, st.columns);
}

int RunTrack(const TrackCliState& st) {
  try {
    const bool single = Given(st.opt_imu);
    const bool arm = Given(st.opt_upper) || Given(st.opt_fore);
    if (single && arm) {
      throw InputError(
          "--imu (one IMU) and --upper/--fore (arm) cannot be combined: give one or the other");
    }
    if (!single && !arm)
      throw InputError("give --imu FILE (one IMU) or --upper FILE --fore FILE (arm)");
    if (single) {
      for (const CLI::Option* o : {st.opt_upper_length, st.opt_fore_length, st.opt_cal_upper,
                                   st.opt_cal_fore, st.opt_variant}) {
        if (Given(o))
          throw InputError(o->get_name() + " is for the arm (--upper/--fore), not --imu");
      }
      if (Given(st.opt_score_json) && !Given(st.opt_reference))
        throw InputError("--score-json needs --reference");
      if (Given(st.opt_offline_heading) && !st.offline)
        throw InputError("--offline-heading needs --offline");
      const std::string score_path =
          st.reference_path.empty()
              ? std::string()
              : (st.score_json_path.empty() ? DefaultScorePath(st.out_path) : st.score_json_path);
      for (const auto& [option, input] :
           {std::pair{"--imu", &st.imu_path}, std::pair{"--reference", &st.reference_path},
            std::pair{"--calibration", &st.calibration_path}}) {
        for (const auto& [output, path] :
             {std::pair{"-o", &st.out_path}, std::pair{"--score-json", &score_path}}) {
          if (SameFile(*input, *path)) {
            throw InputError(std::string(output) + " " + *path + ": is the " + option +
                             " input; an output never replaces an input (choose another file)");
          }
        }
      }
      return RunSingle(st);
    }
    if (!Given(st.opt_upper) || !Given(st.opt_fore))
      throw InputError("the arm needs both --upper FILE and --fore FILE");
    for (const CLI::Option* o : {st.opt_frame, st.opt_filter, st.opt_reference, st.opt_score_json,
                                 st.opt_offline, st.opt_offline_heading}) {
      if (Given(o)) {
        throw InputError(
            o->get_name() +
            " is for --imu; the arm (--upper/--fore) runs tracker::TrackArm and writes "
            "NED");
      }
    }
    if (Given(st.opt_calibration)) {
      throw InputError(
          "--calibration is for --imu; give the arm's IMUs --calibration-upper and "
          "--calibration-fore");
    }
    const std::string arm_csv = (std::filesystem::path(st.out_path) / "arm.csv").string();
    for (const auto& [option, input] :
         {std::pair{"--upper", &st.upper_path}, std::pair{"--fore", &st.fore_path},
          std::pair{"--calibration-upper", &st.calibration_upper_path},
          std::pair{"--calibration-fore", &st.calibration_fore_path}}) {
      if (SameFile(*input, arm_csv)) {
        throw InputError("-o " + st.out_path + ": its arm.csv is the " + option +
                         " input; an output never replaces an input (choose another folder)");
      }
    }
    return RunArm(st);
  } catch (const InputError& e) {
    std::fprintf(stderr, "armsim track: error: %s\n", e.what());
    return kBadInput;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "armsim track: error: %s\n", e.what());
    return kOutputFailed;
  }
}

}  // namespace armsim::apps
