#include "sim/calibration/mag_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "calibration_json.h"
#include "sim/calibration/calibration_run.h"
#include "tracker/calib_solvers.h"
#include "tracker/rotation.h"
#include "tracker/triad_alignment.h"

namespace armsim::sim {
namespace {

using tracker::CalibStatus;
using tracker::kDegPerRad;

using calibration_json::IsResult;
Json Stats(const tracker::MagnitudeStats& s) { return Json{{"mean", s.mean}, {"std", s.std}}; }

}  // namespace

Json RunMagCalibration(const std::vector<tracker::ImuSample>& samples,
                       const std::vector<tracker::StaticInterval>& intervals,
                       const tracker::AccelCalibration& acc, int folds) {
  Json j;
  std::vector<Eigen::Vector3d> field;
  for (const auto& s : samples)
    if (s.mag_uT.allFinite() && s.mag_uT.norm() > 0.0) field.push_back(s.mag_uT);
  if (field.size() < 10) {
    j["status"] = tracker::ToString(CalibStatus::kIllConditioned);
    j["message"] = std::to_string(field.size()) + " finite magnetometer samples";
    return j;
  }
  // evenly spaced, at most kMaxMagFitSamples: more adds time, not directions
  std::vector<Eigen::Vector3d> pts;
  const std::size_t step = (field.size() + kMaxMagFitSamples - 1) / kMaxMagFitSamples;
  for (std::size_t i = 0; i < field.size(); i += step) pts.push_back(field[i]);
  double norm = 0.0;
  for (const auto& p : pts) norm += p.norm();
  norm /= static_cast<double>(pts.size());
  for (auto& p : pts) p /= norm;
  j["norm"] = norm;
  j["samples_used"] = pts.size();
  j["raw"] = Stats(tracker::ComputeMagnitudeStats(pts));

  const auto t0 = std::chrono::steady_clock::now();
  const tracker::CalibrationResult fit = tracker::FitLm(pts);
  j["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["status"] = tracker::ToString(fit.status);
  j["message"] = fit.message;
  if (!IsResult(fit.status)) return j;
  const tracker::AccelCalibration& cal = fit.calibration;
  j["K"] = calibration_json::MatrixJson(cal.K);
  j["b"] = calibration_json::VectorJson(cal.b_g);
  j["C"] = calibration_json::MatrixJson(cal.C);
  j["corrected"] = Stats(tracker::ComputeMagnitudeStats(pts, cal));

  // held out: contiguous blocks (neighbours see nearly one direction)
  Json h{{"folds", folds}};
  if (folds >= 2 && pts.size() >= static_cast<std::size_t>(10 * folds)) {
    std::vector<double> held;
    int failed = 0;
    for (int f = 0; f < folds; ++f) {
      const std::size_t lo = pts.size() * f / folds, hi = pts.size() * (f + 1) / folds;
      std::vector<Eigen::Vector3d> train;
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (i < lo || i >= hi) train.push_back(pts[i]);
      const tracker::CalibrationResult r = tracker::FitLm(train);
      if (!IsResult(r.status)) {
        ++failed;
        continue;
      }
      for (std::size_t i = lo; i < hi; ++i) held.push_back(r.calibration.Correct(pts[i]).norm());
    }
    h["failed_folds"] = failed;
    if (failed == 0 && !held.empty()) {
      h["std"] =
          tracker::ComputeMagnitudeStats(Eigen::Map<const Eigen::VectorXd>(
                                             held.data(), static_cast<Eigen::Index>(held.size())))
              .std;
    }
  }
  j["heldout"] = h;

  // the rotation into the accelerometer's frame, from the static poses
  std::vector<Eigen::Vector3d> a, m;
  std::size_t i = 0;
  for (const auto& iv : intervals) {
    while (i < samples.size() && samples[i].t_s < iv.t_begin_s) ++i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t k = i; k < samples.size() && samples[k].t_s <= iv.t_end_s; ++k) {
      if (!samples[k].mag_uT.allFinite()) continue;
      sum += samples[k].mag_uT;
      ++n;
    }
    if (n == 0) continue;
    a.push_back(acc.Correct(iv.acc_mean_mps2 / kStandardGravity_mps2));
    m.push_back(cal.Correct(sum / (n * norm)));
  }
  const tracker::MagAccelAlignmentResult al = tracker::FitMagToAccelRotation(a, m);
  Json aj{{"status", tracker::ToString(al.status)},
          {"message", al.message},
          {"poses", al.poses},
          {"observability_ratio", al.observability.ratio}};
  if (IsResult(al.status)) {
    aj["R_A_M"] = calibration_json::MatrixJson(al.R_A_M);
    aj["angle_deg"] = Eigen::AngleAxisd(al.R_A_M).angle() * kDegPerRad;
    // â is up, the field points below the horizontal by the dip: cos∠(up, B) = −sin(dip)
    aj["dip_deg"] = std::asin(std::clamp(-al.cos_angle, -1.0, 1.0)) * kDegPerRad;
    aj["rms_residual"] = al.rms_residual;
    aj["initial_rms_residual"] = al.initial_rms_residual;
  }
  j["alignment"] = aj;
  return j;
}

}  // namespace armsim::sim
