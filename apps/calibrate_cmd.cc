#include "calibrate_cmd.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>

#include "cli_checks.h"
#include "exit_codes.h"
#include "sim/calibration/calibration_run.h"
#include "sim/io/atomic_file.h"
#include "sim/io/file_names.h"
#include "sim/io/json.h"
#include "sim/io/one_line.h"
#include "tracker/param_error.h"

namespace armsim::apps {
namespace fs = std::filesystem;

void AddCalibrateCommand(CLI::App& app, CalibrateCliState& st) {
  CLI::App* c = app.add_subcommand(
      "calibrate",
      "Fit the accelerometer error model (K, b; the paper's eqs. 3-6) to the static poses of a "
      "recording and write it as JSON");
  st.command = c;
  c->add_option("csv", st.csv_path, "IMU CSV (armsim's header or t,gx,gy,gz,ax,ay,az[,mx,my,mz])")
      ->required();
  c->add_option("-o,--out", st.out_path, "Calibration JSON (default: <csv stem>_cal.json)");
  c->add_option("--solver", st.solver, "lm | acor | aco_paper")
      ->check(CLI::IsMember({"lm", "acor", "aco_paper"}))
      ->capture_default_str();
  c->add_option("--objective", st.objective, "signed | abs | squared (default: the solver's)")
      ->check(CLI::IsMember({"signed", "abs", "squared"}));
  c->add_option("--parameterisation", st.parameterisation,
                "full12 | upper9 (default: the solver's)")
      ->check(CLI::IsMember({"full12", "upper9"}));
  c->add_option("--folds", st.folds, "k of the k-fold held-out evaluation")
      ->check(CLI::Range(2, 50))
      ->capture_default_str();
  c->add_option("--bootstrap", st.bootstrap,
                "Resamples of the poses refitted for the parameters' uncertainty (0: none): σ "
                "of the upper-triangular correction and the bias in the JSON's uncertainty "
                "block")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  c->add_option("--window-s", st.window_s, "Static detector: moving-variance window, s")
      ->capture_default_str();
  c->add_option("--acc-noise", st.acc_noise,
                "Static detector: accelerometer σ per sample, m/s², or rest (default: measured "
                "on the recording's first --init-s seconds, which must be at rest, with the "
                "quantisation a pose can add)")
      ->check([](const std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        return v == "rest" ||
                       (!v.empty() && end == v.c_str() + v.size() && x > 0.0 && std::isfinite(x))
                   ? std::string()
                   : std::string("must be rest or a number of m/s² > 0");
      })
      ->capture_default_str();
  c->add_option("--init-s", st.init_s,
                "With --acc-noise rest: the initial rest the noise is measured on, s (at least 10 "
                "samples)")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  c->add_option("--threshold-factor", st.threshold_factor,
                "Static detector: static while the moving variance <= factor x 3 sigma^2")
      ->capture_default_str();
  c->add_option("--min-interval-s", st.min_interval_s, "Static detector: shortest pose, s")
      ->capture_default_str();
  c->add_option("--sensor", st.sensors,
                "Sensors to calibrate, comma-separated: accel (always: the others are expressed "
                "in its frame), gyro (offset from the initial rest, scale and misalignment from "
                "the moves between the poses), mag (hard and soft iron, and the rotation into the "
                "accelerometer's frame); default: all the recording has")
      ->delimiter(',')
      ->check(CLI::IsMember({"accel", "gyro", "mag"}));
  c->add_option("--gyro-bias", st.gyro_bias,
                "The gyro's offset during each move of its fit: adjacent_holds (the mean rate of "
                "the two poses the move joins, which follows a drifting offset) or initial_rest "
                "(IMU-TK's); the calibration's offset is the initial rest's either way")
      ->check(CLI::IsMember({"adjacent_holds", "initial_rest"}))
      ->capture_default_str();
  c->add_option("--seed", st.seed, "Seed of the random solvers (acor, aco_paper)")
      ->check(SeedValidator())
      ->capture_default_str();
  AddTimeUnitOption(c, st.time_unit);
  AddColumnsOption(c, st.columns);
}

int RunCalibrate(const CalibrateCliState& st) {
  // the default file goes beside the input, which a stream (/dev/stdin, a pipe) has not
  std::error_code ec;
  if (st.out_path.empty() && fs::exists(st.csv_path, ec) &&
      !sim::CanPlaceOutputBeside(st.csv_path)) {
    std::fprintf(stderr,
                 "armsim calibrate: error: %s: not a regular file, so there is no folder beside "
                 "it for the calibration: give -o FILE\n",
                 st.csv_path.c_str());
    return kBadInput;
  }
  sim::Json j;
  try {
    sim::CalibrationConfig cfg;
    cfg.enabled = true;
    cfg.solver = st.solver;
    cfg.folds = st.folds;
    cfg.bootstrap = st.bootstrap;
    const auto named = [&](const char* s) {
      return std::find(st.sensors.begin(), st.sensors.end(), s) != st.sensors.end();
    };
    cfg.gyro = st.sensors.empty() || named("gyro");
    cfg.mag = st.sensors.empty() || named("mag");
    cfg.mag_required = named("mag");
    sim::FromString(st.gyro_bias, cfg.gyro_move_bias);  // checked above
    // the option values were checked by CLI11 against the names FromString knows
    tracker::CalibObjective o{};
    if (tracker::FromString(st.objective, o)) cfg.objective = o;
    tracker::CalibParameterisation p{};
    if (tracker::FromString(st.parameterisation, p)) cfg.parameterisation = p;
    cfg.detector.window_s = st.window_s;
    if (st.acc_noise == "rest")
      cfg.noise_from_rest_s = st.init_s;  // the detector's σ is measured there
    else
      cfg.detector.acc_noise_mps2 = std::strtod(st.acc_noise.c_str(), nullptr);  // checked above
    cfg.detector.threshold_factor = st.threshold_factor;
    cfg.detector.min_interval_s = st.min_interval_s;
    cfg.Validate();  // the same rules as a scenario's calibration: block
    j = sim::CalibrateRecording(st.csv_path, cfg, st.seed, FormatOf(st.time_unit, st.columns));
  } catch (const tracker::ParamError& e) {
    // the fields' options, not the structs' names (the command line is what the user wrote)
    static const std::map<std::string, std::string> kOption = {
        {"detector.window_s", "--window-s"},
        {"detector.acc_noise_mps2", "--acc-noise"},
        {"detector.threshold_factor", "--threshold-factor"},
        {"detector.min_interval_s", "--min-interval-s"},
        {"folds", "--folds"},
        {"noise_from_rest_s", "--init-s"},
        {"bootstrap", "--bootstrap"},
        {"solver", "--solver"},
        {"objective", "--objective"},
        {"parameterisation", "--parameterisation"}};
    const auto it = kOption.find(e.field());
    std::string what = it != kOption.end() ? it->second : e.field();
    what += ' ';
    what += e.requirement();
    if (e.got()) what += " (got " + sim::FormatNumber(*e.got(), "%.6g") + ")";
    std::fprintf(stderr, "armsim calibrate: error: %s\n", what.c_str());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armsim calibrate: error: %s\n", e.what());
    return kBadInput;
  }
  for (const auto& w : j["warnings"])
    std::fprintf(stderr, "armsim calibrate: warning: %s\n", w.get<std::string>().c_str());
  const std::size_t samples = j["samples"].get<std::size_t>();
  const std::string status = j.value("status", "unknown");
  const int poses = j.value("poses", 0);
  const std::string message = j.value("message", std::string());
  // too few or too similar poses: the recording cannot determine a calibration, which is the
  // input's fault (exit 2, one line); nothing is written, so no file looks like a result.
  if (status == "ill_conditioned") {
    std::string hint;
    if (poses == 0) {
      const sim::Json& d = j["detector"];
      hint = " (no static pose found with a " + sim::FormatNumber(st.window_s, "%g") +
             " s window, shortest pose " + sim::FormatNumber(st.min_interval_s, "%g") +
             " s, accelerometer σ " + sim::FormatNumber(d.value("acc_noise_mps2", 0.0), "%.3g") +
             " m/s² (" + d.value("acc_noise_from", std::string()) +
             "): for shorter holds or a noisier part give --window-s, --min-interval-s, "
             "--acc-noise)";
    }
    std::fprintf(stderr,
                 "armsim calibrate: error: %s: %zu samples, %d static poses: %s%s; no calibration "
                 "written\n",
                 st.csv_path.c_str(), samples, poses, message.c_str(), hint.c_str());
    return kBadInput;
  }
  const bool fitted = status == "converged" || status == "iteration_cap" || status == "stalled";
  const std::string out = st.out_path.empty()
                              ? (fs::path(st.csv_path).parent_path() /
                                 (fs::path(st.csv_path).stem().string() + "_cal.json"))
                                    .string()
                              : st.out_path;
  if (fitted) {
    try {
      sim::WriteFileAtomic(out, sim::DumpJson(j) + "\n");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "armsim calibrate: error: %s\n", e.what());
      return kOutputFailed;
    }
  }
  std::printf("%s: %zu samples, %d static poses, solver %s: %s\n", st.csv_path.c_str(), samples,
              poses, st.solver.c_str(), status.c_str());
  if (j.contains("raw") && j.contains("corrected")) {
    std::printf("  |a| raw mean %.4f g std %.4f g -> corrected mean %.4f g std %.4f g",
                j["raw"]["mean_g"].get<double>(), j["raw"]["std_g"].get<double>(),
                j["corrected"]["mean_g"].get<double>(), j["corrected"]["std_g"].get<double>());
    if (j.contains("heldout") && j["heldout"].contains("std_g"))
      std::printf(" (held-out %.4f g)", j["heldout"]["std_g"].get<double>());
    std::printf("\n");
  }
  if (!message.empty()) std::printf("  %s\n", message.c_str());
  if (j.contains("gyro")) {
    const sim::Json& g = j["gyro"];
    if (g.contains("T")) {
      std::printf(
          "  gyro: offset from the rest at %.1f-%.1f s; T from %d moves (offset during each: "
          "%s): gravity after a move raw %.3f° -> fitted %.3f° RMS",
          g["bias_from"]["t_begin_s"].get<double>(), g["bias_from"]["t_end_s"].get<double>(),
          g["moves_used"].get<int>(), g["bias_during_moves"].get<std::string>().c_str(),
          g["angle_error_deg"]["raw"]["rms_deg"].get<double>(),
          g["angle_error_deg"]["fitted"]["rms_deg"].get<double>());
      if (g["heldout"].contains("rms_deg"))
        std::printf(" (held-out %.3f°)", g["heldout"]["rms_deg"].get<double>());
      std::printf("\n");
    } else {
      std::printf("  gyro: not calibrated (%s): %s\n", g.value("status", "").c_str(),
                  g.value("message", "").c_str());
    }
  }
  if (j.contains("mag")) {
    const sim::Json& m = j["mag"];
    if (m.contains("K")) {
      std::printf("  mag: |m|/%.4g raw std %.4f -> corrected std %.4f", m["norm"].get<double>(),
                  m["raw"]["std"].get<double>(), m["corrected"]["std"].get<double>());
      if (m["heldout"].contains("std"))
        std::printf(" (held-out %.4f)", m["heldout"]["std"].get<double>());
      const sim::Json& a = m["alignment"];
      if (a.contains("R_A_M"))
        std::printf("; into the accelerometer's frame %.3f° (dip %.2f°, %d poses)",
                    a["angle_deg"].get<double>(), a["dip_deg"].get<double>(),
                    a["poses"].get<int>());
      else
        std::printf("; not aligned to the accelerometer (%s): %s", a.value("status", "").c_str(),
                    a.value("message", "").c_str());
      std::printf("\n");
    } else {
      std::printf("  mag: not calibrated (%s): %s\n", m.value("status", "").c_str(),
                  m.value("message", "").c_str());
    }
  }
  if (!fitted) {  // diverged: the solver's failure, not the input's
    std::printf("no calibration written\n");
    return kNoCalibration;
  }
  std::printf("wrote %s\n", out.c_str());
  return kOk;
}

}  // namespace armsim::apps
