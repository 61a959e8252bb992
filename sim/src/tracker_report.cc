#include "sim/tracker_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

using tracker::kDegPerRad;

double Rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}
double Max(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

Json MountingBlock(const tracker::MountingEstimate& est, const Eigen::Quaterniond& truth) {
  Json j;
  j["valid"] = est.valid;
  j["message"] = est.message;
  const Eigen::Quaterniond used =
      est.valid ? est.q_segment_sensor : Eigen::Quaterniond::Identity();
  j["error_deg"] = truth.angularDistance(used) * kDegPerRad;
  j["injected_deg"] = truth.angularDistance(Eigen::Quaterniond::Identity()) * kDegPerRad;
  j["separation_deg"] = est.separation_rad * kDegPerRad;
  return j;
}

Json FilterBlock(const tracker::SegmentReport& r) {
  const Eigen::Vector3d b = r.gyr_bias_radps * kDegPerRad;
  return Json{{"samples", r.samples},
              {"rejected", r.rejected},
              {"mag_rejected", r.mag_rejected},
              {"rest_samples", r.rest_samples},
              {"gyro_bias_dps", {b.x(), b.y(), b.z()}}};
}

// heading error (BROAD split, tracker/rotation.h) of one segment at each scored sample.
double HeadingErrorDeg(const tracker::ArmEstimate& e, const TruthSample& t, bool upper) {
  return tracker::ErrorBetween(upper ? e.q_world_upper : e.q_world_fore,
                               upper ? t.q_world_upper : t.q_world_fore)
             .heading_rad *
         kDegPerRad;
}

// After the last disturbance of that IMU ends: how long until the heading error is back below 2°
// (0 when it is below at the end of the window; the rest of the run when it never is), its RMS
// over the rest of the run, and the largest heading error inside the windows.
Json MagneticBlock(const ImuConfig& imu, const tracker::ArmTrack& track,
                   const std::vector<TruthSample>& truth, bool upper) {
  constexpr double kRecoveredDeg = 2.0;
  double end_s = 0.0;
  for (const auto& d : imu.errors.mag.disturbances) end_s = std::max(end_s, d.end_s);
  double during = 0.0, sum_after = 0.0;
  double recovered_at_s = truth.empty() ? end_s : std::max(end_s, truth.back().t_s);
  bool recovered = false;
  std::size_t flagged = 0, after = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double err = HeadingErrorDeg(track.estimates[i], truth[i], upper);
    const double t = truth[i].t_s;
    bool inside = false;
    for (const auto& d : imu.errors.mag.disturbances) inside |= t >= d.start_s && t <= d.end_s;
    if (inside) during = std::max(during, err);
    if (t >= end_s) {
      if (!recovered && err < kRecoveredDeg) recovered = true, recovered_at_s = t;
      sum_after += err * err, ++after;
    }
    if (upper ? track.estimates[i].upper_mag_disturbed : track.estimates[i].fore_mag_disturbed)
      ++flagged;
  }
  return Json{{"disturbance_end_s", end_s},
              {"max_heading_error_during_deg", during},
              {"recovery_s", recovered_at_s - end_s},
              {"heading_error_after_rms_deg", after ? std::sqrt(sum_after / after) : 0.0},
              {"flagged_samples", flagged}};
}

}  // namespace

Json TrackerBlock(const TrackerConfig& c) {
  const tracker::ArmTrackerParams& p = c.params;
  Json j{{"variant", c.variant},
         {"filter", tracker::ToString(p.filter)},
         {"constraints", tracker::ToString(p.constraint)},
         {"alignment", tracker::ToString(p.alignment)},
         {"calibrate", c.calibrate}};
  if (p.filter == tracker::FilterKind::kEulerKf) {
    j["heading"] = p.upper.heading == tracker::HeadingMode::kPaper ? "paper" : "tilt_compensated";
    j["integration"] =
        p.upper.integration == tracker::GyroIntegration::kFirstOrder ? "first_order" : "trapezoidal";
  } else {
    j["estimate_gyro_bias"] = p.upper_q.estimate_gyro_bias;
  }
  return j;
}

// the `constraints` block over the scored samples (t ≥ warmup_s)
static Json ConstraintsBlock(const tracker::ArmTrack& track, double warmup_s) {
  std::vector<double> before, after;
  std::size_t held = 0;
  for (const tracker::ArmEstimate& e : track.estimates) {
    if (e.t_s < warmup_s) continue;
    before.push_back(e.violation_before_rad * kDegPerRad);
    after.push_back(e.violation_after_rad * kDegPerRad);
    held += e.held ? 1 : 0;
  }
  auto count_positive = [](const std::vector<double>& v) {
    return static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](double x) { return x > 0.0; }));
  };
  return Json{{"scored", before.size()},
              {"infeasible_before", count_positive(before)},
              {"infeasible_after", count_positive(after)},
              {"held", held},
              {"projected", track.projected},
              {"pseudo_updates", track.pseudo_updates},
              {"violation_before_rms_deg", Rms(before)},
              {"violation_before_max_deg", Max(before)},
              {"violation_after_rms_deg", Rms(after)},
              {"violation_after_max_deg", Max(after)}};
}

Json TrackBlocks(const Scenario& sc, const tracker::ArmTrack& track,
                 const std::vector<TruthSample>& truth, double warmup_s,
                 const Eigen::Quaterniond& true_upper_sensor,
                 const Eigen::Quaterniond& true_fore_sensor) {
  Json j;
  j["constraints"] = ConstraintsBlock(track, warmup_s);
  j["alignment"] = Json{{"upper", MountingBlock(track.upper.mounting, true_upper_sensor)},
                        {"fore", MountingBlock(track.fore.mounting, true_fore_sensor)}};
  j["filter"] = Json{{"upper", FilterBlock(track.upper)}, {"fore", FilterBlock(track.fore)}};
  Json magnetic;
  if (!sc.upper.errors.mag.disturbances.empty())
    magnetic["upper"] = MagneticBlock(sc.upper, track, truth, true);
  if (!sc.fore.errors.mag.disturbances.empty())
    magnetic["fore"] = MagneticBlock(sc.fore, track, truth, false);
  if (!magnetic.empty()) j["magnetic"] = magnetic;
  return j;
}

Json ComparisonRow(const ComparisonEntry& entry, const tracker::ArmTrack& track,
                   const std::vector<TruthSample>& truth, double warmup_s) {
  const Json s = Score(truth, track.estimates, warmup_s);
  Json row{{"name", entry.name}, {"tracker", TrackerBlock(entry.tracker)}};
  row["wrist_rmse_cm"] = s["position"]["wrist"]["rmse_3d_cm"];
  row["elbow_rmse_cm"] = s["position"]["elbow"]["rmse_3d_cm"];
  row["upper_rmse_deg"] = s["orientation"]["upper"]["rmse_deg"];
  row["fore_rmse_deg"] = s["orientation"]["fore"]["rmse_deg"];
  row["flexion_rmse_deg"] = s["angles"]["flexion_rmse_deg"];
  row["pronation_rmse_deg"] = s["angles"]["pronation_rmse_deg"];
  const Json c = ConstraintsBlock(track, warmup_s);
  row["violation_after_rms_deg"] = c["violation_after_rms_deg"];
  row["held"] = c["held"];
  row["projected"] = track.projected;
  return row;
}

std::string ComparisonMarkdown(const std::string& scenario_name, const Json& rows) {
  std::string s = "# Tracker comparison: " + scenario_name + "\n\n";
  s += "Every tracker ran on the very same measured signals (metrics.json, `comparison`).\n\n";
  s += "| tracker | wrist RMSE cm | elbow RMSE cm | upper deg | fore deg | flexion deg | "
       "violation after (RMS deg) | held | projected |\n";
  s += "|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const Json& r : rows) {
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %.2f | %.2f | %.2f | %.3f | %zu | %zu |\n",
                  r["name"].get<std::string>().c_str(), r["wrist_rmse_cm"].get<double>(),
                  r["elbow_rmse_cm"].get<double>(), r["upper_rmse_deg"].get<double>(),
                  r["fore_rmse_deg"].get<double>(), r["flexion_rmse_deg"].get<double>(),
                  r["violation_after_rms_deg"].get<double>(), r["held"].get<std::size_t>(),
                  r["projected"].get<std::size_t>());
    s += buf;
  }
  return s;
}

const std::vector<std::string>& TrackMetricPaths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> out;
    for (const char* k :
         {"scored", "infeasible_before", "infeasible_after", "held", "projected",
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

}  // namespace armsim::sim
