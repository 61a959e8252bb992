#include "sim/run/seed_study.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>

#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/json.h"
#include "sim/io/output_folder.h"
#include "sim/metrics/metric_catalogue.h"
#include "sim/run/run.h"

namespace armsim::sim {
namespace {

namespace fs = std::filesystem;

struct Spread {
  double median = 0.0, worst = 0.0, best = 0.0;
};

// median (mean of the middle two for an even count), largest and smallest.
Spread SpreadOf(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.worst = v.back();
  s.best = v.front();
  return s;
}

Json SpreadJson(const std::vector<double>& v) {
  const Spread s = SpreadOf(v);
  return Json{{"median", s.median}, {"worst", s.worst}, {"best", s.best}};
}

// the headline metrics of the table, in this order
constexpr const char* kHeadline[][2] = {
    {"position.wrist.rmse_3d_cm", "wrist RMSE cm"},
    {"position.elbow.rmse_3d_cm", "elbow RMSE cm"},
    {"orientation.upper.rmse_deg", "upper deg"},
    {"orientation.fore.rmse_deg", "fore deg"},
};
constexpr const char* kRowMetrics[] = {"wrist_rmse_cm", "elbow_rmse_cm", "upper_rmse_deg",
                                       "fore_rmse_deg"};

}  // namespace

SeedStudy RunSeedStudy(const Scenario& sc, const SeedStudyOptions& o) {
  const std::string& out_dir = o.out_dir;
  std::map<std::string, std::vector<double>> metrics;  // dotted path → per seed
  std::map<std::string, std::map<std::string, std::vector<double>>> rows;  // variant → metric
  std::vector<std::string> row_order;
  SeedStudy study;
  std::vector<std::string>& failures = study.failures;
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "seeds", ec);
  if (ec) throw OutputError(out_dir + ": cannot create output folder: " + ec.message());
  const FolderLock lock(out_dir);  // one study at a time writes the folder
  for (int k = 0; k < o.count; ++k) {
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(k);
    if (o.progress) o.progress(seed, k, o.count);
    RunOptions options;
    options.seed = seed;
    options.keep_series = false;  // only the metrics are kept
    const RunResult run = RunScenario(sc, options);
    for (const std::string& path : MetricPaths())
      if (const Json* v = FindMetric(run.metrics, path)) metrics[path].push_back(v->get<double>());
    if (run.metrics.contains("comparison")) {
      for (const Json& r : run.metrics["comparison"]) {
        const std::string name = r["name"].get<std::string>();
        if (!rows.count(name)) row_order.push_back(name);
        for (const char* m : kRowMetrics) rows[name][m].push_back(r[m].get<double>());
      }
    }
    for (const std::string& f : run.failures)
      failures.push_back("seed " + std::to_string(seed) + ": " + f);
    WriteFileAtomic(
        (fs::path(out_dir) / "seeds" / ("seed_" + std::to_string(seed) + ".json")).string(),
        DumpJson(run.metrics) + "\n");
  }

  Json summary;
  summary["scenario"] = sc.name;
  summary["scenario_file"] = sc.file;
  summary["seeds"] = Json{{"first", o.first_seed}, {"count", o.count}};
  for (const auto& [path, v] : metrics) summary["metrics"][path] = SpreadJson(v);
  for (const std::string& name : row_order)
    for (const char* m : kRowMetrics) summary["comparison"][name][m] = SpreadJson(rows[name][m]);
  summary["expect"] = Json{{"passed", failures.empty()}, {"failures", failures}};

  std::string& md = study.markdown;
  md = "# " + sc.name + " over " + std::to_string(o.count) + " seeds (" +
       std::to_string(o.first_seed) + "…" +
       std::to_string(o.first_seed + static_cast<std::uint64_t>(o.count) - 1) +
       "): median / worst\n\n";
  char buf[512];
  md += "| metric | median | worst |\n|---|---|---|\n";
  for (const auto& h : kHeadline) {
    if (!metrics.count(h[0])) continue;
    const Spread s = SpreadOf(metrics[h[0]]);
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f |\n", h[1], s.median, s.worst);
    md += buf;
  }
  if (!row_order.empty()) {
    md +=
        "\n| tracker | wrist cm median | wrist cm worst | elbow cm median | elbow cm worst | upper "
        "deg median | fore deg median |\n|---|---|---|---|---|---|---|\n";
    for (const std::string& name : row_order) {
      auto& r = rows[name];
      const Spread w = SpreadOf(r["wrist_rmse_cm"]), e = SpreadOf(r["elbow_rmse_cm"]);
      std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %.3f | %.3f | %.2f | %.2f |\n",
                    name.c_str(), w.median, w.worst, e.median, e.worst,
                    SpreadOf(r["upper_rmse_deg"]).median, SpreadOf(r["fore_rmse_deg"]).median);
      md += buf;
    }
  }
  md += failures.empty() ? "\nEvery seed met every expectation.\n"
                         : "\n" + std::to_string(failures.size()) + " expectation(s) missed.\n";
  WriteFileAtomic((fs::path(out_dir) / "seeds.md").string(), md);
  WriteFileAtomic((fs::path(out_dir) / "seeds.json").string(), DumpJson(summary) + "\n");
  return study;
}

}  // namespace armsim::sim
