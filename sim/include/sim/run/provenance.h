#pragma once

#include <string>
#include <vector>

#include "sim/io/json.h"
#include "sim/scenario/scenario.h"

/// Where a run came from, for its metrics.json: the armsim version and source, and the command
/// line that made it (docs/metrics.md, "Provenance").
namespace armsim::sim {

/// "0.1.0", the project version.
const char* ArmsimVersion();
/// `git describe --always --dirty` of the source tree at build time ("" when not built from git).
const char* ArmsimGitDescribe();
/// "armsim 0.1.0 (GIT)" or "armsim 0.1.0": what --version prints.
std::string ArmsimVersionLine();

/// The process's command line, recorded once by main() (empty when nobody recorded it).
void RecordCommandLine(int argc, const char* const* argv);
const std::vector<std::string>& CommandLine();

/// The scenario a run folder's metrics.json records (scenario_source with scenario_overrides,
/// its relative paths from scenario_dir), read back exactly as it was run, wherever we are now.
/// Throws InputError naming `metrics_path` when the keys are missing (a folder of an armsim
/// that did not record them), ScenarioError when it no longer loads (a model file moved).
Scenario RecordedScenario(const Json& metrics, const std::string& metrics_path);

}  // namespace armsim::sim
