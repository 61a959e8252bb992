#include "tracker/mounting_alignment.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/rotation.h"
#include "tracker/static_detector.h"

namespace armsim::tracker {
namespace {

// a vector shorter than this carries no direction (unit inputs, or m/s² means).
constexpr double kMinNorm = 1e-9;
// B's second singular value below this fraction of the first: the two pairs give one direction.
constexpr double kRankTol = 1e-9;

std::string Got(double value) {
  std::ostringstream out;
  out << " (got " << value << ")";
  return out.str();
}

void RequirePositive(const char* field, double value) {
  if (!(value > 0.0)) {
    throw std::invalid_argument(std::string("AlignmentParams.") + field + " must be > 0" +
                                Got(value));
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("AlignmentParams.") + field + " must be finite" +
                                Got(value));
  }
}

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
  RequirePositive("search_s", search_s);
  RequirePositive("window_s", window_s);
  if (!(min_static_s >= 0.0) || !std::isfinite(min_static_s)) {
    throw std::invalid_argument("AlignmentParams.min_static_s must be >= 0 and finite" +
                                Got(min_static_s));
  }
  if (!(min_separation_rad > 0.0) || !(min_separation_rad <= kPi)) {
    throw std::invalid_argument("AlignmentParams.min_separation_rad must be in (0, pi]" +
                                Got(min_separation_rad));
  }
  RequirePositive("acc_noise_mps2", acc_noise_mps2);
  RequirePositive("threshold_factor", threshold_factor);
  if (std::isnan(gyr_noise_radps)) {
    throw std::invalid_argument("AlignmentParams.gyr_noise_radps must not be NaN");
  }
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
  // the noise per sample grows with the output rate (a part's bandwidth follows it) and the skin
  // never lets a sensor be perfectly still: when the configured level finds fewer than two held
  // poses, the detector is retried with the level raised step by step, up to 16× — far below the
  // variance of the moves between the poses, so a move is still not taken for a hold.
  std::vector<StaticInterval> intervals;
  for (double factor = 1.0; factor <= 16.0; factor *= 2.0) {
    det.acc_noise_mps2 = params.acc_noise_mps2 * factor;
    intervals = DetectStatic(head, det);
    if (intervals.size() >= 2) break;
  }
  if (intervals.empty()) {
    out.message = Fmt("no pose held still for %.2f s in the first %.1f s", params.min_static_s,
                      params.search_s);
    return out;
  }
  const StaticInterval& first = intervals.front();
  const Eigen::Vector3d up_1 = first.acc_mean_mps2.normalized();
  const StaticInterval* second = nullptr;
  double best_sep = 0.0;
  for (std::size_t i = 1; i < intervals.size(); ++i) {
    const double sep = AngleBetween(up_1, intervals[i].acc_mean_mps2);
    best_sep = std::max(best_sep, sep);
    if (sep >= params.min_separation_rad) {
      second = &intervals[i];
      break;
    }
  }
  if (second == nullptr) {
    if (intervals.size() == 1) {
      out.message = Fmt("only one pose held still (%.2f…%.2f s) in the first %.1f s: the "
                        "calibration posture needs two",
                        first.t_begin_s, first.t_end_s, params.search_s);
    } else {
      out.message = Fmt("%.0f held poses, but none is %.1f° or more from the first (at most "
                        "%.1f°): the two poses are too similar",
                        static_cast<double>(intervals.size()), params.min_separation_rad * kDegPerRad,
                        best_sep * kDegPerRad);
    }
    out.separation_rad = best_sep;
    return out;
  }
  const Eigen::Vector3d up_2 = second->acc_mean_mps2.normalized();
  out.q_segment_sensor =
      SolveTwoVectorAlignment(kUpSegmentHanging, up_1, kUpSegmentReference, up_2);
  out.end_s = second->t_end_s;
  out.separation_rad = AngleBetween(up_1, up_2);
  out.residual_rad =
      std::max(AngleBetween(kUpSegmentHanging, out.q_segment_sensor * up_1),
               AngleBetween(kUpSegmentReference, out.q_segment_sensor * up_2));
  out.valid = true;
  out.message = Fmt("hanging %.2f…%.2f s, reference %.2f…%.2f s", first.t_begin_s,
                    first.t_end_s, second->t_begin_s, second->t_end_s) +
                Fmt(", separation %.1f°, residual %.2f°", out.separation_rad * kDegPerRad,
                    out.residual_rad * kDegPerRad);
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
