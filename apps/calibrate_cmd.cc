#include "calibrate_cmd.h"

#include <cstdio>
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
      ->check(CLI::IsMember({"lm", "acor", "aco_paper"}));
  c->add_option("--objective", st.objective, "signed | abs | squared (default: the solver's)")
      ->check(CLI::IsMember({"signed", "abs", "squared"}));
  c->add_option("--parameterisation", st.parameterisation,
                "full12 | upper9 (default: the solver's)")
      ->check(CLI::IsMember({"full12", "upper9"}));
  c->add_option("--folds", st.folds, "k of the k-fold held-out evaluation")
      ->check(CLI::Range(2, 50));
  c->add_option("--bootstrap", st.bootstrap,
                "Resamples of the poses refitted for the parameters' uncertainty (default 200; "
                "0: none): σ of the upper-triangular correction and the bias in the JSON's "
                "uncertainty block")
      ->check(CLI::Range(0, 10000));
  c->add_option("--window-s", st.window_s, "Static detector: moving-variance window, s");
  c->add_option("--acc-noise", st.acc_noise_mps2,
                "Static detector: accelerometer σ per sample, m/s²");
  c->add_option("--threshold-factor", st.threshold_factor,
                "Static detector: variance threshold factor");
  c->add_option("--min-interval-s", st.min_interval_s, "Static detector: shortest pose, s");
  c->add_option("--seed", st.seed, "Seed of the random solvers (acor, aco_paper)")
      ->check(SeedValidator());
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
    // the option values were checked by CLI11 against the names FromString knows
    tracker::CalibObjective o{};
    if (tracker::FromString(st.objective, o)) cfg.objective = o;
    tracker::CalibParameterisation p{};
    if (tracker::FromString(st.parameterisation, p)) cfg.parameterisation = p;
    cfg.detector.window_s = st.window_s;
    cfg.detector.acc_noise_mps2 = st.acc_noise_mps2;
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
      hint = " (no static pose found with a " + sim::FormatNumber(st.window_s, "%g") +
             " s window, shortest pose " + sim::FormatNumber(st.min_interval_s, "%g") +
             " s, accelerometer σ " + sim::FormatNumber(st.acc_noise_mps2, "%g") +
             " m/s²: for shorter holds or a noisier part give --window-s, --min-interval-s, "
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
  if (!fitted) {  // diverged: the solver's failure, not the input's
    std::printf("no calibration written\n");
    return kNoCalibration;
  }
  std::printf("wrote %s\n", out.c_str());
  return kOk;
}

}  // namespace armsim::apps
