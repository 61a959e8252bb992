#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

/// `armsim sweep`: noise-parameter sweeps (docs/sweeps.md).
/// - `armsim sweep SWEEP.yaml -o DIR [-j N] [--resume] [--shard I/N]` runs the sweep (or its
///   shard) in N worker threads, journalling every finished run, then writes results.csv,
///   summary.csv and plots/*.png.
/// - `armsim sweep merge DIR... -o DIR` merges shard folders (or resumed pieces) into one.
/// - `armsim sweep slurm SWEEP.yaml -o DIR [--array N] …` writes a Slurm job-array script that
///   runs the shards, and a dependent merge job.
namespace armsim::apps {

struct SweepCliState {
  CLI::App* command = nullptr;
  CLI::App* merge = nullptr;
  CLI::App* slurm = nullptr;
  std::string sweep_file;
  std::string out_dir;
  int jobs = 0;  ///< 0: every core
  bool resume = false;
  std::string shard = "1/1";
  bool quiet = false;
  bool no_plots = false;
  // merge
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  // slurm
  std::string slurm_file, slurm_out;
  int array = 4;
  std::string partition, time_limit = "01:00:00", account, mem;
  int cpus_per_task = 2;
  std::string armsim_path;  ///< default: this executable's absolute path
};

void AddSweepCommand(CLI::App& app, SweepCliState& state);

/// Exit status: 0 every run succeeded; 2 bad input (sweep file, options, a folder of another
/// sweep); 3 an output could not be written; 4 incomplete (merge: runs missing; a run
/// interrupted by SIGINT/SIGTERM — resume it); 64 + n when n runs failed (capped at 127:
/// ≥ 63 failed).
int RunSweepCommand(const SweepCliState& state, const char* argv0);

}  // namespace armsim::apps
