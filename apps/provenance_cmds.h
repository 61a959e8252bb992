#pragma once

#include <CLI/CLI.hpp>
#include <string>

/// `armsim score RUN_DIR EST.csv`: an estimate made elsewhere scored against a run's truth
/// (sim/external/score_estimate.h); `armsim rerun RUN_DIR`: the run made again from what its
/// metrics.json records, checked byte for byte against the folder (docs/external-trackers.md).
namespace armsim::apps {

struct ProvenanceCliState {
  CLI::App* score = nullptr;
  std::string score_run_dir, score_estimate, score_out, score_name;
  CLI::App* rerun = nullptr;
  std::string rerun_dir, rerun_out;
  bool rerun_quiet = false;
};

void AddProvenanceCommands(CLI::App& app, ProvenanceCliState& state);
/// Exit status: score 0, 2 bad input, 3 output; rerun 0 reproduced, 1 some file differs, 2 bad
/// input (a folder without a recorded scenario), 3 output.
int RunScore(const ProvenanceCliState& state);
int RunRerun(const ProvenanceCliState& state);

}  // namespace armsim::apps
