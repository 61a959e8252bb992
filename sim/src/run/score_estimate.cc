#include "sim/run/score_estimate.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "run/run_csv.h"
#include "run/run_folder_csv.h"
#include "sim/external/estimate_csv.h"
#include "sim/io/chunked_reader.h"
#include "sim/io/errors.h"
#include "sim/io/file_names.h"
#include "sim/io/output_folder.h"
#include "sim/metrics/scoring.h"
#include "sim/model/arm_model.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace fs = std::filesystem;
namespace {

using run_folder::Lines;
using run_folder::Number;
using run_folder::ReadJsonFile;
using run_folder::Split;

// The truth columns of timeseries.csv, by name.
struct TruthColumns {
  std::size_t t = 0, q_upper[4], q_fore[4], elbow[3], wrist[3], flexion = 0, carrying = 0,
              pronation = 0;
  std::vector<std::size_t> joints;  // true_<joint>_deg, kArmJointNames order
  std::size_t count = 0;
};

TruthColumns FindColumns(const std::string& path, std::string_view line) {
  const run_folder::Header h(line);
  TruthColumns c;
  c.count = h.names.size();
  auto need = [&](const std::string& name) { return h.Need(name, path); };
  c.t = need("t_s");
  const char* wxyz[4] = {"w", "x", "y", "z"};
  const char* xyz[3] = {"x", "y", "z"};
  for (int k = 0; k < 4; ++k) {
    c.q_upper[k] = need(std::string("true_q_world_upper_") + wxyz[k]);
    c.q_fore[k] = need(std::string("true_q_world_fore_") + wxyz[k]);
  }
  for (int k = 0; k < 3; ++k) {
    c.elbow[k] = need(std::string("true_elbow_") + xyz[k] + "_m");
    c.wrist[k] = need(std::string("true_wrist_") + xyz[k] + "_m");
  }
  c.flexion = need("true_flexion_deg");
  c.carrying = need("true_carrying_deg");
  c.pronation = need("true_pronation_deg");
  for (const char* joint : kArmJointNames)
    c.joints.push_back(need(std::string("true_") + joint + "_deg"));
  return c;
}

TruthSample TruthRow(const TruthColumns& c, std::string_view line, const std::string& where) {
  const auto cells = Split(line);
  if (cells.size() != c.count)
    throw InputError(where + ": expected " + std::to_string(c.count) + " columns, got " +
                     std::to_string(cells.size()));
  auto num = [&](std::size_t i) { return Number(cells[i], where); };
  TruthSample t;
  t.t_s = num(c.t);
  t.q_world_upper = Eigen::Quaterniond(num(c.q_upper[0]), num(c.q_upper[1]), num(c.q_upper[2]),
                                       num(c.q_upper[3]));
  t.q_world_fore =
      Eigen::Quaterniond(num(c.q_fore[0]), num(c.q_fore[1]), num(c.q_fore[2]), num(c.q_fore[3]));
  t.q_world_imu_upper = t.q_world_upper, t.q_world_imu_fore = t.q_world_fore;
  for (int k = 0; k < 3; ++k) t.elbow_m[k] = num(c.elbow[k]), t.wrist_m[k] = num(c.wrist[k]);
  t.flexion_rad = num(c.flexion) * tracker::kRadPerDeg;
  t.carrying_rad = num(c.carrying) * tracker::kRadPerDeg;
  t.pronation_rad = num(c.pronation) * tracker::kRadPerDeg;
  for (std::size_t j = 0; j < c.joints.size(); ++j)
    t.q_rad[j] = num(c.joints[j]) * tracker::kRadPerDeg;
  return t;
}

}  // namespace

ScoreEstimateResult ScoreEstimate(const ScoreEstimateOptions& o) {
  const std::string metrics_path = (fs::path(o.run_dir) / "metrics.json").string();
  const std::string truth_path = (fs::path(o.run_dir) / "timeseries.csv").string();
  if (const std::string why = NotARegularFile(o.run_dir); why != "is a folder, not a file")
    throw InputError(o.run_dir + ": not a run folder (" + (why.empty() ? "a file" : why) + ")");
  const Json metrics = ReadJsonFile(metrics_path);
  double rate_hz = 0.0, scored_from_s = 0.0;
  tracker::ArmGeometry geometry;
  try {
    rate_hz = metrics.at("imu").at("upper").at("rate_hz").get<double>();
    if (metrics.contains("scoring"))
      scored_from_s = metrics["scoring"].at("scored_from_s").get<double>();
    const Json& t = metrics.at("tracker");
    if (t.contains("upper_length_m")) geometry.upper_length_m = t["upper_length_m"].get<double>();
    if (t.contains("fore_length_m")) geometry.fore_length_m = t["fore_length_m"].get<double>();
  } catch (const Json::exception& e) {
    throw InputError(metrics_path + ": not a run's metrics.json (" + e.what() + ")");
  }
  if (!(rate_hz > 0.0)) throw InputError(metrics_path + ": imu.upper.rate_hz must be > 0");
  const double tol = 0.25 / rate_hz;  // as the protocol: never the neighbouring sample

  const std::string name = o.name.empty() ? fs::path(o.estimate_path).stem().string() : o.name;
  Lines truth_lines(truth_path), est_lines(o.estimate_path);
  std::string_view line;
  if (!truth_lines.Next(line)) throw InputError(truth_path + ": empty");
  const TruthColumns cols = FindColumns(truth_path, line);
  if (!est_lines.Next(line))
    throw InputError(o.estimate_path + ": empty (expected the header " + kEstimateHeader + ")");
  EstimateCsvParser parser;
  try {
    parser.Header(line);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.estimate_path + ":1: " + e.what());
  }

  OutputFolder out(o.out_dir);
  AtomicFileWriter& ts = out.Stage("timeseries.csv");
  run_csv::CsvStream csv(ts, run_csv::TimeseriesHeader());
  ScoreAccumulator acc(scored_from_s);
  const tracker::ElbowRanges ranges;
  std::size_t rows = 0;
  bool have_truth = false;
  TruthSample truth;
  while (est_lines.Next(line)) {
    const std::string where = o.estimate_path + ":" + std::to_string(est_lines.number());
    if (line.empty()) continue;
    EstimateRow row;
    try {
      row = parser.Row(line);
    } catch (const std::invalid_argument& e) {
      throw InputError(where + ": " + e.what());
    }
    // the truth row of its time: truth rows before it have no estimate and are left out
    for (;;) {
      if (have_truth && std::abs(truth.t_s - row.t_s) <= tol) break;
      if (have_truth && truth.t_s > row.t_s + tol) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      ": t_s = %.9g has no truth sample in %s (rows in time "
                      "order, at the run's upper-arm sample times)",
                      row.t_s, truth_path.c_str());
        throw InputError(where + buf);
      }
      if (!truth_lines.Next(line)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, ": t_s = %.9g is after the run's last truth sample",
                      row.t_s);
        throw InputError(where + buf);
      }
      truth = TruthRow(cols, line, truth_path + ":" + std::to_string(truth_lines.number()));
      have_truth = true;
    }
    row.t_s = truth.t_s;
    const tracker::ArmEstimate e = ToArmEstimate(row, geometry, ranges);
    acc.Add(truth, e);
    run_csv::AppendTimeseriesRow(csv.text(), truth, e);
    csv.RowDone();
    have_truth = false;  // each truth row pairs once
    ++rows;
  }
  if (rows == 0) throw InputError(o.estimate_path + ": no estimate rows after the header");
  csv.Finish();

  ScoreEstimateResult r;
  r.rows = rows;
  r.score = acc.Result();
  r.score["estimate_file"] = o.estimate_path;
  r.score["run_dir"] = o.run_dir;
  r.score["name"] = name;
  // a run folder's metrics.json for render and plot: the run's, with this estimate's blocks
  Json m = metrics;
  for (const char* stale :
       {"comparison", "constraints", "alignment", "filter", "magnetic", "expect"})
    m.erase(stale);
  for (auto it = r.score.begin(); it != r.score.end(); ++it) m[it.key()] = *it;
  m["tracker"] = Json{{"variant", "external"},
                      {"name", name},
                      {"estimate_file", o.estimate_path},
                      {"upper_length_m", geometry.upper_length_m},
                      {"fore_length_m", geometry.fore_length_m}};
  out.Stage("score.json").Write(DumpJson(r.score) + "\n");
  out.Stage("metrics.json").Write(DumpJson(m) + "\n");
  out.Publish({"comparison.md", "video.mp4"});
  return r;
}

}  // namespace armsim::sim
