#include "tracker/mounting_alignment.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/param_error.h"
#include "tracker/rotation.h"
#include "tracker/static_detector.h"

namespace armsim::tracker {
namespace {

// a vector shorter than this carries no direction (unit inputs, or m/s² means).
constexpr double kMinNorm = 1e-9;
// B's second singular value below this fraction of the first: the two pairs give one direction.
constexpr double kRankTol = 1e-9;

Eigen::Vector3d Unit(const Eigen::Vector3d& v, const char* what) {
  const double n = v.norm();
  if (!(n > kMinNorm) || !std::isfinite(n)) {
    throw std::invalid_argument(std::string("SolveTwoVectorAlignment: ") + what +
                                " must be finite and non-zero");
  }
  return v / n;
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::string Fmt(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[320];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

}  // namespace

void AlignmentParams::Validate() const {
  const ParamCheck check("AlignmentParams");
  check.Positive("search_s", search_s);
  check.Positive("window_s", window_s);
  check.NonNegative("min_static_s", min_static_s);
  check.Require(min_separation_rad > 0.0 && min_separation_rad <= kPi, "min_separation_rad",
                "must be in (0, pi]", min_separation_rad);
  check.Positive("max_gap_s", max_gap_s);
  check.InOpen("direction_tol_rad", direction_tol_rad, 0.0, 0.5 * kPi, "(0, pi/2)");
  check.Positive("acc_noise_mps2", acc_noise_mps2);
  check.Positive("threshold_factor", threshold_factor);
  check.NotNaN("gyr_noise_radps", gyr_noise_radps);
}

Eigen::Quaterniond SolveTwoVectorAlignment(const Eigen::Vector3d& up_segment_1,
                                           const Eigen::Vector3d& up_sensor_1,
                                           const Eigen::Vector3d& up_segment_2,
                                           const Eigen::Vector3d& up_sensor_2) {
  const Eigen::Vector3d a1 = Unit(up_segment_1, "up_segment_1");
  const Eigen::Vector3d b1 = Unit(up_sensor_1, "up_sensor_1");
  const Eigen::Vector3d a2 = Unit(up_segment_2, "up_segment_2");
  const Eigen::Vector3d b2 = Unit(up_sensor_2, "up_sensor_2");
  // Wahba: maximise tr(Rᵀ B), B = Σ a_i b_iᵀ (segment ← sensor); R = U diag(1, 1, det U·det V) Vᵀ
  const Eigen::Matrix3d B = a1 * b1.transpose() + a2 * b2.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d& sv = svd.singularValues();
  Eigen::Quaterniond q;
  if (!(sv[0] > kMinNorm)) {
    // B = 0: the pairs contradict exactly (a₂ = −a₁ with b₂ = b₁); every rotation fits equally
    // badly, so keep pair 1
    q = Eigen::Quaterniond::FromTwoVectors(b1, a1);
  } else if (!(sv[1] > kRankTol * sv[0])) {
    // parallel pairs: only one direction is known, the turn about it is not. The shortest arc
    // taking the sensor direction onto the segment direction (B = σ₁ u₁ v₁ᵀ) is one optimum.
    q = Eigen::Quaterniond::FromTwoVectors(svd.matrixV().col(0), svd.matrixU().col(0));
  } else {
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU().determinant() * svd.matrixV().determinant()) < 0.0 ? -1.0 : 1.0;
    q = Eigen::Quaterniond(Eigen::Matrix3d(svd.matrixU() * D * svd.matrixV().transpose()));
  }
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

std::vector<StaticInterval> DetectDirectionHolds(const std::vector<ImuSample>& samples,
                                                 const AlignmentParams& params) {
  params.Validate();
  std::vector<StaticInterval> out;
  const std::size_t n = samples.size();
  if (n < 3) return out;
  // prefix sums of the specific force (non-finite samples count as breaks)
  std::vector<Eigen::Vector3d> sum(n + 1, Eigen::Vector3d::Zero());
  std::vector<int> bad(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = samples[i].acc_mps2.allFinite();
    sum[i + 1] = sum[i] + (ok ? samples[i].acc_mps2 : Eigen::Vector3d::Zero());
    bad[i + 1] = bad[i] + (ok ? 0 : 1);
  }
  // the centred window in samples, from the median step
  std::vector<double> steps;
  for (std::size_t i = 1; i < n; ++i) steps.push_back(samples[i].t_s - samples[i - 1].t_s);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double dt = steps[steps.size() / 2];
  if (!(dt > 0.0)) return out;
  const auto half = static_cast<std::size_t>(std::max(1.0, std::round(0.5 * params.window_s / dt)));
  std::vector<Eigen::Vector3d> dir(n, Eigen::Vector3d::Zero());
  std::vector<char> usable(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= half ? i - half : 0, b = std::min(n, i + half + 1);
    if (bad[b] - bad[a] > 0) continue;
    const Eigen::Vector3d m = sum[b] - sum[a];
    if (!(m.norm() > kMinNorm)) continue;
    dir[i] = m.normalized();
    usable[i] = 1;
  }
  const double cos_tol = std::cos(params.direction_tol_rad);
  std::size_t i = 0;
  while (i < n) {
    if (!usable[i]) {
      ++i;
      continue;
    }
    // grow while every averaged direction stays near the running mean direction
    Eigen::Vector3d acc_dir = dir[i];
    std::size_t j = i + 1;
    while (j < n && usable[j] && dir[j].dot(acc_dir.normalized()) >= cos_tol) acc_dir += dir[j++];
    // the centred average smears each end of a hold by window_s / 2 into the moves around it
    const double length_s = samples[j - 1].t_s - samples[i].t_s - params.window_s;
    if (length_s >= params.min_static_s && j - i >= 2) {
      StaticInterval h;
      h.t_begin_s = samples[i].t_s;
      h.t_end_s = samples[j - 1].t_s;
      h.samples = static_cast<int>(j - i);
      h.acc_mean_mps2 = (sum[j] - sum[i]) / static_cast<double>(j - i);
      for (std::size_t k = i; k < j; ++k) h.gyr_mean_radps += samples[k].gyr_radps;
      h.gyr_mean_radps /= static_cast<double>(j - i);
      out.push_back(h);
    }
    i = j;
  }
  return out;
}

namespace {

/// The posture in a list of holds: the first hold, then the first later one starting within
/// max_gap_s of its end and at least min_separation_rad away. Null second when none.
struct Posture {
  const StaticInterval* first = nullptr;
  const StaticInterval* second = nullptr;
  double best_sep = 0.0;  ///< the largest separation seen from the first
};
Posture FindPosture(const std::vector<StaticInterval>& holds, const AlignmentParams& params) {
  Posture p;
  if (holds.empty()) return p;
  p.first = &holds.front();
  const Eigen::Vector3d up_1 = p.first->acc_mean_mps2.normalized();
  for (std::size_t i = 1; i < holds.size(); ++i) {
    if (holds[i].t_begin_s - p.first->t_end_s > params.max_gap_s) break;
    const double sep = AngleBetween(up_1, holds[i].acc_mean_mps2);
    p.best_sep = std::max(p.best_sep, sep);
    if (sep >= params.min_separation_rad) {
      p.second = &holds[i];
      break;
    }
  }
  return p;
}

}  // namespace

MountingEstimate EstimateMounting(const std::vector<ImuSample>& samples,
                                  const AlignmentParams& params) {
  params.Validate();
  MountingEstimate out;
  if (samples.empty()) {
    out.message = "no samples";
    return out;
  }
  // only the start of the recording: the posture is taken before the task
  const double t_end = samples.front().t_s + params.search_s;
  std::vector<ImuSample> head;
  for (const ImuSample& s : samples) {
    if (s.t_s > t_end) break;
    head.push_back(s);
  }
  StaticDetectorParams det;
  det.window_s = params.window_s;
  det.acc_noise_mps2 = params.acc_noise_mps2;
  det.threshold_factor = params.threshold_factor;
  det.gyr_noise_radps = params.gyr_noise_radps;
  det.min_interval_s = params.min_static_s;
  // the noise per sample grows with the output rate (a part's bandwidth follows it): when the
  // configured level finds fewer than two holds, the detector is retried with the level raised,
  // ×2 and ×4 — far below the variance of the moves between the poses. The skin never lets a
  // sensor be still at all, and an elbow with laxity keeps the forearm moving: when that finds no
  // posture, holds of the averaged direction (DetectDirectionHolds) are tried, and only then the
  // variance detector at ×8 and ×16 (coarse: its holds bleed into the moves).
  std::vector<StaticInterval> holds;
  Posture posture;
  const char* detector = "still";
  auto still = [&](double lo, double hi) {
    for (double factor = lo; factor <= hi; factor *= 2.0) {
      det.acc_noise_mps2 = params.acc_noise_mps2 * factor;
      holds = DetectStatic(head, det);
      if (holds.size() >= 2) break;
    }
    posture = FindPosture(holds, params);
  };
  still(1.0, 4.0);
  if (posture.second == nullptr) {
    std::vector<StaticInterval> direction_holds = DetectDirectionHolds(head, params);
    if (FindPosture(direction_holds, params).second != nullptr) {
      holds = std::move(direction_holds);
      posture = FindPosture(holds, params);
      detector = "direction";
    } else if (holds.size() < 2) {
      std::vector<StaticInterval> kept = holds;
      still(8.0, 16.0);
      if (posture.second == nullptr && holds.size() < kept.size()) {
        holds = kept;
        posture = FindPosture(holds, params);
      }
    }
  }
  if (holds.empty()) {
    out.message = Fmt("no pose held still for %.2f s in the first %.1f s", params.min_static_s,
                      params.search_s);
    return out;
  }
  const StaticInterval& first = *posture.first;
  if (posture.second == nullptr) {
    if (holds.size() == 1) {
      out.message =
          Fmt("only one pose held still (%.2f…%.2f s) in the first %.1f s: the "
              "calibration posture needs two",
              first.t_begin_s, first.t_end_s, params.search_s);
    } else {
      out.message =
          Fmt("%.0f held poses, but none within %.1f s after the first is %.1f° or more "
              "from it (at most %.1f°): the two poses are too similar or too far apart",
              static_cast<double>(holds.size()), params.max_gap_s,
              params.min_separation_rad * kDegPerRad, posture.best_sep * kDegPerRad);
    }
    out.separation_rad = posture.best_sep;
    return out;
  }
  const StaticInterval* second = posture.second;
  const Eigen::Vector3d up_1 = first.acc_mean_mps2.normalized();
  const Eigen::Vector3d up_2 = second->acc_mean_mps2.normalized();
  out.q_segment_sensor =
      SolveTwoVectorAlignment(kUpSegmentHanging, up_1, kUpSegmentReference, up_2);
  out.end_s = second->t_end_s;
  out.separation_rad = AngleBetween(up_1, up_2);
  out.residual_rad = std::max(AngleBetween(kUpSegmentHanging, out.q_segment_sensor * up_1),
                              AngleBetween(kUpSegmentReference, out.q_segment_sensor * up_2));
  out.valid = true;
  out.message = Fmt("hanging %.2f…%.2f s, reference %.2f…%.2f s", first.t_begin_s, first.t_end_s,
                    second->t_begin_s, second->t_end_s) +
                Fmt(", separation %.1f°, residual %.2f°", out.separation_rad * kDegPerRad,
                    out.residual_rad * kDegPerRad) +
                std::string(", ") + detector + " holds";
  return out;
}

Eigen::Quaterniond SegmentOrientation(const Eigen::Quaterniond& q_world_sensor,
                                      const Eigen::Quaterniond& q_segment_sensor) {
  return (q_world_sensor * q_segment_sensor.conjugate()).normalized();
}

std::vector<ImuSample> ToSegmentFrame(std::vector<ImuSample> samples,
                                      const Eigen::Quaterniond& q_segment_sensor) {
  const Eigen::Matrix3d R = q_segment_sensor.normalized().toRotationMatrix();
  for (ImuSample& s : samples) {
    s.gyr_radps = R * s.gyr_radps;
    s.acc_mps2 = R * s.acc_mps2;
    s.mag_uT = R * s.mag_uT;
  }
  return samples;
}

}  // namespace armsim::tracker
