#include "provenance_cmds.h"

#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

#include "exit_codes.h"
#include "sim/io/errors.h"
#include "sim/io/file_names.h"
#include "sim/io/json.h"
#include "sim/run/comparison.h"
#include "sim/run/provenance.h"
#include "sim/run/run.h"
#include "sim/run/score_estimate.h"

namespace armsim::apps {
namespace {
namespace fs = std::filesystem;

std::string ReadWhole(const fs::path& p, bool& ok) {
  std::ifstream in(p, std::ios::binary);
  ok = static_cast<bool>(in);
  return ok ? std::string(std::istreambuf_iterator<char>(in), {}) : std::string();
}

// metrics.json without what differs from run to run of the same input: its timings and the
// command that made it
sim::Json Comparable(sim::Json m) {
  if (m.contains("timing")) m["timing"].erase("wall_s"), m["timing"].erase("realtime_factor");
  m.erase("command_line");
  return m;
}

}  // namespace

void AddProvenanceCommands(CLI::App& app, ProvenanceCliState& st) {
  st.score = app.add_subcommand(
      "score",
      "Score an estimate made elsewhere (the external-tracker columns: t_s, both quaternions, "
      "optionally elbow and wrist) against a run folder's truth; writes score.json with "
      "metrics.json and timeseries.csv, so that render --compare and plot read the folder");
  st.score->add_option("run_dir", st.score_run_dir, "Run folder written by `armsim run`")
      ->required();
  st.score->add_option("estimate", st.score_estimate, "Estimate CSV")->required();
  st.score->add_option("-o,--out", st.score_out,
                       "Folder to write (default: RUN_DIR/score-<estimate file stem>)");
  st.score->add_option("--name", st.score_name,
                       "Label of the estimate in the folder (default: the file stem)");

  st.rerun = app.add_subcommand(
      "rerun",
      "Run a run folder's scenario again from what its metrics.json records (the scenario as "
      "run, seed, comparison) and check that every file comes out byte for byte the same, "
      "timings aside; exit 1 when one differs");
  st.rerun->add_option("run_dir", st.rerun_dir, "Run folder written by `armsim run`")->required();
  st.rerun->add_option("-o,--out", st.rerun_out,
                       "Keep the new run in this folder (default: a temporary folder, removed)");
  st.rerun->add_flag("-q,--quiet", st.rerun_quiet, "Do not print progress");
}

int RunScore(const ProvenanceCliState& st) {
  sim::ScoreEstimateOptions o;
  o.run_dir = st.score_run_dir;
  o.estimate_path = st.score_estimate;
  o.name = st.score_name;
  o.out_dir = st.score_out.empty()
                  ? (fs::path(st.score_run_dir) /
                     ("score-" + sim::SafeFolderName(fs::path(st.score_estimate).stem().string())))
                        .string()
                  : st.score_out;
  try {
    const sim::ScoreEstimateResult r = sim::ScoreEstimate(o);
    const sim::Json& s = r.score;
    std::printf(
        "%s: %zu estimates scored; wrist RMSE %.3f cm, elbow %.3f cm; orientation RMSE upper "
        "%.3f°, fore %.3f°\nwrote %s/ (score.json, metrics.json, timeseries.csv)\n",
        s["name"].get<std::string>().c_str(), r.rows,
        s["position"]["wrist"]["rmse_3d_cm"].get<double>(),
        s["position"]["elbow"]["rmse_3d_cm"].get<double>(),
        s["orientation"]["upper"]["rmse_deg"].get<double>(),
        s["orientation"]["fore"]["rmse_deg"].get<double>(), o.out_dir.c_str());
    return kOk;
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "armsim score: error: %s\n", e.what());
    return kOutputFailed;
  } catch (const sim::InputError& e) {
    std::fprintf(stderr, "armsim score: error: %s\n", e.what());
    return kBadInput;
  }
}

namespace {
int Rerun(const ProvenanceCliState& st);
}  // namespace

int RunRerun(const ProvenanceCliState& st) {
  try {
    return Rerun(st);
  } catch (const sim::InputError& e) {
    std::fprintf(stderr, "armsim rerun: error: %s\n", e.what());
    return kBadInput;
  }
}

namespace {
int Rerun(const ProvenanceCliState& st) {
  const fs::path dir(st.rerun_dir);
  const std::string metrics_path = (dir / "metrics.json").string();
  if (const std::string why = sim::NotARegularFile(metrics_path); !why.empty())
    throw sim::InputError(metrics_path + ": " + why + " (not a run folder)");
  bool ok = false;
  const std::string text = ReadWhole(metrics_path, ok);
  sim::Json old;
  try {
    old = sim::Json::parse(text);
  } catch (const sim::Json::exception& e) {
    throw sim::InputError(metrics_path + ": not valid JSON: " + e.what());
  }
  if (!old.contains("seed") || !old["seed"].is_number_unsigned())
    throw sim::InputError(metrics_path + ": no seed (not a run's metrics.json)");
  // the scenario as run, its relative paths from the folder it was in
  sim::Scenario sc = sim::RecordedScenario(old, metrics_path);
  // `run --compare` without a compare: list ran the built-in comparison
  if (old.contains("comparison") && sc.compare.empty())
    sc.compare = sim::DefaultComparison(sc.tracker);

  std::string out = st.rerun_out;
  std::string temp;
  if (out.empty()) {
    std::string pattern = (fs::temp_directory_path() / "armsim-rerun-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw sim::OutputError("cannot make a temporary folder in " +
                             fs::temp_directory_path().string());
    out = temp = pattern;
  }
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } cleanup{temp};
  if (!st.rerun_quiet)
    std::fprintf(stderr, "armsim rerun: running %s (seed %s) again into %s ...\n", sc.name.c_str(),
                 old["seed"].dump().c_str(), out.c_str());
  sim::RunOptions options;
  options.seed = old["seed"].get<std::uint64_t>();
  options.keep_series = false;
  sim::RunResult run;
  try {
    sim::OutputFolder folder(out);
    options.out = &folder;
    run = sim::RunScenario(sc, options);
    sim::WriteRunOutputs(run, folder, {"video.mp4"});
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "armsim rerun: error: %s\n", e.what());
    return kOutputFailed;
  }
  // every file of the new run against the old folder's
  std::vector<std::string> same, differ;
  for (const char* name :
       {"imu_upper.csv", "imu_fore.csv", "timeseries.csv", "comparison.md", "metrics.json"}) {
    bool have_new = false, have_old = false;
    const std::string a = ReadWhole(fs::path(out) / name, have_new);
    const std::string b = ReadWhole(dir / name, have_old);
    if (!have_new && !have_old) continue;
    bool equal = have_new && have_old;
    if (equal && std::string(name) == "metrics.json") {
      try {
        equal = Comparable(sim::Json::parse(a)) == Comparable(sim::Json::parse(b));
      } catch (const sim::Json::exception&) {
        equal = false;
      }
    } else if (equal) {
      equal = a == b;
    }
    (equal ? same : differ).push_back(name);
  }
  if (differ.empty()) {
    std::printf(
        "reproduced %s: %zu files identical (metrics.json timings and command line "
        "aside)\n",
        st.rerun_dir.c_str(), same.size());
    return kOk;
  }
  std::printf("NOT reproduced %s: differs:", st.rerun_dir.c_str());
  for (const std::string& d : differ) std::printf(" %s", d.c_str());
  std::printf("%s\n", st.rerun_out.empty() ? " (keep the new run with -o DIR to compare)" : "");
  return kExpectFailed;
}

}  // namespace

}  // namespace armsim::apps
