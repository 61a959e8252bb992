#include "sim/scoring.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/bench_calibration.h"
#include "sim/calibration_run.h"
#include "sim/tracker_report.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

using tracker::kDegPerRad;

struct AngleSeries {
  std::vector<double> total, heading, inclination;
};

// least-squares slope of y over t, per minute (0 for fewer than two samples).
double SlopePerMin(const std::vector<double>& t_s, const std::vector<double>& y) {
  const double n = static_cast<double>(y.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    st += t_s[i], sy += y[i], stt += t_s[i] * t_s[i], sty += t_s[i] * y[i];
  const double den = n * stt - st * st;
  return (y.size() > 1 && den > 0.0) ? 60.0 * (n * sty - st * sy) / den : 0.0;
}

Json OrientationBlock(const AngleSeries& s, const std::vector<double>& t_s) {
  auto rms = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x * x;
    return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
  };
  const double mx = s.total.empty() ? 0.0 : *std::max_element(s.total.begin(), s.total.end());
  return Json{{"rmse_deg", rms(s.total) * kDegPerRad},
              {"heading_rmse_deg", rms(s.heading) * kDegPerRad},
              {"inclination_rmse_deg", rms(s.inclination) * kDegPerRad},
              {"max_deg", mx * kDegPerRad},
              // drift: least-squares slope of the total error over time
              {"drift_deg_per_min", SlopePerMin(t_s, s.total) * kDegPerRad}};
}

Json PositionBlock(const std::vector<Eigen::Vector3d>& err_m, const std::vector<double>& t_s) {
  Json block;
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> e(err_m.size());
    for (std::size_t i = 0; i < err_m.size(); ++i) e[i] = 100.0 * err_m[i][a];
    const AxisStats st = AxisStatsOf(e);
    block[axes[a]] =
        Json{{"mean_abs_cm", st.mean_abs_cm}, {"std_cm", st.std_cm}, {"rms_cm", st.rms_cm}};
  }
  double sum = 0.0, mx = 0.0;
  for (const auto& e : err_m) {
    sum += e.squaredNorm();
    mx = std::max(mx, e.norm());
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, err_m.size()));
  block["rmse_3d_cm"] = 100.0 * std::sqrt(sum / n);
  block["max_3d_cm"] = 100.0 * mx;
  // drift: least-squares slope of the 3-D error over time
  std::vector<double> e3(err_m.size());
  for (std::size_t i = 0; i < err_m.size(); ++i) e3[i] = 100.0 * err_m[i].norm();
  block["drift_cm_per_min"] = SlopePerMin(t_s, e3);
  return block;
}

double Rmse(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

AxisStats AxisStatsOf(const std::vector<double>& e) {
  AxisStats st;
  if (e.empty()) return st;
  const double n = static_cast<double>(e.size());
  double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0;
  for (double x : e) sum += x, sum_abs += std::abs(x), sum_sq += x * x;
  const double mean = sum / n;
  double var = 0.0;
  for (double x : e) var += (x - mean) * (x - mean);
  st.mean_abs_cm = sum_abs / n;
  st.std_cm = std::sqrt(var / n);
  st.rms_cm = std::sqrt(sum_sq / n);
  return st;
}

Json Score(const std::vector<TruthSample>& truth, const std::vector<tracker::ArmEstimate>& est,
           double warmup_s) {
  if (truth.size() != est.size())
    throw std::invalid_argument("truth and estimate differ in length");
  AngleSeries upper, fore;
  std::vector<Eigen::Vector3d> elbow_err, wrist_err;
  std::vector<double> t_s, flex, pron, carry;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const TruthSample& tr = truth[i];
    const tracker::ArmEstimate& es = est[i];
    if (std::abs(tr.t_s - es.t_s) > 1e-9)
      throw std::invalid_argument("truth and estimate times differ");
    if (tr.t_s < warmup_s) continue;
    t_s.push_back(tr.t_s);
    // segment orientations: the tracker's (sensor = segment unless it estimates the mounting)
    // against the true segment's, so an unestimated mounting rotation counts as error
    for (auto [series, q_est, q_true] : {std::tuple{&upper, es.q_world_upper, tr.q_world_upper},
                                         std::tuple{&fore, es.q_world_fore, tr.q_world_fore}}) {
      const tracker::OrientationError oe = tracker::ErrorBetween(q_est, q_true);
      series->total.push_back(oe.total_rad);
      series->heading.push_back(oe.heading_rad);
      series->inclination.push_back(oe.inclination_rad);
    }
    elbow_err.push_back(es.pose.elbow_m - tr.elbow_m);
    wrist_err.push_back(es.pose.wrist_m - tr.wrist_m);
    flex.push_back(tracker::WrapAngle(es.angles.flexion_rad - tr.flexion_rad));
    pron.push_back(tracker::WrapAngle(es.angles.pronation_rad - tr.pronation_rad));
    carry.push_back(tracker::WrapAngle(es.angles.carrying_rad - tr.carrying_rad));
  }
  Json j;
  j["orientation"] =
      Json{{"upper", OrientationBlock(upper, t_s)}, {"fore", OrientationBlock(fore, t_s)}};
  j["position"] =
      Json{{"elbow", PositionBlock(elbow_err, t_s)}, {"wrist", PositionBlock(wrist_err, t_s)}};
  j["angles"] = Json{{"flexion_rmse_deg", Rmse(flex) * kDegPerRad},
                     {"pronation_rmse_deg", Rmse(pron) * kDegPerRad},
                     {"carrying_rmse_deg", Rmse(carry) * kDegPerRad}};
  j["samples"] = Json{{"total", truth.size()}, {"scored", t_s.size()}};
  return j;
}

namespace {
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
    // written only by runs with a `calibration:` block (sim/calibration_run.h)
    for (const std::string& k : CalibrationMetricPaths()) out.push_back(k);
    // written only for IMUs with `bench_calibration` (sim/bench_calibration.h)
    for (const std::string& k : BenchCalibrationMetricPaths()) out.push_back(k);
    // constraints, alignment, filter and magnetic blocks (sim/tracker_report.h)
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
