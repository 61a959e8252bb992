#include "allan_cmd.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "cli_checks.h"
#include "exit_codes.h"
#include "render/allan_plot.h"
#include "sim/analysis/allan_report.h"
#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/file_names.h"
#include "sim/io/one_line.h"

namespace armsim::apps {

namespace {

namespace fs = std::filesystem;
using sim::AllanAxis;
using sim::AllanResult;

constexpr double kDegPerRad = 57.29577951308232;
constexpr double kStandardGravity_mps2 = 9.80665;

void PrintSummary(const AllanResult& r, const std::string& out_dir,
                  const std::vector<std::string>& plots) {
  const auto& c0 = r.axes.front().curve;
  std::printf("%s: %zu samples at %s Hz (%s s); %zu tau from %s s to %s s\n", r.input_path.c_str(),
              r.n_samples, sim::FormatNumber(r.rate_hz, "%.6g").c_str(),
              sim::FormatFixed(r.duration_s).c_str(), c0.tau_s.size(),
              c0.tau_s.empty() ? "-" : sim::FormatNumber(c0.tau_s.front()).c_str(),
              c0.tau_s.empty() ? "-" : sim::FormatNumber(c0.tau_s.back()).c_str());
  std::printf("%-6s %-11s %-11s %-9s %-11s| %-13s %s\n", "axis", "N [u/rtHz]", "B [u]", "tau_B [s]",
              "K [u/rts]", "N", "B");
  for (const AllanAxis& a : r.axes) {
    const sim::AllanFit& f = a.fit;
    const bool gyr = a.unit == "radps";
    const std::string n =
        sim::FormatNumber(f.white_density, "%.3e") + (f.white_density_is_bound ? "*" : "");
    const std::string b =
        sim::FormatNumber(f.bias_instability, "%.3e") + (f.bias_instability_is_bound ? "*" : "");
    const std::string k = f.random_walk_points > 0 ? sim::FormatNumber(f.random_walk, "%.3e") : "-";
    const std::string n_conv =
        gyr ? sim::FormatNumber(f.white_density * kDegPerRad * 60.0) + " deg/rth"
            : sim::FormatNumber(f.white_density * 60.0) + " m/s/rth";
    const std::string b_conv =
        gyr ? sim::FormatNumber(f.bias_instability * kDegPerRad * 3600.0) + " deg/h"
            : sim::FormatNumber(f.bias_instability / kStandardGravity_mps2 * 1e3) + " mg";
    std::printf("%-6s %-11s %-11s %-9s %-11s| %-13s %s\n", a.name.c_str(), n.c_str(), b.c_str(),
                sim::FormatNumber(f.bias_instability_tau_s, "%.3g").c_str(), k.c_str(),
                n_conv.c_str(), b_conv.c_str());
  }
  std::printf("u = rad/s (gyr), m/s^2 (acc); * upper bound; - random walk not resolved\n");
  for (const std::string& note : r.notes) std::printf("note: %s\n", note.c_str());
  std::string files = "allan.csv, allan_fit.json";
  for (const std::string& p : plots) files += ", " + fs::path(p).filename().string();
  std::printf("results in %s/ (%s)\n", out_dir.c_str(), files.c_str());
}

}  // namespace

void AddAllanCommand(CLI::App& app, AllanCliState& state) {
  CLI::App* cmd = app.add_subcommand(
      "allan",
      "Allan deviation of an IMU recording: per gyro and accelerometer axis, the overlapping "
      "Allan deviation and its IEEE 952 noise coefficients (white noise N, bias instability B, "
      "random walk K)");
  cmd->add_option("csv", state.csv_path,
                  "IMU CSV: t_s,gyr_x_radps,...,acc_z_mps2[,mag_*] or t,gx,...,az[,mx,my,mz] "
                  "(s, rad/s, m/s^2)")
      ->required();
  cmd->add_option("-o,--out", state.out_dir,
                  "Results folder (default: <csv folder>/<csv stem>_allan)");
  // checked in RunAllan (CLI::PositiveNumber's message prints DBL_MAX in full)
  cmd->add_option("--rate", state.rate_hz, "Sample rate, Hz > 0 (default: 1 / median time step)");
  cmd->add_option("--points-per-decade", state.points_per_decade, "tau points per decade")
      ->check(CLI::Range(1, 100));
  cmd->add_flag("-q,--quiet", state.quiet, "No progress on stderr");
  AddTimeUnitOption(cmd, state.time_unit);
  AddColumnsOption(cmd, state.columns);
  state.command = cmd;
}

int RunAllan(const AllanCliState& state) {
  // the default folder goes beside the input, which a stream (/dev/stdin, a pipe) has not
  std::error_code ec;
  if (state.out_dir.empty() && fs::exists(state.csv_path, ec) &&
      !sim::CanPlaceOutputBeside(state.csv_path)) {
    std::fprintf(stderr,
                 "armsim allan: error: %s: not a regular file, so there is no folder beside it "
                 "for the results: give -o DIR\n",
                 state.csv_path.c_str());
    return kBadInput;
  }
  AllanResult result;
  try {
    if (state.rate_hz && (!std::isfinite(*state.rate_hz) || *state.rate_hz <= 0.0)) {
      throw std::runtime_error("armsim allan: --rate must be a finite number > 0, got " +
                               sim::FormatNumber(*state.rate_hz));
    }
    // progress on a long recording: every 2 M rows read, then each axis
    const sim::AllanProgress progress = [&](std::size_t rows, const std::string& axis) {
      if (state.quiet || rows < (std::size_t{1} << 21)) return;
      if (axis.empty())
        std::fprintf(stderr, "armsim allan: %.1f M rows read ...\n", rows / 1e6);
      else
        std::fprintf(stderr, "armsim allan: %s ...\n", axis.c_str());
    };
    result = sim::AnalyseImuAllanFile(state.csv_path, state.rate_hz, state.points_per_decade,
                                      progress, FormatOf(state.time_unit, state.columns));
    for (const std::string& w : result.warnings)
      std::fprintf(stderr, "armsim allan: warning: %s\n", w.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }

  std::string out_dir = state.out_dir;
  if (out_dir.empty()) {
    const fs::path csv(state.csv_path);
    out_dir = (csv.parent_path() / (csv.stem().string() + "_allan")).string();
  }
  std::vector<std::string> plots;
  try {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error(out_dir + ": cannot create folder: " + ec.message());
    sim::WriteFileAtomic((fs::path(out_dir) / "allan.csv").string(), sim::AllanCsv(result));
    sim::WriteFileAtomic((fs::path(out_dir) / "allan_fit.json").string(),
                         sim::AllanFitJson(result));
    plots = render::WriteAllanPlot(result, out_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armsim allan: error: %s\n", e.what());
    return kOutputFailed;
  }
  PrintSummary(result, out_dir, plots);
  return kOk;
}

}  // namespace armsim::apps
