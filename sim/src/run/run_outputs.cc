#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "run/run_csv.h"
#include "sim/io/atomic_file.h"
#include "sim/io/csv_format.h"
#include "sim/io/errors.h"
#include "sim/io/json.h"
#include "sim/model/arm_model.h"
#include "sim/run/run.h"
#include "sim/run/run_columns.h"
#include "sim/run/tracker_report.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace fs = std::filesystem;

const char* const kImuCsvHeader =
    "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,"
    "mag_z_uT";

const std::vector<std::string>& ImuColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    std::string h = kImuCsvHeader;
    for (std::size_t b = 0, e; b <= h.size(); b = e + 1) {
      e = h.find(',', b);
      if (e == std::string::npos) e = h.size();
      c.push_back(h.substr(b, e - b));
    }
    return c;
  }();
  return columns;
}

void AppendImuValues(const tracker::ImuSample& x, std::vector<double>& out) {
  out.push_back(x.t_s);
  for (const Eigen::Vector3d* v : {&x.gyr_radps, &x.acc_mps2, &x.mag_uT})
    out.insert(out.end(), v->data(), v->data() + 3);
}

const std::vector<std::string>& TimeseriesColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"t_s"};
    auto add = [&c](std::initializer_list<const char*> parts) {
      std::string name;
      for (const char* p : parts) name += p;
      c.push_back(std::move(name));
    };
    for (const char* who : {"true", "est"}) {
      for (const char* seg : {"upper", "fore"})
        for (const char* k : {"w", "x", "y", "z"}) add({who, "_q_world_", seg, "_", k});
      for (const char* joint : {"elbow", "wrist"})
        for (const char* k : {"x", "y", "z"}) add({who, "_", joint, "_", k, "_m"});
      for (const char* a : {"flexion", "carrying", "pronation"}) add({who, "_", a, "_deg"});
    }
    for (const char* err : {"err_upper_deg", "err_fore_deg", "err_elbow_cm", "err_wrist_cm"})
      add({err});
    for (const char* joint : kArmJointNames) add({"true_", joint, "_deg"});
    return c;
  }();
  return columns;
}

void AppendTimeseriesValues(const TruthSample& t, const tracker::ArmEstimate& e,
                            std::vector<double>& out) {
  using tracker::kDegPerRad;
  auto quat = [&out](const Eigen::Quaterniond& q) {
    double wxyz[4];
    tracker::QuatToWxyz(q, wxyz);
    out.insert(out.end(), wxyz, wxyz + 4);
  };
  auto vec = [&out](const Eigen::Vector3d& v) { out.insert(out.end(), v.data(), v.data() + 3); };
  out.push_back(t.t_s);
  quat(t.q_world_upper);
  quat(t.q_world_fore);
  vec(t.elbow_m);
  vec(t.wrist_m);
  for (double a : {t.flexion_rad, t.carrying_rad, t.pronation_rad}) out.push_back(a * kDegPerRad);
  quat(e.q_world_upper);
  quat(e.q_world_fore);
  vec(e.pose.elbow_m);
  vec(e.pose.wrist_m);
  for (double a : {e.angles.flexion_rad, e.angles.carrying_rad, e.angles.pronation_rad})
    out.push_back(a * kDegPerRad);
  out.push_back(tracker::ErrorBetween(e.q_world_upper, t.q_world_upper).total_rad * kDegPerRad);
  out.push_back(tracker::ErrorBetween(e.q_world_fore, t.q_world_fore).total_rad * kDegPerRad);
  out.push_back(100.0 * (e.pose.elbow_m - t.elbow_m).norm());
  out.push_back(100.0 * (e.pose.wrist_m - t.wrist_m).norm());
  for (double q : t.q_rad) out.push_back(q * kDegPerRad);
}

namespace run_csv {
namespace {

// Appends `values` as one CSV row, shortest round-trip numbers (WriteShortest into a stack
// buffer: no string per value); `values` is cleared for reuse.
void AppendRow(std::string& s, std::vector<double>& values) {
  char buf[kMaxCsvField];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) s += ',';
    s.append(buf, WriteShortest(buf, values[i]));
  }
  s += '\n';
  values.clear();
}

std::string HeaderLine(const std::vector<std::string>& columns) {
  std::string s;
  for (const std::string& c : columns) s += (s.empty() ? "" : ","), s += c;
  s += '\n';
  return s;
}

}  // namespace

void AppendImuRow(std::string& s, const tracker::ImuSample& x) {
  thread_local std::vector<double> values;
  AppendImuValues(x, values);
  AppendRow(s, values);
}

std::string TimeseriesHeader() { return HeaderLine(TimeseriesColumns()); }

void AppendTimeseriesRow(std::string& s, const TruthSample& t, const tracker::ArmEstimate& e) {
  thread_local std::vector<double> values;
  AppendTimeseriesValues(t, e, values);
  AppendRow(s, values);
}

}  // namespace run_csv

using run_csv::AppendImuRow;
using run_csv::AppendTimeseriesRow;
using run_csv::TimeseriesHeader;
using run_csv::WriteCsv;

std::string ImuCsv(const std::vector<tracker::ImuSample>& samples) {
  std::string s = kImuCsvHeader;
  s += '\n';
  s.reserve(samples.size() * 200);
  for (const auto& x : samples) AppendImuRow(s, x);
  return s;
}

void WriteRunOutputs(const RunResult& run, OutputFolder& folder,
                     const std::vector<std::string>& stale) {
  std::error_code ec;
  const bool streamed =
      !run.streamed_to.empty() && fs::equivalent(run.streamed_to, folder.dir(), ec);
  if (!streamed) {
    const std::string imu_header = std::string(kImuCsvHeader) + "\n";
    for (const auto& [name, samples] :
         {std::pair{"imu_upper.csv", &run.upper}, std::pair{"imu_fore.csv", &run.fore}}) {
      const std::vector<tracker::ImuSample>& rows = *samples;  // a binding is not captured
      WriteCsv(folder.Stage(name), imu_header, rows.size(),
               [&rows](std::string& s, std::size_t i) { AppendImuRow(s, rows[i]); });
    }
    WriteCsv(folder.Stage("timeseries.csv"), TimeseriesHeader(), run.truth.size(),
             [&](std::string& s, std::size_t i) {
               AppendTimeseriesRow(s, run.truth[i], run.estimate[i]);
             });
  }
  if (run.metrics.contains("comparison"))
    folder.Stage("comparison.md")
        .Write(ComparisonMarkdown(run.scenario.name, run.metrics["comparison"]));
  // metrics last: its presence marks a complete run folder
  folder.Stage("metrics.json").Write(DumpJson(run.metrics) + "\n");
  std::vector<std::string> gone = stale;
  gone.push_back("comparison.md");  // an earlier run's, when this one compared nothing
  folder.Publish(gone);
}

void WriteRunOutputs(const RunResult& run, const std::string& dir) {
  OutputFolder folder(dir);
  WriteRunOutputs(run, folder);
}

}  // namespace armsim::sim
