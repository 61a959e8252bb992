#include "sim/run/regress.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "sim/io/file_names.h"
#include "sim/run/run.h"

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

}  // namespace

std::vector<std::string> CollectScenarios(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(in))
        if (e.is_regular_file() && e.path().extension() == ".yaml")
          here.push_back(e.path().string());
      std::sort(here.begin(), here.end());
      files.insert(files.end(), here.begin(), here.end());
    } else {
      files.push_back(in);  // a missing file is reported as that scenario's error
    }
  }
  return files;
}

RegressOutcome RunRegressScenario(const std::string& file,
                                  const std::vector<std::string>& overrides,
                                  const std::string& out_dir) {
  RegressOutcome o;
  o.file = file;
  o.name = fs::path(file).stem().string();
  try {
    const Scenario sc = LoadScenario(file, overrides);
    o.name = sc.name;
    RunOptions options;
    options.keep_series = false;  // the CSVs are written as the run goes, or not at all
    std::optional<OutputFolder> folder;
    if (!out_dir.empty()) {
      folder.emplace((fs::path(out_dir) / SafeFolderName(sc.name)).string());
      options.out = &*folder;
    }
    const RunResult run = RunScenario(sc, options);
    if (folder) WriteRunOutputs(run, *folder, {"video.mp4"});
    const Json& m = run.metrics;
    o.failures = run.failures;
    o.wrist_cm = m["position"]["wrist"]["rmse_3d_cm"].get<double>();
    o.elbow_cm = m["position"]["elbow"]["rmse_3d_cm"].get<double>();
    o.upper_deg = m["orientation"]["upper"]["rmse_deg"].get<double>();
    o.fore_deg = m["orientation"]["fore"]["rmse_deg"].get<double>();
    o.wall_s = m["timing"]["wall_s"].get<double>();
  } catch (const std::exception& e) {
    o.error = true;
    o.error_message = e.what();
  }
  return o;
}

std::string JUnitReport(const std::vector<RegressOutcome>& outs, double total_s) {
  int failures = 0, errors = 0;
  for (const auto& o : outs) failures += (!o.error && !o.failures.empty()), errors += o.error;
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<testsuites tests=\"%zu\" failures=\"%d\" errors=\"%d\" time=\"%.3f\">\n"
                "  <testsuite name=\"armsim.regress\" tests=\"%zu\" failures=\"%d\" errors=\"%d\" "
                "time=\"%.3f\">\n",
                outs.size(), failures, errors, total_s, outs.size(), failures, errors, total_s);
  x += buf;
  for (const auto& o : outs) {
    std::snprintf(buf, sizeof buf, "%.3f", o.wall_s);
    x += "    <testcase classname=\"armsim.scenarios\" name=\"" + XmlEscape(o.name) + "\" file=\"" +
         XmlEscape(o.file) + "\" time=\"" + buf + "\"";
    if (o.error) {
      x += ">\n      <error message=\"" + XmlEscape(o.error_message) + "\"/>\n    </testcase>\n";
    } else if (!o.failures.empty()) {
      std::string all;
      for (const auto& f : o.failures) all += f + "\n";
      x += ">\n      <failure message=\"" + XmlEscape(o.failures.front()) + "\">" + XmlEscape(all) +
           "</failure>\n    </testcase>\n";
    } else {
      x += "/>\n";
    }
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

std::string DuplicateRunFolders(const std::vector<std::string>& files,
                                const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> by_folder;  // run folder → the first file that takes it
  for (const std::string& file : files) {
    std::string name;
    try {
      name = LoadScenario(file, overrides).name;
    } catch (const std::exception&) {
      continue;
    }
    const auto [it, fresh] = by_folder.emplace(SafeFolderName(name), file);
    if (!fresh) {
      return it->second + " and " + file + " are both named '" + name +
             "' (one run folder each: rename one)";
    }
  }
  return "";
}

std::vector<RegressOutcome> RunRegression(
    const std::vector<std::string>& files, const std::vector<std::string>& overrides,
    const std::string& out_dir, int jobs,
    const std::function<void(std::size_t done, const RegressOutcome&)>& on_done) {
  std::vector<RegressOutcome> outs(files.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mu;
  std::size_t done = 0;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < files.size();) {
      outs[i] = RunRegressScenario(files[i], overrides, out_dir);
      std::lock_guard<std::mutex> lock(done_mu);
      ++done;
      if (on_done) on_done(done, outs[i]);
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(files.size())));
  std::vector<std::thread> pool;
  for (int j = 0; j < n; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return outs;
}

}  // namespace armsim::sim
