#include "regress.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "exit_codes.h"
#include "sim/io/atomic_file.h"
#include "sim/run/regress.h"

namespace armsim::apps {

int Regress(const RegressOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> files = sim::CollectScenarios(opt.inputs);
  if (files.empty()) {
    std::fprintf(stderr, "armsim regress: no scenario files found\n");
    return kBadInput;
  }
  if (!opt.out_dir.empty()) {
    if (const std::string clash = sim::DuplicateRunFolders(files, opt.overrides); !clash.empty()) {
      std::fprintf(stderr, "armsim regress: error: -o %s: %s\n", opt.out_dir.c_str(),
                   clash.c_str());
      return kBadInput;
    }
  }
  const int jobs =
      opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::vector<sim::RegressOutcome> outs = sim::RunRegression(
      files, opt.overrides, opt.out_dir, jobs, [&](std::size_t done, const sim::RegressOutcome& o) {
        std::fprintf(stderr, "[%zu/%zu] %s %s\n", done, files.size(), o.name.c_str(),
                     o.error ? "ERROR" : (o.failures.empty() ? "pass" : "FAIL"));
      });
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
      sim::WriteFileAtomic(opt.junit_path, sim::JUnitReport(outs, total_s));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "armsim regress: %s\n", e.what());
      return kBadInput;
    }
  }
  if (errored) return kBadInput;
  return failed ? kExpectFailed : kOk;
}

}  // namespace armsim::apps
