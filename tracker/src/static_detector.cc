#include "tracker/static_detector.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tracker/param_error.h"

namespace armsim::tracker {

void StaticDetectorParams::Validate() const {
  if (!(window_s > 0.0)) throw ParamError("StaticDetectorParams", "window_s", "must be > 0");
  if (!(acc_noise_mps2 > 0.0)) {
    throw ParamError("StaticDetectorParams", "acc_noise_mps2", "must be > 0");
  }
  if (!(threshold_factor > 0.0)) {
    throw ParamError("StaticDetectorParams", "threshold_factor", "must be > 0");
  }
  if (!(min_interval_s >= 0.0)) {
    throw ParamError("StaticDetectorParams", "min_interval_s", "must be >= 0");
  }
  if (std::isnan(gyr_noise_radps)) {
    throw ParamError("StaticDetectorParams", "gyr_noise_radps", "must not be NaN");
  }
  if (std::isnan(merge_angle_rad)) {
    throw ParamError("StaticDetectorParams", "merge_angle_rad", "must not be NaN");
  }
}

namespace {

// Σ over axes of the population variance of v[lo..hi], via prefix sums of (v − v0) (shifted to
// keep the cancellation small).
struct MovingVariance {
  std::vector<Eigen::Vector3d> s1, s2;  // prefix sums, s[i] = Σ_{j<i}
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  void Build(const std::vector<Eigen::Vector3d>& v) {
    s1.assign(v.size() + 1, Eigen::Vector3d::Zero());
    s2.assign(v.size() + 1, Eigen::Vector3d::Zero());
    if (!v.empty()) origin = v[0];
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector3d d = v[i] - origin;
      s1[i + 1] = s1[i] + d;
      s2[i + 1] = s2[i] + d.cwiseProduct(d);
    }
  }
  double VarSum(std::size_t lo, std::size_t hi) const {  // inclusive
    const double n = static_cast<double>(hi - lo + 1);
    const Eigen::Vector3d m = (s1[hi + 1] - s1[lo]) / n;
    return ((s2[hi + 1] - s2[lo]) / n - m.cwiseProduct(m)).cwiseMax(0.0).sum();
  }
};

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

std::vector<StaticInterval> DetectStatic(const std::vector<ImuSample>& samples,
                                         const StaticDetectorParams& params) {
  params.Validate();
  std::vector<StaticInterval> intervals;
  const std::size_t n = samples.size();
  if (n < 3) return intervals;
  std::vector<double> steps;
  steps.reserve(n - 1);
  for (std::size_t i = 1; i < n; ++i) steps.push_back(samples[i].t_s - samples[i - 1].t_s);
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  const double dt = steps[steps.size() / 2];
  if (!(dt > 0.0)) return intervals;
  const std::size_t half =
      static_cast<std::size_t>(std::max(1.0, std::round(0.5 * params.window_s / dt)));

  std::vector<Eigen::Vector3d> acc(n), gyr(n);
  std::vector<bool> finite(n);
  for (std::size_t i = 0; i < n; ++i) {
    finite[i] = samples[i].acc_mps2.allFinite() && samples[i].gyr_radps.allFinite() &&
                std::isfinite(samples[i].t_s);
    acc[i] = finite[i] ? samples[i].acc_mps2 : Eigen::Vector3d::Zero();
    gyr[i] = finite[i] ? samples[i].gyr_radps : Eigen::Vector3d::Zero();
  }
  std::vector<int> bad_prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) bad_prefix[i + 1] = bad_prefix[i] + (finite[i] ? 0 : 1);
  MovingVariance acc_var, gyr_var;
  acc_var.Build(acc);
  const bool use_gyr = params.gyr_noise_radps > 0.0;
  if (use_gyr) gyr_var.Build(gyr);
  const double acc_limit =
      params.threshold_factor * 3.0 * params.acc_noise_mps2 * params.acc_noise_mps2;
  const double gyr_limit =
      params.threshold_factor * 3.0 * params.gyr_noise_radps * params.gyr_noise_radps;

  std::vector<bool> is_static(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(n - 1, i + half);
    if (bad_prefix[hi + 1] - bad_prefix[lo] > 0) continue;
    if (acc_var.VarSum(lo, hi) > acc_limit) continue;
    if (use_gyr && gyr_var.VarSum(lo, hi) > gyr_limit) continue;
    is_static[i] = true;
  }

  std::size_t i = 0;
  while (i < n) {
    if (!is_static[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && is_static[j + 1]) ++j;
    // trim the half-window at each end: there the window still saw part of the motion
    const std::size_t lo = i == 0 ? i : i + half;
    const std::size_t hi = j == n - 1 ? j : (j >= half ? j - half : 0);
    if (hi > lo && samples[hi].t_s - samples[lo].t_s >= params.min_interval_s) {
      StaticInterval iv;
      iv.t_begin_s = samples[lo].t_s;
      iv.t_end_s = samples[hi].t_s;
      iv.samples = static_cast<int>(hi - lo + 1);
      for (std::size_t k = lo; k <= hi; ++k) {
        iv.acc_mean_mps2 += acc[k];
        iv.gyr_mean_radps += gyr[k];
      }
      iv.acc_mean_mps2 /= iv.samples;
      iv.gyr_mean_radps /= iv.samples;
      iv.acc_var_sum_mps2sq = acc_var.VarSum(lo, hi);
      if (!intervals.empty() && params.merge_angle_rad > 0.0 &&
          AngleBetween(intervals.back().acc_mean_mps2, iv.acc_mean_mps2) < params.merge_angle_rad) {
        StaticInterval& last = intervals.back();  // the same pose, its hold disturbed
        const double w_last = last.samples, w_new = iv.samples, w = w_last + w_new;
        last.acc_mean_mps2 = (w_last * last.acc_mean_mps2 + w_new * iv.acc_mean_mps2) / w;
        last.gyr_mean_radps = (w_last * last.gyr_mean_radps + w_new * iv.gyr_mean_radps) / w;
        last.acc_var_sum_mps2sq =
            (w_last * last.acc_var_sum_mps2sq + w_new * iv.acc_var_sum_mps2sq) / w;
        last.t_end_s = iv.t_end_s;
        last.samples += iv.samples;
      } else {
        intervals.push_back(iv);
      }
    }
    i = j + 1;
  }
  return intervals;
}

double InitialRest::DetectorSigma() const {
  return std::sqrt(sigma_mps2 * sigma_mps2 + 0.25 * quantum_mps2 * quantum_mps2);
}

InitialRest MeasureInitialRest(const std::vector<ImuSample>& samples, double init_s,
                               double window_s, std::size_t min_samples) {
  InitialRest r;
  r.sigma_mps2 = std::numeric_limits<double>::quiet_NaN();
  r.quiet_ratio = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> rest;
  double t0 = 0.0, t_last = 0.0;
  for (const ImuSample& s : samples) {
    if (!s.acc_mps2.allFinite() || !std::isfinite(s.t_s)) continue;
    if (rest.empty()) t0 = s.t_s;
    if (s.t_s - t0 > init_s && rest.size() >= min_samples) break;
    rest.push_back(s.acc_mps2);
    t_last = s.t_s;
  }
  r.samples = rest.size();
  r.duration_s = rest.empty() ? 0.0 : t_last - t0;
  if (rest.size() < 3) return r;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& a : rest) mean += a;
  mean /= static_cast<double>(rest.size());
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& a : rest) var += (a - mean).cwiseProduct(a - mean);
  var /= static_cast<double>(rest.size() - 1);
  r.sigma_mps2 = std::sqrt(var.mean());
  double q = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < rest.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(rest[i][k] - rest[i - 1][k]);
      if (d > 0.0) q = std::min(q, d);
    }
  }
  r.quantum_mps2 = std::isfinite(q) ? q : 0.0;

  // the rest against the recording's quietest stretches, windows of the detector's length
  std::vector<Eigen::Vector3d> acc;
  acc.reserve(samples.size());
  for (const ImuSample& s : samples)
    if (s.acc_mps2.allFinite()) acc.push_back(s.acc_mps2);
  const double dt = r.duration_s / static_cast<double>(rest.size() - 1);
  if (!(dt > 0.0) || !(window_s > 0.0)) return r;  // no time base: the ratio stays NaN
  // a rest shorter than the window is compared over its own length
  const std::size_t w = static_cast<std::size_t>(
      std::min(static_cast<double>(rest.size()), std::max(3.0, std::round(window_s / dt))));
  MovingVariance mv;
  mv.Build(acc);
  std::vector<double> all;
  all.reserve(acc.size() - w + 1);
  for (std::size_t i = 0; i + w <= acc.size(); ++i) all.push_back(mv.VarSum(i, i + w - 1));
  double rest_sum = 0.0;
  const std::size_t rest_windows = rest.size() - w + 1;
  for (std::size_t i = 0; i < rest_windows; ++i) rest_sum += all[i];
  const std::size_t tenth = all.size() / 10;
  std::nth_element(all.begin(), all.begin() + static_cast<long>(tenth), all.end());
  const double quiet = all[tenth];
  r.quiet_ratio = quiet > 0.0 ? rest_sum / static_cast<double>(rest_windows) / quiet
                              : (rest_sum > 0.0 ? std::numeric_limits<double>::infinity() : 1.0);
  return r;
}

std::vector<Eigen::Vector3d> PoseAveragesG(const std::vector<StaticInterval>& intervals,
                                           double gravity_mps2) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(intervals.size());
  for (const StaticInterval& iv : intervals) out.push_back(iv.acc_mean_mps2 / gravity_mps2);
  return out;
}

}  // namespace armsim::tracker
