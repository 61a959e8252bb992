#include "sim/run/provenance.h"

#include "armsim_git.h"  // generated at build time (cmake/GitDescribe.cmake)

namespace armsim::sim {
namespace {
std::vector<std::string>& Recorded() {
  static std::vector<std::string> line;
  return line;
}
}  // namespace

const char* ArmsimVersion() { return ARMSIM_VERSION; }
const char* ArmsimGitDescribe() { return ARMSIM_GIT_DESCRIBE; }

std::string ArmsimVersionLine() {
  std::string s = std::string("armsim ") + ArmsimVersion();
  if (*ArmsimGitDescribe() != '\0') s += std::string(" (") + ArmsimGitDescribe() + ")";
  return s;
}

void RecordCommandLine(int argc, const char* const* argv) {
  std::vector<std::string>& line = Recorded();
  line.assign(argv, argv + argc);
}

const std::vector<std::string>& CommandLine() { return Recorded(); }

Scenario RecordedScenario(const Json& m, const std::string& metrics_path) {
  for (const char* key : {"scenario_source", "scenario_overrides", "scenario_dir", "scenario_file"})
    if (!m.contains(key))
      throw InputError(metrics_path + ": no " + key +
                       " (an older armsim's run folder, which does not record its scenario: make "
                       "it again with armsim run)");
  try {
    return LoadScenarioText(m["scenario_file"].get<std::string>(),
                            m["scenario_source"].get<std::string>(),
                            m["scenario_overrides"].get<std::vector<std::string>>(),
                            m["scenario_dir"].get<std::string>());
  } catch (const Json::exception& e) {
    throw InputError(metrics_path + ": a scenario key is malformed: " + e.what());
  }
}

}  // namespace armsim::sim
