#include "sim/metrics/scoring.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "sim/calibration/bench_calibration.h"
#include "sim/calibration/calibration_run.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

using tracker::kDegPerRad;

double RmsOf(double sum_sq, std::size_t n) {
  return n == 0 ? 0.0 : std::sqrt(sum_sq / static_cast<double>(n));
}

}  // namespace

void AxisAccumulator::Add(double e) {
  ++n_;
  sum_abs_ += std::abs(e);
  sum_sq_ += e * e;
  const double d = e - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (e - mean_);
}

AxisStats AxisAccumulator::Stats() const {
  AxisStats st;
  if (n_ == 0) return st;
  const double n = static_cast<double>(n_);
  st.mean_abs_cm = sum_abs_ / n;
  st.std_cm = std::sqrt(std::max(0.0, m2_) / n);  // population
  st.rms_cm = std::sqrt(sum_sq_ / n);
  return st;
}

AxisStats AxisStatsOf(const std::vector<double>& e) {
  AxisAccumulator a;
  for (double x : e) a.Add(x);
  return a.Stats();
}

void SlopeAccumulator::Add(double t, double y) {
  ++n_;
  st_ += t, sy_ += y, stt_ += t * t, sty_ += t * y;
}

double SlopeAccumulator::PerMinute() const {
  const double n = static_cast<double>(n_);
  const double den = n * stt_ - st_ * st_;
  return (n_ > 1 && den > 0.0) ? 60.0 * (n * sty_ - st_ * sy_) / den : 0.0;
}

void ScoreAccumulator::Add(const TruthSample& tr, const tracker::ArmEstimate& es) {
  if (std::abs(tr.t_s - es.t_s) > 1e-9)
    throw std::invalid_argument("truth and estimate times differ");
  ++total_;
  if (tr.t_s < warmup_s_) return;
  ++scored_;
  // segment orientations: the tracker's (sensor = segment unless it estimates the mounting)
  // against the true segment's, so an unestimated mounting rotation counts as error
  for (auto [a, q_est, q_true] : {std::tuple{&upper_, es.q_world_upper, tr.q_world_upper},
                                  std::tuple{&fore_, es.q_world_fore, tr.q_world_fore}}) {
    const tracker::OrientationError oe = tracker::ErrorBetween(q_est, q_true);
    a->sum_total += oe.total_rad * oe.total_rad;
    a->sum_heading += oe.heading_rad * oe.heading_rad;
    a->sum_inclination += oe.inclination_rad * oe.inclination_rad;
    a->max = std::max(a->max, oe.total_rad);
    a->drift.Add(tr.t_s, oe.total_rad);  // drift: the total error's least-squares slope
  }
  {
    const Eigen::Quaterniond rel_est = es.q_world_upper.conjugate() * es.q_world_fore;
    const Eigen::Quaterniond rel_true = tr.q_world_upper.conjugate() * tr.q_world_fore;
    const double e = rel_est.angularDistance(rel_true);
    sum_rel_sq_ += e * e, sum_rel_abs_ += e, max_rel_ = std::max(max_rel_, e);
  }
  for (auto [p, err] : {std::pair{&elbow_, Eigen::Vector3d(es.pose.elbow_m - tr.elbow_m)},
                        std::pair{&wrist_, Eigen::Vector3d(es.pose.wrist_m - tr.wrist_m)}}) {
    for (int k = 0; k < 3; ++k) p->axis[k].Add(100.0 * err[k]);
    p->sum_sq += err.squaredNorm();
    p->max = std::max(p->max, err.norm());
    p->drift.Add(tr.t_s, 100.0 * err.norm());  // drift: the 3-D error's least-squares slope
  }
  auto sq = [](double x) { return x * x; };
  sum_flexion_ += sq(tracker::WrapAngle(es.angles.flexion_rad - tr.flexion_rad));
  sum_pronation_ += sq(tracker::WrapAngle(es.angles.pronation_rad - tr.pronation_rad));
  sum_carrying_ += sq(tracker::WrapAngle(es.angles.carrying_rad - tr.carrying_rad));
}

Json ScoreAccumulator::Result() const {
  auto orientation = [&](const Angle& a) {
    return Json{{"rmse_deg", RmsOf(a.sum_total, scored_) * kDegPerRad},
                {"heading_rmse_deg", RmsOf(a.sum_heading, scored_) * kDegPerRad},
                {"inclination_rmse_deg", RmsOf(a.sum_inclination, scored_) * kDegPerRad},
                {"max_deg", a.max * kDegPerRad},
                {"drift_deg_per_min", a.drift.PerMinute() * kDegPerRad}};
  };
  auto position = [&](const Position& p) {
    Json block;
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const AxisStats st = p.axis[k].Stats();
      block[axes[k]] =
          Json{{"mean_abs_cm", st.mean_abs_cm}, {"std_cm", st.std_cm}, {"rms_cm", st.rms_cm}};
    }
    block["rmse_3d_cm"] =
        100.0 * std::sqrt(p.sum_sq / static_cast<double>(std::max<std::size_t>(1, scored_)));
    block["max_3d_cm"] = 100.0 * p.max;
    block["drift_cm_per_min"] = p.drift.PerMinute();
    return block;
  };
  Json j;
  j["orientation"] =
      Json{{"upper", orientation(upper_)},
           {"fore", orientation(fore_)},
           {"relative",
            Json{{"rmse_deg", RmsOf(sum_rel_sq_, scored_) * kDegPerRad},
                 {"mean_abs_deg",
                  scored_ == 0 ? 0.0 : sum_rel_abs_ / static_cast<double>(scored_) * kDegPerRad},
                 {"max_deg", max_rel_ * kDegPerRad}}}};
  j["position"] = Json{{"elbow", position(elbow_)}, {"wrist", position(wrist_)}};
  j["angles"] = Json{{"flexion_rmse_deg", RmsOf(sum_flexion_, scored_) * kDegPerRad},
                     {"pronation_rmse_deg", RmsOf(sum_pronation_, scored_) * kDegPerRad},
                     {"carrying_rmse_deg", RmsOf(sum_carrying_, scored_) * kDegPerRad}};
  j["samples"] = Json{{"total", total_}, {"scored", scored_}};
  return j;
}

Json Score(const std::vector<TruthSample>& truth, const std::vector<tracker::ArmEstimate>& est,
           double warmup_s) {
  if (truth.size() != est.size())
    throw std::invalid_argument("truth and estimate differ in length");
  ScoreAccumulator acc(warmup_s);
  for (std::size_t i = 0; i < truth.size(); ++i) acc.Add(truth[i], est[i]);
  return acc.Result();
}

}  // namespace armsim::sim
