#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "sim/sweep/sweep.h"
#include "sim/sweep/sweep_results.h"

/// Runs a sweep's runs (or one shard's) on worker threads over one shared compiled model, each
/// finished run appended to the folder's journal, so that a killed sweep resumes where it stopped.
namespace armsim::sim {

struct SweepRunOptions {
  std::string dir;      ///< results folder (created): sweep.json, journal.jsonl
  Shard shard;          ///< the runs to do (default: all)
  int jobs = 1;         ///< worker threads (capped at the runs to do)
  bool resume = false;  ///< false: a folder that already holds a sweep is refused
  /// polled between runs: true stops the workers after the runs under way (SIGINT, SIGTERM)
  std::function<bool()> stop_requested;
  /// called once the plan is known, before the first run: runs to do, runs in the shard, workers
  std::function<void(std::size_t todo, std::size_t in_shard, int jobs)> on_plan;
  /// called (serialised) after each run is journalled
  std::function<void(bool failed)> on_run_done;
  /// called on the calling thread while the workers run (work that can overlap them)
  std::function<void()> meanwhile;
};

struct SweepRunSummary {
  std::size_t todo = 0;        ///< runs this call had to do
  std::size_t journalled = 0;  ///< runs in the journal at the end
  int jobs = 0;
  double wall_s = 0.0;
  bool interrupted = false;  ///< stop_requested said stop
};

/// Runs them. A run that fails (a bad combination of values, an unreachable motion) is journalled
/// as failed with its message and the sweep goes on. Throws ScenarioError for a folder of another
/// sweep or a base model that does not compile (before anything is written), OutputError when
/// the folder or the journal cannot be written (the journal keeps every run finished before).
SweepRunSummary RunSweepRuns(const SweepSpec& spec, const SweepRunOptions& options);

/// The plan of the merged folder `out` of the shards `dirs` (one sweep, checked): the shards'
/// sweep.json with shard 1/1, written unless `out` holds it already. Throws ScenarioError for
/// folders of different sweeps, OutputError when it cannot be written. Returns the spec.
SweepSpec WriteMergedPlan(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace armsim::sim
