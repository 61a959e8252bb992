#include "regress.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "sim/atomic_file.h"
#include "sim/run.h"

namespace armsim::apps {
namespace fs = std::filesystem;
namespace {

struct Outcome {
  std::string file, name;
  bool error = false;  // could not run (bad input)
  std::string error_message;
  std::vector<std::string> failures;
  double wrist_cm = 0, elbow_cm = 0, upper_deg = 0, fore_deg = 0, wall_s = 0;
};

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

Outcome RunOne(const std::string& file, const RegressOptions& opt) {
  Outcome o;
  o.file = file;
  o.name = fs::path(file).stem().string();
  try {
    const sim::Scenario sc = sim::LoadScenario(file, opt.overrides);
    o.name = sc.name;
    sim::RunOptions options;
    options.keep_series = false;  // the CSVs are written as the run goes, or not at all
    if (!opt.out_dir.empty()) options.stream_dir = (fs::path(opt.out_dir) / sc.name).string();
    const sim::RunResult run = sim::RunScenario(sc, options);
    if (!opt.out_dir.empty()) sim::WriteRunOutputs(run, options.stream_dir);
    const sim::Json& m = run.metrics;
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

std::string JUnit(const std::vector<Outcome>& outs, double total_s) {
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

}  // namespace

int Regress(const RegressOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> files = CollectScenarios(opt.inputs);
  if (files.empty()) {
    std::fprintf(stderr, "armsim regress: no scenario files found\n");
    return 2;
  }
  std::vector<Outcome> outs(files.size());
  std::atomic<std::size_t> next{0};
  std::mutex print_mu;
  std::size_t done = 0;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < files.size();) {
      outs[i] = RunOne(files[i], opt);
      std::lock_guard<std::mutex> lock(print_mu);
      ++done;
      std::fprintf(stderr, "[%zu/%zu] %s %s\n", done, files.size(), outs[i].name.c_str(),
                   outs[i].error ? "ERROR" : (outs[i].failures.empty() ? "pass" : "FAIL"));
    }
  };
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(files.size())));
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("%-40s %10s %10s %9s %9s %8s  %s\n", "scenario", "wrist_cm", "elbow_cm", "upper_deg",
              "fore_deg", "wall_s", "result");
  int failed = 0, errored = 0;
  for (const auto& o : outs) {
    if (o.error) {
      ++errored;
      std::printf("%-40s %10s %10s %9s %9s %8s  ERROR\n", o.name.c_str(), "-", "-", "-", "-", "-");
      std::printf("    %s\n", o.error_message.c_str());
      continue;
    }
    failed += !o.failures.empty();
    std::printf("%-40s %10.4f %10.4f %9.4f %9.4f %8.3f  %s\n", o.name.c_str(), o.wrist_cm,
                o.elbow_cm, o.upper_deg, o.fore_deg, o.wall_s,
                o.failures.empty() ? "pass" : "FAIL");
    for (const auto& f : o.failures) std::printf("    %s\n", f.c_str());
  }
  std::printf("%zu scenarios: %zu passed, %d failed, %d errors (%.2f s)\n", outs.size(),
              outs.size() - failed - errored, failed, errored, total_s);
  if (!opt.junit_path.empty()) {
    try {
      sim::WriteFileAtomic(opt.junit_path, JUnit(outs, total_s));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "armsim regress: %s\n", e.what());
      return 2;
    }
  }
  if (errored) return 2;
  return failed ? 1 : 0;
}

}  // namespace armsim::apps
