#include "sim/run/tracker_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>

#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

using tracker::kDegPerRad;

Json MountingBlock(const tracker::MountingEstimate& est, const Eigen::Quaterniond& truth) {
  Json j;
  j["valid"] = est.valid;
  j["message"] = est.message;
  const Eigen::Quaterniond used = est.valid ? est.q_segment_sensor : Eigen::Quaterniond::Identity();
  j["error_deg"] = truth.angularDistance(used) * kDegPerRad;
  // the segment orientation the tracker reports is the true one ⊗ Exp(e), e in the segment frame:
  // q_ws·used⁻¹ = (q_ws·truth⁻¹)·(truth·used⁻¹)
  const Eigen::Vector3d e = tracker::RotationVectorFromQuat(truth * used.conjugate()) * kDegPerRad;
  j["error_segment_deg"] = {e.x(), e.y(), e.z()};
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

}  // namespace

Json TrackerBlock(const TrackerConfig& c) {
  const tracker::ArmTrackerParams& p = c.params;
  if (c.external) {
    const ExternalTrackerSpec& e = *c.external;
    return Json{{"variant", "external"},
                {"name", ExternalTracker::Name(e)},
                {"command", e.command},
                {"timeout_s", e.timeout_s},
                {"upper_length_m", p.geometry.upper_length_m},
                {"fore_length_m", p.geometry.fore_length_m},
                {"calibrate", c.calibrate}};
  }
  const tracker::FilterKind kind = tracker::KindOf(p.upper);
  Json j{{"variant", c.variant},
         {"filter", tracker::ToString(kind)},
         {"constraints", tracker::ToString(p.constraint)},
         {"alignment", tracker::ToString(p.alignment)},
         {"calibrate", c.calibrate},
         {"upper_length_m", p.geometry.upper_length_m},
         {"fore_length_m", p.geometry.fore_length_m}};
  if (const auto* kf = std::get_if<tracker::EulerKfParams>(&p.upper)) {
    j["heading"] = kf->heading == tracker::HeadingMode::kPaper ? "paper" : "tilt_compensated";
    j["integration"] =
        kf->integration == tracker::GyroIntegration::kFirstOrder ? "first_order" : "trapezoidal";
  } else {
    j["estimate_gyro_bias"] = std::get<tracker::QuatFilterParams>(p.upper).estimate_gyro_bias;
  }
  return j;
}

TrackScorer::TrackScorer(const Scenario& sc, double warmup_s)
    : warmup_s_(warmup_s), score_(warmup_s) {
  int unit = 0;
  for (const ImuConfig* imu : {&sc.upper, &sc.fore}) {
    Magnetic& m = magnetic_[unit++];
    m.on = !imu->errors.mag.disturbances.empty();
    for (const auto& d : imu->errors.mag.disturbances) {
      m.windows_s.emplace_back(d.start_s, d.end_s);
      m.end_s = std::max(m.end_s, d.end_s);
    }
  }
}

void TrackScorer::Add(const TruthSample& truth, const tracker::ArmEstimate& e) {
  score_.Add(truth, e);
  if (e.t_s >= warmup_s_) {
    Constraints& c = constraints_;
    const double before = e.violation_before_rad * kDegPerRad;
    const double after = e.violation_after_rad * kDegPerRad;
    ++c.scored;
    c.infeasible_before += before > 0.0 ? 1 : 0;
    c.infeasible_after += after > 0.0 ? 1 : 0;
    c.held += e.held ? 1 : 0;
    c.sum_before += before * before, c.max_before = std::max(c.max_before, before);
    c.sum_after += after * after, c.max_after = std::max(c.max_after, after);
  }
  // After the last disturbance of that IMU ends: how long until the heading error is back below
  // 2° (0 when it is below at the end of the window; the rest of the run when it never is), its
  // RMS over the rest of the run, and the largest heading error inside the windows.
  constexpr double kRecoveredDeg = 2.0;
  for (int unit = 0; unit < 2; ++unit) {
    Magnetic& m = magnetic_[unit];
    if (!m.on) continue;
    const bool upper = unit == 0;
    const double err = HeadingErrorDeg(e, truth, upper);
    const double t = truth.t_s;
    m.any = true, m.last_t_s = t;
    bool inside = false;
    for (const auto& [start, end] : m.windows_s) inside |= t >= start && t <= end;
    if (inside) m.during_deg = std::max(m.during_deg, err);
    if (t >= m.end_s) {
      if (!m.recovered && err < kRecoveredDeg) m.recovered = true, m.recovered_at_s = t;
      m.sum_after += err * err, ++m.after;
    }
    if (upper ? e.upper_mag_disturbed : e.fore_mag_disturbed) ++m.flagged;
  }
}

Json TrackScorer::MagneticBlock(const Magnetic& m) {
  // never recovered: the rest of the run
  const double recovered_at_s =
      m.recovered ? m.recovered_at_s : (m.any ? std::max(m.end_s, m.last_t_s) : m.end_s);
  return Json{{"disturbance_end_s", m.end_s},
              {"max_heading_error_during_deg", m.during_deg},
              {"recovery_s", recovered_at_s - m.end_s},
              {"heading_error_after_rms_deg",
               m.after ? std::sqrt(m.sum_after / static_cast<double>(m.after)) : 0.0},
              {"flagged_samples", m.flagged}};
}

// the `constraints` block over the scored samples (t ≥ warmup_s)
Json TrackScorer::ConstraintsBlock(const tracker::ArmTrack& track) const {
  const Constraints& c = constraints_;
  auto rms = [&](double sum) {
    return c.scored ? std::sqrt(sum / static_cast<double>(c.scored)) : 0.0;
  };
  return Json{{"scored", c.scored},
              {"infeasible_before", c.infeasible_before},
              {"infeasible_after", c.infeasible_after},
              {"held", c.held},
              {"projected", track.projected},
              {"pseudo_updates", track.pseudo_updates},
              {"violation_before_rms_deg", rms(c.sum_before)},
              {"violation_before_max_deg", c.max_before},
              {"violation_after_rms_deg", rms(c.sum_after)},
              {"violation_after_max_deg", c.max_after}};
}

Json TrackScorer::Blocks(const tracker::ArmTrack& track,
                         const Eigen::Quaterniond& true_upper_sensor,
                         const Eigen::Quaterniond& true_fore_sensor) const {
  Json j = score_.Result();
  j["constraints"] = ConstraintsBlock(track);
  j["alignment"] = Json{{"upper", MountingBlock(track.upper.mounting, true_upper_sensor)},
                        {"fore", MountingBlock(track.fore.mounting, true_fore_sensor)}};
  j["filter"] = Json{{"upper", FilterBlock(track.upper)}, {"fore", FilterBlock(track.fore)}};
  Json magnetic;
  if (magnetic_[0].on) magnetic["upper"] = MagneticBlock(magnetic_[0]);
  if (magnetic_[1].on) magnetic["fore"] = MagneticBlock(magnetic_[1]);
  if (!magnetic.empty()) j["magnetic"] = magnetic;
  return j;
}

Json TrackScorer::Row(const ComparisonEntry& entry, const tracker::ArmTrack& track) const {
  const Json s = score_.Result();
  Json row{{"name", entry.name}, {"tracker", TrackerBlock(entry.tracker)}};
  row["wrist_rmse_cm"] = s["position"]["wrist"]["rmse_3d_cm"];
  row["elbow_rmse_cm"] = s["position"]["elbow"]["rmse_3d_cm"];
  row["upper_rmse_deg"] = s["orientation"]["upper"]["rmse_deg"];
  row["fore_rmse_deg"] = s["orientation"]["fore"]["rmse_deg"];
  row["relative_rmse_deg"] = s["orientation"]["relative"]["rmse_deg"];
  row["flexion_rmse_deg"] = s["angles"]["flexion_rmse_deg"];
  row["pronation_rmse_deg"] = s["angles"]["pronation_rmse_deg"];
  const Json c = ConstraintsBlock(track);
  row["violation_after_rms_deg"] = c["violation_after_rms_deg"];
  row["held"] = c["held"];
  row["projected"] = track.projected;
  return row;
}

std::string ComparisonMarkdown(const std::string& scenario_name, const Json& rows) {
  std::string s = "# Tracker comparison: " + scenario_name + "\n\n";
  s += "Every tracker ran on the very same measured signals (metrics.json, `comparison`).\n\n";
  s += "| tracker | wrist RMSE cm | elbow RMSE cm | upper deg | fore deg | relative deg | "
       "flexion deg | violation after (RMS deg) | held | projected |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const Json& r : rows) {
    std::snprintf(buf, sizeof buf,
                  "| %s | %.3f | %.3f | %.2f | %.2f | %.2f | %.2f | %.3f | %zu | %zu |\n",
                  r["name"].get<std::string>().c_str(), r["wrist_rmse_cm"].get<double>(),
                  r["elbow_rmse_cm"].get<double>(), r["upper_rmse_deg"].get<double>(),
                  r["fore_rmse_deg"].get<double>(), r["relative_rmse_deg"].get<double>(),
                  r["flexion_rmse_deg"].get<double>(), r["violation_after_rms_deg"].get<double>(),
                  r["held"].get<std::size_t>(), r["projected"].get<std::size_t>());
    s += buf;
  }
  return s;
}

}  // namespace armsim::sim
