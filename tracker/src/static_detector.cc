#include "tracker/static_detector.h"

#include <algorithm>
#include <cmath>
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
      intervals.push_back(iv);
    }
    i = j + 1;
  }
  return intervals;
}

std::vector<Eigen::Vector3d> PoseAveragesG(const std::vector<StaticInterval>& intervals,
                                           double gravity_mps2) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(intervals.size());
  for (const StaticInterval& iv : intervals) out.push_back(iv.acc_mean_mps2 / gravity_mps2);
  return out;
}

}  // namespace armsim::tracker
