#include "sim/metrics/metric_catalogue.h"

#include <algorithm>
#include <sstream>

#include "sim/calibration/bench_calibration.h"
#include "sim/calibration/calibration_run.h"
#include "sim/metrics/scoring.h"

namespace armsim::sim {
namespace {

// the blocks the run adds beside Score's for each tracker (sim/run/tracker_report.h)
const std::vector<std::string>& TrackMetricPaths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> out;
    for (const char* k : {"scored", "infeasible_before", "infeasible_after", "held", "projected",
                          "pseudo_updates", "violation_before_rms_deg", "violation_before_max_deg",
                          "violation_after_rms_deg", "violation_after_max_deg"})
      out.push_back(std::string("constraints.") + k);
    for (const char* seg : {"upper", "fore"}) {
      for (const char* k : {"error_deg", "injected_deg", "separation_deg"})
        out.push_back(std::string("alignment.") + seg + "." + k);
      for (const char* k : {"samples", "rejected", "mag_rejected", "rest_samples"})
        out.push_back(std::string("filter.") + seg + "." + k);
      for (const char* k : {"disturbance_end_s", "max_heading_error_during_deg", "recovery_s",
                            "heading_error_after_rms_deg", "flagged_samples"})
        out.push_back(std::string("magnetic.") + seg + "." + k);
    }
    return out;
  }();
  return paths;
}

void Flatten(const Json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      Flatten(*it, key, out);
    else if (it->is_number())
      out.push_back(key);
  }
}

}  // namespace

const std::vector<std::string>& MetricPaths() {
  static const std::vector<std::string> paths = [] {
    // score a one-sample run: the shape of the output does not depend on the values
    TruthSample t;
    t.q_world_upper = t.q_world_fore = t.q_world_imu_upper = t.q_world_imu_fore =
        Eigen::Quaterniond::Identity();
    t.elbow_m = t.wrist_m = Eigen::Vector3d::Zero();
    std::vector<std::string> out;
    Flatten(Score({t}, {tracker::ArmEstimate{}}, 0.0), "", out);
    for (const char* k : {"timing.wall_s", "timing.simulated_s", "timing.realtime_factor"})
      out.push_back(k);
    // each sensor's share of samples at full scale (sim/run/run.cc): `expect:` can bound them
    for (const char* seg : {"upper", "fore"})
      for (const char* sensor : {"accel", "gyro", "mag"})
        out.push_back(std::string("imu.") + seg + ".saturated_fraction." + sensor);
    // written only by runs with a `calibration:` block (sim/calibration/calibration_run.h)
    for (const std::string& k : CalibrationMetricPaths()) out.push_back(k);
    // written only for IMUs with `bench_calibration` (sim/calibration/bench_calibration.h)
    for (const std::string& k : BenchCalibrationMetricPaths()) out.push_back(k);
    // the tracker's constraints, alignment, filter and magnetic blocks
    for (const std::string& k : TrackMetricPaths()) out.push_back(k);
    return out;
  }();
  return paths;
}

bool IsKnownMetric(const std::string& dotted) {
  const auto& p = MetricPaths();
  return std::find(p.begin(), p.end(), dotted) != p.end();
}

const Json* FindMetric(const Json& metrics, const std::string& dotted) {
  const Json* cur = &metrics;
  std::stringstream ss(dotted);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!cur->is_object()) return nullptr;
    auto it = cur->find(part);
    if (it == cur->end()) return nullptr;
    cur = &*it;
  }
  return cur->is_number() ? cur : nullptr;
}

}  // namespace armsim::sim
