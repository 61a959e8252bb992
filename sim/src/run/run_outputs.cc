#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "run/run_csv.h"
#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/json.h"
#include "sim/model/arm_model.h"
#include "sim/run/run.h"
#include "sim/run/tracker_report.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace fs = std::filesystem;

const char* const kImuCsvHeader =
    "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,mag_x_uT,mag_y_uT,"
    "mag_z_uT";

namespace run_csv {
namespace {

void Append(std::string& s, double v) { s += FormatDouble(v); }
void AppendVec(std::string& s, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) s += ',', Append(s, v[i]);
}
void AppendQuat(std::string& s, const Eigen::Quaterniond& q) {
  double wxyz[4];
  tracker::QuatToWxyz(q, wxyz);
  for (double c : wxyz) s += ',', Append(s, c);
}

}  // namespace

void AppendImuRow(std::string& s, const tracker::ImuSample& x) {
  Append(s, x.t_s);
  AppendVec(s, x.gyr_radps);
  AppendVec(s, x.acc_mps2);
  AppendVec(s, x.mag_uT);
  s += '\n';
}

std::string TimeseriesHeader() {
  std::string s = "t_s";
  for (const char* who : {"true", "est"}) {
    for (const char* seg : {"upper", "fore"})
      for (const char* c : {"w", "x", "y", "z"})
        s += std::string(",") + who + "_q_world_" + seg + "_" + c;
    for (const char* joint : {"elbow", "wrist"})
      for (const char* c : {"x", "y", "z"})
        s += std::string(",") + who + "_" + joint + "_" + c + "_m";
    for (const char* a : {"flexion", "carrying", "pronation"})
      s += std::string(",") + who + "_" + a + "_deg";
  }
  s += ",err_upper_deg,err_fore_deg,err_elbow_cm,err_wrist_cm";
  for (const char* joint : kArmJointNames) s += std::string(",true_") + joint + "_deg";
  s += '\n';
  return s;
}

void AppendTimeseriesRow(std::string& s, const TruthSample& t, const tracker::ArmEstimate& e) {
  using tracker::kDegPerRad;
  Append(s, t.t_s);
  AppendQuat(s, t.q_world_upper);
  AppendQuat(s, t.q_world_fore);
  AppendVec(s, t.elbow_m);
  AppendVec(s, t.wrist_m);
  for (double a : {t.flexion_rad, t.carrying_rad, t.pronation_rad})
    s += ',', Append(s, a * kDegPerRad);
  AppendQuat(s, e.q_world_upper);
  AppendQuat(s, e.q_world_fore);
  AppendVec(s, e.pose.elbow_m);
  AppendVec(s, e.pose.wrist_m);
  for (double a : {e.angles.flexion_rad, e.angles.carrying_rad, e.angles.pronation_rad})
    s += ',', Append(s, a * kDegPerRad);
  s += ',',
      Append(s, tracker::ErrorBetween(e.q_world_upper, t.q_world_upper).total_rad * kDegPerRad);
  s += ',', Append(s, tracker::ErrorBetween(e.q_world_fore, t.q_world_fore).total_rad * kDegPerRad);
  s += ',', Append(s, 100.0 * (e.pose.elbow_m - t.elbow_m).norm());
  s += ',', Append(s, 100.0 * (e.pose.wrist_m - t.wrist_m).norm());
  for (double q : t.q_rad) s += ',', Append(s, q * kDegPerRad);
  s += '\n';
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
