#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

/// `armsim allan IMU.csv [-o DIR] [--rate HZ]`: overlapping Allan deviation of the six inertial
/// axes of a recording, with the IEEE Std 952 noise coefficients read off each curve.
namespace armsim::apps {

/// The command line of `armsim allan`, filled in by CLI11 during parsing.
struct AllanCliState {
  std::string csv_path;           ///< IMU CSV (ReadImuCsv's formats)
  std::string out_dir;            ///< empty: <folder of the CSV>/<stem>_allan
  std::optional<double> rate_hz;  ///< Hz; empty: 1 / median time step of the CSV
  int points_per_decade = 10;     ///< τ points per decade, 1 … 100
  bool quiet = false;             ///< -q: no progress on stderr
  std::string time_unit = "s";    ///< --time-unit
  std::string columns;            ///< --columns
  CLI::App* command = nullptr;    ///< set by AddAllanCommand; dispatch when `*command` is true
};

/// Registers the `allan` subcommand on `app`, writing into `state` (which must outlive parsing).
void AddAllanCommand(CLI::App& app, AllanCliState& state);

/// Runs the command. Returns the exit status: 0 written, 2 bad input (one line on stderr naming
/// file and line), 3 an output could not be written. Prints a summary table on stdout.
int RunAllan(const AllanCliState& state);

}  // namespace armsim::apps
