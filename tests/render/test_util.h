#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sim/run/run.h"
#include "sim/scenario/scenario.h"

/// Run folders for the rendering tests, made once per test program by the real harness.
namespace armsim::render::testing {

namespace fs = std::filesystem;

inline std::string SourcePath(const std::string& rel) {
  return std::string(ARMSIM_SOURCE_DIR) + "/" + rel;
}

/// Rendering must work headless: every test program runs with DISPLAY unset.
inline const bool kDisplayUnset = [] {
  ::unsetenv("DISPLAY");
  return true;
}();

/// A scratch folder for this test program, removed at exit.
inline const fs::path& ScratchDir() {
  struct Dir {
    fs::path path;
    Dir() {
      path = fs::temp_directory_path() / ("armsim_render_test_" + std::to_string(::getpid()));
      fs::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static Dir dir;
  return dir.path;
}

/// Runs a scenario (path relative to the source tree) into ScratchDir()/name, once.
inline std::string RunFolderFor(const std::string& scenario_rel, const std::string& name) {
  static std::map<std::string, std::string> made;
  if (auto it = made.find(name); it != made.end()) return it->second;
  const std::string dir = (ScratchDir() / name).string();
  const sim::Scenario sc = sim::LoadScenario(SourcePath(scenario_rel));
  sim::WriteRunOutputs(sim::RunScenario(sc), dir);
  made[name] = dir;
  return dir;
}

/// The 2 s elbow flexion of tests/render/render_2s.yaml, ideal sensors, 25 Hz.
inline std::string TwoSecondRun() { return RunFolderFor("tests/render/render_2s.yaml", "run_2s"); }

/// A copy of `dir` whose est_* columns are the true_* ones: a tracker that is exact.
inline std::string ExactCopyOf(const std::string& dir, const std::string& name) {
  const fs::path out = ScratchDir() / name;
  fs::create_directories(out);
  fs::copy_file(fs::path(dir) / "metrics.json", out / "metrics.json",
                fs::copy_options::overwrite_existing);
  std::ifstream in(fs::path(dir) / "timeseries.csv");
  std::ofstream o(out / "timeseries.csv");
  std::string line;
  std::vector<int> source;  // for each column, the column its value comes from
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (source.empty()) {
      std::map<std::string, int> idx;
      for (std::size_t i = 0; i < f.size(); ++i) idx[f[i]] = static_cast<int>(i);
      for (std::size_t i = 0; i < f.size(); ++i) {
        int src = static_cast<int>(i);
        if (f[i].rfind("est_", 0) == 0) {
          auto it = idx.find("true_" + f[i].substr(4));
          if (it != idx.end()) src = it->second;
        }
        source.push_back(src);
      }
      o << line << '\n';
      continue;
    }
    for (std::size_t i = 0; i < f.size(); ++i) o << (i ? "," : "") << f[source[i]];
    o << '\n';
  }
  return out.string();
}

}  // namespace armsim::render::testing
