#pragma once

#include <CLI/CLI.hpp>
#include <string>

/// `armsim export RUN_DIR --format opensim|json-lines|csv [-o DIR]`: a run folder in a standard
/// format (sim/run/export.h, docs/metrics.md "Exports").
namespace armsim::apps {

struct ExportCliState {
  CLI::App* command = nullptr;
  std::string run_dir, format = "opensim", out;
};

void AddExportCommand(CLI::App& app, ExportCliState& state);
/// Exit status: 0 written, 2 bad input (not a run folder, a malformed file), 3 output failed.
int RunExport(const ExportCliState& state);

}  // namespace armsim::apps
