#pragma once

#include <cstddef>
#include <string>

/// A sweep on a Slurm cluster: a job-array script that runs the sweep's shards, a merge job that
/// waits for them, and submit.sh that submits both (`armsim sweep slurm`, docs/sweeps.md).
namespace armsim::sim {

struct SlurmOptions {
  std::string sweep_file;   ///< the sweep (checked here: a bad file fails before the cluster)
  std::string out_dir;      ///< results folder; the scripts go to <out_dir>/slurm/
  std::string armsim_path;  ///< the armsim binary the jobs run (absolute)
  int array = 4;            ///< shards = array tasks, in [1, the sweep's runs]
  int cpus_per_task = 2;
  std::string partition, account, time_limit = "01:00:00", mem;  ///< empty: the cluster's
};

struct SlurmScripts {
  std::string dir;       ///< <out_dir>/slurm
  std::size_t runs = 0;  ///< the sweep's runs
};

/// Writes shards.sbatch, merge.sbatch and submit.sh (executable) into <out_dir>/slurm/. Throws
/// ScenarioError for a bad sweep or --array, OutputError when a file cannot be written.
SlurmScripts WriteSlurmScripts(const SlurmOptions& options);

}  // namespace armsim::sim
