// armsim: the command-line front end of the harness. Exit status: 0 success, 1 an expectation
// missed, 2 bad input (scenario, option, file), 3 an output could not be written.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "allan_cmd.h"      // armsim allan
#include "calibrate_cmd.h"  // armsim calibrate
#include "cli_checks.h"
#include "exit_codes.h"
#include "export_cmd.h"       // armsim export
#include "provenance_cmds.h"  // armsim score / rerun
#include "regress.h"
#include "render_cmd.h"  // armsim render / plot / run --video
#include "seed_study.h"  // armsim run --seeds
#include "sim/io/file_names.h"
#include "sim/io/one_line.h"
#include "sim/run/comparison.h"
#include "sim/run/provenance.h"
#include "sim/run/run.h"
#include "sim/scenario/run_size.h"
#include "sweep_cmd.h"  // armsim sweep
#include "track_cmd.h"  // armsim track
#include "tracker/variants.h"

namespace {

namespace fs = std::filesystem;
using armsim::sim::ScenarioError;

using armsim::apps::kBadInput;
using armsim::apps::kExpectFailed;
using armsim::apps::kOk;
using armsim::apps::kOutputFailed;

// --max-duration S, --max-memory MB (sim/scenario/run_size.h)
armsim::sim::RunLimits Limits(double max_duration_s, double max_memory_mb) {
  armsim::sim::RunLimits l;
  l.max_duration_s = max_duration_s;
  l.max_memory_bytes = max_memory_mb * 1e6;
  return l;
}

int CmdRun(const std::string& file, std::string out_dir, std::optional<std::uint64_t> seed,
           const std::vector<std::string>& overrides, bool quiet, bool video, bool compare,
           const armsim::sim::RunLimits& limits) {
  armsim::sim::Scenario sc = armsim::sim::LoadScenario(file, overrides);
  armsim::sim::CheckRunSize(sc, limits);
  // --compare: the scenario's own `compare:` list, else the built-in variants and ablations
  if (compare && sc.compare.empty()) sc.compare = armsim::sim::DefaultComparison(sc.tracker);
  // the default folder comes from the name, a label: never a path out of out/
  if (out_dir.empty()) out_dir = (fs::path("out") / armsim::sim::SafeFolderName(sc.name)).string();
  if (!quiet) {  // what the run will take, before it starts
    const armsim::sim::RunSize z = armsim::sim::EstimateRunSize(sc);
    std::fprintf(stderr, "armsim: running %s (%s): %.6g s simulated, about %s to write ...\n",
                 sc.name.c_str(), file.c_str(), z.simulated_s,
                 armsim::sim::FormatBytes(z.output_bytes).c_str());
  }
  // the CSVs are written as the run goes, and its series are not held (an hour stays flat)
  armsim::sim::RunOptions options;
  options.seed = seed;
  options.keep_series = false;
  options.limits = limits;
  armsim::sim::RunResult run;
  try {
    // locked for the run; its files appear together at the end, replacing the previous run's
    // (and that run's video) whole, and a run that fails leaves the previous one as it was
    armsim::sim::OutputFolder folder(out_dir);
    options.out = &folder;
    run = armsim::sim::RunScenario(sc, options);
    armsim::sim::WriteRunOutputs(run, folder, {"video.mp4"});
  } catch (const armsim::sim::OutputError& e) {
    std::fprintf(stderr, "armsim run: error: %s\n", e.what());
    return kOutputFailed;
  }
  for (const auto& w : run.warnings) std::fprintf(stderr, "armsim run: warning: %s\n", w.c_str());
  const auto& m = run.metrics;
  std::printf(
      "%s: %.1f s simulated in %.3f s; wrist RMSE %.3f cm, elbow %.3f cm; orientation "
      "RMSE upper %.3f°, fore %.3f°\n",
      sc.name.c_str(), m["timing"]["simulated_s"].get<double>(),
      m["timing"]["wall_s"].get<double>(), m["position"]["wrist"]["rmse_3d_cm"].get<double>(),
      m["position"]["elbow"]["rmse_3d_cm"].get<double>(),
      m["orientation"]["upper"]["rmse_deg"].get<double>(),
      m["orientation"]["fore"]["rmse_deg"].get<double>());
  std::printf("results in %s/ (metrics.json, timeseries.csv, imu_upper.csv, imu_fore.csv%s)\n",
              out_dir.c_str(), m.contains("comparison") ? ", comparison.md" : "");
  if (m.contains("comparison")) {
    int width = 32;  // the names' column: as wide as the longest name
    for (const auto& r : m["comparison"])
      width = std::max(width, static_cast<int>(r["name"].get<std::string>().size()));
    for (const auto& r : m["comparison"])
      std::printf("  %-*s wrist %7.3f cm  elbow %7.3f cm  upper %6.2f°  fore %6.2f°\n", width,
                  r["name"].get<std::string>().c_str(), r["wrist_rmse_cm"].get<double>(),
                  r["elbow_rmse_cm"].get<double>(), r["upper_rmse_deg"].get<double>(),
                  r["fore_rmse_deg"].get<double>());
  }
  // --video: render the folder just written (render_cmd.h)
  if (video) {
    if (const int rc = armsim::apps::RenderRunVideo(out_dir, quiet); rc != kOk) return rc;
  }
  if (!run.failures.empty()) {
    for (const auto& f : run.failures) std::printf("expectation missed: %s\n", f.c_str());
    return kExpectFailed;
  }
  if (!sc.expect.empty()) std::printf("all %zu expectations met\n", sc.expect.size());
  return kOk;
}

int CmdValidate(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                const armsim::sim::RunLimits& limits) {
  int status = kOk;
  for (const auto& f : files) {
    try {
      const armsim::sim::Scenario sc = armsim::sim::LoadScenario(f, overrides);
      armsim::sim::CheckScenarioRunnable(sc, limits);
      const armsim::sim::RunSize z = armsim::sim::EstimateRunSize(sc);
      std::printf(
          "%s: ok (%s, %zu expectations; %.6g s simulated, about %s to write, %s of "
          "memory)\n",
          f.c_str(), sc.motion_kind.c_str(), sc.expect.size(), z.simulated_s,
          armsim::sim::FormatBytes(z.output_bytes).c_str(),
          armsim::sim::FormatBytes(z.memory_bytes).c_str());
    } catch (const ScenarioError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      status = kBadInput;
    }
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "armsim — a MuJoCo test harness for IMU arm tracking.\n"
      "Plays an arm through a scenario, makes the two IMUs' signals, runs the tracker on "
      "them and scores it against the exact ground truth.",
      "armsim"};
  app.require_subcommand(1);
  app.set_version_flag("--version", armsim::sim::ArmsimVersionLine());
  armsim::sim::RecordCommandLine(argc, argv);

  std::string file, out_dir;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> overrides;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run one scenario and write its results folder");
  run->add_option("scenario", file, "Scenario file (YAML)")->required();
  run->add_option("-o,--out", out_dir, "Results folder (default: out/<scenario name>)");
  run->add_option("--seed", seed, "Seed of the run's random generators (default: the scenario's)")
      ->check(armsim::apps::SeedValidator());
  run->add_option("--set", overrides, "Override a scenario key: key.path=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("-q,--quiet", quiet, "Do not print progress");
  bool video = false;
  run->add_flag("--video", video,
                "Also render <results folder>/video.mp4 (armsim render defaults)");
  int seeds = 0;
  run->add_option("--seeds", seeds,
                  "Run N seeds (from --seed, default the scenario's) and write median and worst of "
                  "every metric to <out>/seeds.json and seeds.md; exit 1 if any seed misses an "
                  "expectation")
      ->check(CLI::Range(1, 10000));
  bool compare = false;
  run->add_flag("--compare", compare,
                "Also run the scenario's compare: trackers (or, without that list, the named "
                "variants " +
                    armsim::tracker::ArmTrackerVariantList() +
                    " and ablations of the scenario's tracker) on the same signals; writes "
                    "metrics.json's comparison and comparison.md");

  std::vector<std::string> vfiles;
  CLI::App* validate = app.add_subcommand(
      "validate",
      "Check scenario files without running them; print what each run will take (simulated "
      "time, output, memory)");
  validate->add_option("scenarios", vfiles, "Scenario files")->required();
  validate->add_option("--set", overrides, "Override a scenario key: key.path=value (repeatable)")
      ->allow_extra_args(false);
  // the run-size limits (docs/scenarios.md, "Run size"): checked before anything is built
  const armsim::sim::RunLimits default_limits;
  double max_duration_s = default_limits.max_duration_s;
  double max_memory_mb = default_limits.max_memory_bytes / 1e6;
  for (CLI::App* sub : {run, validate}) {
    sub->add_option("--max-duration", max_duration_s,
                    "Refuse a run that would simulate more than S seconds (default 14400: 4 h)")
        ->check(CLI::Range(1.0, 1e7));
    sub->add_option("--max-memory", max_memory_mb,
                    "Refuse a run estimated to need more than MB megabytes (default 4295)")
        ->check(CLI::Range(10.0, 1e7));
  }

  armsim::apps::RegressOptions ropt;
  CLI::App* regress = app.add_subcommand(
      "regress",
      "Run every scenario, print a table, write JUnit XML; exit 1 if any expectation fails");
  regress->add_option("inputs", ropt.inputs, "Scenario files or folders (default: scenarios/)");
  regress->add_option("-j,--jobs", ropt.jobs, "Scenarios run in parallel (default: every core)")
      ->check(CLI::Range(1, 256));
  regress->add_option("--junit", ropt.junit_path, "Write a JUnit XML report here");
  regress->add_option("-o,--out", ropt.out_dir, "Also write each run's results folder under here");
  regress->add_option("--set", ropt.overrides, "Override a key in every scenario: key.path=value")
      ->allow_extra_args(false);

  // armsim calibrate (calibrate_cmd.h)
  armsim::apps::CalibrateCliState calibrate_cli;
  armsim::apps::AddCalibrateCommand(app, calibrate_cli);

  // armsim allan (allan_cmd.h)
  armsim::apps::AllanCliState allan_cli;
  armsim::apps::AddAllanCommand(app, allan_cli);

  // armsim track (track_cmd.h)
  armsim::apps::TrackCliState track_cli;
  armsim::apps::AddTrackCommand(app, track_cli);

  // armsim sweep (sweep_cmd.h)
  armsim::apps::SweepCliState sweep_cli;
  armsim::apps::AddSweepCommand(app, sweep_cli);

  // armsim render / armsim plot (render_cmd.h)
  armsim::apps::RenderCliState render_cli;
  armsim::apps::AddRenderCommands(app, render_cli);

  // armsim export (export_cmd.h)
  armsim::apps::ExportCliState export_cli;
  armsim::apps::AddExportCommand(app, export_cli);

  // armsim score / armsim rerun (provenance_cmds.h)
  armsim::apps::ProvenanceCliState provenance_cli;
  armsim::apps::AddProvenanceCommands(app, provenance_cli);

  // an unknown first word: CLI11 would say only "A subcommand is required"; name the word
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->check_name(argv[1]);
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr,
                   "armsim: error: unknown command '%s' (commands: %s; see armsim --help)\n",
                   armsim::sim::OneLine(argv[1]).c_str(), names.c_str());
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // the help of the command the options were for, when the first word names one
    std::string help = "armsim --help";
    if (argc > 1 && argv[1][0] != '-')
      for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
        if (sub->check_name(argv[1])) help = "armsim " + sub->get_name() + " --help";
    std::fprintf(stderr, "armsim: error: %s (see %s)\n", e.what(), help.c_str());
    return kBadInput;
  }

  try {
    if (*run && seeds > 0) {
      armsim::apps::SeedStudyOptions so;
      so.scenario = file, so.out_dir = out_dir, so.count = seeds, so.overrides = overrides;
      so.compare = compare, so.quiet = quiet;
      so.first_seed = seed.value_or(armsim::sim::LoadScenario(file, overrides).seed);
      return armsim::apps::RunSeedStudy(so);
    }
    if (*run)
      return CmdRun(file, out_dir, seed, overrides, quiet, video, compare,
                    Limits(max_duration_s, max_memory_mb));
    if (const auto rc = armsim::apps::RunRenderCommands(render_cli)) return *rc;
    if (*allan_cli.command) return armsim::apps::RunAllan(allan_cli);
    if (*calibrate_cli.command) return armsim::apps::RunCalibrate(calibrate_cli);
    if (*track_cli.command) return armsim::apps::RunTrack(track_cli);
    if (*sweep_cli.command) return armsim::apps::RunSweepCommand(sweep_cli, argv[0]);
    if (*export_cli.command) return armsim::apps::RunExport(export_cli);
    if (*provenance_cli.score) return armsim::apps::RunScore(provenance_cli);
    if (*provenance_cli.rerun) return armsim::apps::RunRerun(provenance_cli);
    if (*validate) return CmdValidate(vfiles, overrides, Limits(max_duration_s, max_memory_mb));
    if (*regress) {
      if (ropt.inputs.empty()) ropt.inputs.push_back("scenarios");
      return armsim::apps::Regress(ropt);
    }
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armsim: error: %s\n", e.what());
    return kBadInput;
  }
  return kBadInput;
}
