#pragma once

#include <cstdint>
#include <string>
#include <vector>

/// `armsim run --seeds N`: one scenario over N seeds (each a new draw of every unit's
/// tolerances, noise, mounting and soft tissue), with median and worst of every metric.
namespace armsim::apps {

struct SeedStudyOptions {
  std::string scenario;
  std::string out_dir;  ///< seeds.json, seeds.md and seeds/seed_<k>.json go here
  std::uint64_t first_seed = 1;
  int count = 10;
  std::vector<std::string> overrides;
  bool compare = false;  ///< also the comparison rows (as in `armsim run --compare`)
  bool quiet = false;
};

/// Runs the study. Exit status: 0 every seed met every expectation, 1 some seed missed one,
/// 3 an output could not be written. Bad input throws (sim::ScenarioError) like `armsim run`.
int RunSeedStudy(const SeedStudyOptions& options);

}  // namespace armsim::apps
