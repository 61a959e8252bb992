#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

/// One scenario over N seeds (each a new draw of every unit's tolerances, noise, mounting and
/// soft tissue), with the median and worst of every metric: `armsim run --seeds N`.
namespace armsim::sim {

struct SeedStudyOptions {
  std::string out_dir;  ///< seeds.json, seeds.md and seeds/seed_<k>.json go here (created)
  std::uint64_t first_seed = 1;
  int count = 10;
  /// called before each seed's run with the seed, its index and the count
  std::function<void(std::uint64_t seed, int index, int count)> progress;
};

struct SeedStudy {
  std::string markdown;               ///< seeds.md: median / worst of the headline metrics
  std::vector<std::string> failures;  ///< "seed K: <expectation missed>"
};

/// Runs `scenario` (with its compare: list, if any) for each seed and writes the study's files
/// atomically. Throws OutputError when a file cannot be written; a bad scenario throws
/// ScenarioError as RunScenario does.
SeedStudy RunSeedStudy(const Scenario& scenario, const SeedStudyOptions& options);

}  // namespace armsim::sim
