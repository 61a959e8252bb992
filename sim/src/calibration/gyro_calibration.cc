#include "sim/calibration/gyro_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "calibration_json.h"
#include "sim/calibration/calibration_run.h"
#include "tracker/rotation.h"
#include "tracker/triad_alignment.h"

namespace armsim::sim {
namespace {

using tracker::CalibStatus;
using tracker::kDegPerRad;

using calibration_json::IsResult;

struct AngleSummary {
  double rms_deg = 0.0, max_deg = 0.0;
  Json ToJson() const { return Json{{"rms_deg", rms_deg}, {"max_deg", max_deg}}; }
};

AngleSummary Summarise(const std::vector<double>& angles_rad) {
  AngleSummary s;
  if (angles_rad.empty()) return s;
  double sq = 0.0;
  for (double a : angles_rad) {
    sq += a * a;
    s.max_deg = std::max(s.max_deg, a * kDegPerRad);
  }
  s.rms_deg = std::sqrt(sq / static_cast<double>(angles_rad.size())) * kDegPerRad;
  return s;
}

// the moves the fit uses: finite, at least two samples (FitGyroToAccel skips the others too)
bool Usable(const tracker::GyroMove& m) {
  return m.t_s.size() >= 2 && m.acc_begin.allFinite() && m.acc_end.allFinite() &&
         m.acc_begin.norm() > 0.0 && m.acc_end.norm() > 0.0;
}

}  // namespace

const char* ToString(GyroMoveBias b) {
  return b == GyroMoveBias::kAdjacentHolds ? "adjacent_holds" : "initial_rest";
}

bool FromString(const std::string& name, GyroMoveBias& out) {
  if (name == "adjacent_holds") return out = GyroMoveBias::kAdjacentHolds, true;
  if (name == "initial_rest") return out = GyroMoveBias::kInitialRest, true;
  return false;
}

double MoveAngleError(const tracker::GyroMove& move, const Eigen::Matrix3d& T,
                      const Eigen::Vector3d& bias_radps) {
  const Eigen::Quaterniond q = tracker::IntegrateRates(move.t_s, move.gyr_radps, T, bias_radps);
  const Eigen::Vector3d predicted = q * move.acc_end.normalized();
  const Eigen::Vector3d measured = move.acc_begin.normalized();
  return std::atan2(predicted.cross(measured).norm(), predicted.dot(measured));
}

Json RunGyroCalibration(const std::vector<tracker::ImuSample>& samples,
                        const std::vector<tracker::StaticInterval>& intervals,
                        const tracker::AccelCalibration& acc, int folds,
                        GyroMoveBias during_moves) {
  Json j;
  if (intervals.empty()) {
    j["status"] = tracker::ToString(CalibStatus::kIllConditioned);
    j["message"] = "no static interval: no initial rest for the offset and no moves";
    return j;
  }
  // the offset: the initial rest, as IMU-TK takes it; the holds' mean beside it
  const tracker::StaticInterval& rest = intervals.front();
  const Eigen::Vector3d bias = rest.gyr_mean_radps;
  Eigen::Vector3d hold_mean = Eigen::Vector3d::Zero();
  double n = 0.0;
  for (const auto& iv : intervals) {
    hold_mean += static_cast<double>(iv.samples) * iv.gyr_mean_radps;
    n += static_cast<double>(iv.samples);
  }
  hold_mean /= n;
  j["bias_radps"] = calibration_json::VectorJson(bias);
  j["bias_from"] =
      Json{{"t_begin_s", rest.t_begin_s}, {"t_end_s", rest.t_end_s}, {"samples", rest.samples}};
  j["hold_mean_radps"] = calibration_json::VectorJson(hold_mean);

  // each pose's gravity direction in the corrected accelerometer's frame
  std::vector<Eigen::Vector3d> up;
  up.reserve(intervals.size());
  for (const auto& iv : intervals)
    up.push_back(acc.Correct(iv.acc_mean_mps2 / kStandardGravity_mps2));
  std::vector<tracker::GyroMove> moves = tracker::MovesBetweenIntervals(samples, intervals, up);
  // the offset during each move: its two holds measure it at either end (a drifting offset is
  // then followed), or the initial rest's for every move
  Eigen::Vector3d fit_bias = bias;
  if (during_moves == GyroMoveBias::kAdjacentHolds) {
    for (std::size_t k = 0; k < moves.size(); ++k) {
      const Eigen::Vector3d bk =
          0.5 * (intervals[k].gyr_mean_radps + intervals[k + 1].gyr_mean_radps);
      for (Eigen::Vector3d& w : moves[k].gyr_radps) w -= bk;
    }
    fit_bias.setZero();
  }
  j["bias_during_moves"] = ToString(during_moves);

  const auto t0 = std::chrono::steady_clock::now();
  const tracker::GyroAlignmentResult fit = tracker::FitGyroToAccel(moves, fit_bias);
  j["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["status"] = tracker::ToString(fit.status);
  j["message"] = fit.message;
  j["moves"] = moves.size();
  j["moves_used"] = fit.moves_used;
  j["iterations"] = fit.iterations;
  j["evaluations"] = fit.evaluations;
  j["rcond"] = fit.rcond;
  if (!IsResult(fit.status)) return j;

  j["T"] = calibration_json::MatrixJson(fit.T);
  j["T_sigma"] = calibration_json::MatrixJson(fit.T_sigma);
  j["scale"] = calibration_json::VectorJson(fit.T.colwise().norm().transpose());
  std::vector<double> raw, fitted;
  for (const auto& m : moves) {
    if (!Usable(m)) continue;
    raw.push_back(MoveAngleError(m, Eigen::Matrix3d::Identity(), fit_bias));
    fitted.push_back(MoveAngleError(m, fit.T, fit_bias));
  }
  j["angle_error_deg"] =
      Json{{"raw", Summarise(raw).ToJson()}, {"fitted", Summarise(fitted).ToJson()}};

  // k-fold over the moves: move i in fold i mod k, consecutive moves in different folds
  Json h{{"folds", folds}};
  if (folds >= 2 && static_cast<int>(moves.size()) >= folds) {
    std::vector<double> held;
    int failed = 0;
    for (int f = 0; f < folds; ++f) {
      std::vector<tracker::GyroMove> train, test;
      for (std::size_t i = 0; i < moves.size(); ++i)
        (static_cast<int>(i % static_cast<std::size_t>(folds)) == f ? test : train)
            .push_back(moves[i]);
      const tracker::GyroAlignmentResult r = tracker::FitGyroToAccel(train, fit_bias);
      if (!IsResult(r.status)) {
        ++failed;
        continue;
      }
      for (const auto& m : test)
        if (Usable(m)) held.push_back(MoveAngleError(m, r.T, fit_bias));
    }
    h["failed_folds"] = failed;
    if (failed == 0) {
      const AngleSummary s = Summarise(held);
      h["rms_deg"] = s.rms_deg;
      h["max_deg"] = s.max_deg;
    }
  }
  j["heldout"] = h;
  return j;
}

}  // namespace armsim::sim
