#pragma once

#include <string>
#include <vector>

namespace armsim::apps {

struct RegressOptions {
  std::vector<std::string> inputs;  ///< scenario files or folders (their *.yaml)
  int jobs = 0;                     ///< scenarios run at once; 0: every core (as `sweep`)
  std::string junit_path;           ///< empty: no JUnit report
  std::string out_dir;              ///< empty: run folders are not written
  std::vector<std::string> overrides;
};

/// `armsim regress`: runs every scenario, prints a table, writes JUnit XML. Returns the exit
/// status: 0 all expectations met, 1 some missed, 2 a scenario could not be run (bad input).
int Regress(const RegressOptions& options);

}  // namespace armsim::apps
