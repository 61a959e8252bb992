#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

/// Scenario regressions: many scenarios run side by side, each pass / fail / error, and the JUnit
/// XML report a CI server reads (`armsim regress`).
namespace armsim::sim {

/// One scenario's result.
struct RegressOutcome {
  std::string file, name;
  bool error = false;  ///< could not run (bad input)
  std::string error_message;
  std::vector<std::string> failures;  ///< expectations missed
  double wrist_cm = 0, elbow_cm = 0, upper_deg = 0, fore_deg = 0, wall_s = 0;
};

/// The scenario files named by `inputs`: files as given, folders' *.yaml sorted by name.
std::vector<std::string> CollectScenarios(const std::vector<std::string>& inputs);

/// Runs one scenario with `overrides` (--set); writes its run folder into `out_dir`/NAME unless
/// `out_dir` is empty. Never throws: an error is the outcome's.
RegressOutcome RunRegressScenario(const std::string& file,
                                  const std::vector<std::string>& overrides,
                                  const std::string& out_dir);

/// With a results folder, two scenarios of one name would write the same run folder: the first
/// such pair as "A and B are both named 'N' (one run folder each: rename one)", or "" when every
/// name is distinct. Files that do not load are skipped (their run reports the error).
std::string DuplicateRunFolders(const std::vector<std::string>& files,
                                const std::vector<std::string>& overrides);

/// Runs every file on `jobs` threads; `on_done` (serialised) after each, with the count done.
std::vector<RegressOutcome> RunRegression(
    const std::vector<std::string>& files, const std::vector<std::string>& overrides,
    const std::string& out_dir, int jobs,
    const std::function<void(std::size_t done, const RegressOutcome&)>& on_done);

/// JUnit XML of the outcomes (one testsuite "armsim.regress", a testcase per scenario).
std::string JUnitReport(const std::vector<RegressOutcome>& outcomes, double total_s);

}  // namespace armsim::sim
