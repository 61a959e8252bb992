#include "tracker/elbow_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/param_error.h"

namespace armsim::tracker {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
// the Euler split of a quaternion product is good to a few 1e-16 rad: a pair that ProjectElbow
// has put exactly on a range edge must still read as feasible.
constexpr double kRoundOff_rad = 1e-12;
// below this |Z_u × X_f| = cos(carrying) the forearm lies along the flexion axis (carrying ±90°):
// the axis that carrying turns about is undefined and the pseudo-measurement is skipped.
constexpr double kMinCosCarrying = 1e-6;

using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

// a range on the circle: [min, max] with max − min < 2π, so that it never covers an angle twice.
void RequireRange(const ParamCheck& check, const char* min_field, double min_rad,
                  const char* max_field, double max_rad) {
  check.Finite(min_field, min_rad);
  check.Finite(max_field, max_rad);
  check.Require(max_rad >= min_rad, max_field, std::string("must be >= ") + min_field, max_rad);
  check.Require(max_rad - min_rad < kTwoPi, max_field,
                std::string("- ") + min_field + " must be < 2*pi", max_rad - min_rad);
}

// One angle against a range [lo, hi] on the circle. Angles come from ElbowAnglesFrom wrapped into
// (−π, π], a range need not be: the offset from lo is taken mod 2π, so an angle past either edge
// is measured to the nearer edge going either way round (flexion −170° is 45° past 145°, not
// 170° below 0°).
struct AxisClamp {
  double target_rad;
  double violation_rad;
};

AxisClamp ClampCircular(double angle_rad, double lo_rad, double hi_rad) {
  double offset = angle_rad - lo_rad;
  offset -= kTwoPi * std::floor(offset / kTwoPi);  // [0, 2π]
  const double width = hi_rad - lo_rad;
  if (offset <= width) return {angle_rad, 0.0};
  const double above = offset - width;
  const double below = kTwoPi - offset;
  if (above <= below) return {hi_rad, above};
  return {lo_rad, below};
}

// carrying is a pitch in [−π/2, π/2]: no wrap-around, a plain interval.
AxisClamp ClampCarrying(double carrying_rad, const ElbowRanges& ranges) {
  const double lo = ranges.carrying_nominal_rad - ranges.carrying_tol_rad;
  const double hi = ranges.carrying_nominal_rad + ranges.carrying_tol_rad;
  const double violation =
      std::abs(carrying_rad - ranges.carrying_nominal_rad) - ranges.carrying_tol_rad;
  return {std::clamp(carrying_rad, lo, hi), std::max(violation, 0.0)};
}

struct ElbowClamp {
  ElbowAngles target;
  double violation_rad = 0.0;  // after the round-off allowance
};

// the nearest feasible angles in the chart of ElbowAnglesFrom: each angle to its nearer edge.
ElbowClamp ClampAngles(const ElbowAngles& angles, const ElbowRanges& ranges, bool clamp_carrying) {
  const AxisClamp flexion =
      ClampCircular(angles.flexion_rad, ranges.flexion_min_rad, ranges.flexion_max_rad);
  const AxisClamp pronation =
      ClampCircular(angles.pronation_rad, ranges.pronation_min_rad, ranges.pronation_max_rad);
  const AxisClamp carrying = clamp_carrying ? ClampCarrying(angles.carrying_rad, ranges)
                                            : AxisClamp{angles.carrying_rad, 0.0};
  ElbowClamp out;
  out.target.flexion_rad = flexion.target_rad;
  out.target.pronation_rad = pronation.target_rad;
  out.target.carrying_rad = carrying.target_rad;
  out.violation_rad =
      std::max({flexion.violation_rad, pronation.violation_rad, carrying.violation_rad});
  if (out.violation_rad <= kRoundOff_rad) out.violation_rad = 0.0;
  return out;
}

// World-frame corrections (A to the upper arm, B to the forearm) that give the pair exactly the
// relative rotation q_upper_fore*: with C = q_wu·q_uf*·q_wf⁻¹ = Exp(c), A⁻¹·B must equal C, and
// A = Exp(−s·c), B = Exp((1 − s)·c) do so exactly because they turn about one axis. The total
// angle |A| + |B| = |c| is the least any pair with A⁻¹·B = C can have (triangle inequality).
struct Corrections {
  Eigen::Quaterniond upper;
  Eigen::Quaterniond fore;
};

Corrections SplitCorrection(const Eigen::Quaterniond& q_world_upper,
                            const Eigen::Quaterniond& q_world_fore,
                            const Eigen::Quaterniond& q_upper_fore_target, double upper_share) {
  const Eigen::Quaterniond c_quat = q_world_upper * q_upper_fore_target * q_world_fore.conjugate();
  const Eigen::Vector3d c_rad = RotationVectorFromQuat(c_quat);
  return {QuatFromRotationVector(-upper_share * c_rad),
          QuatFromRotationVector((1.0 - upper_share) * c_rad)};
}

bool AllFinite(const QuatFilterState& s) {
  return s.q_world_sensor.coeffs().allFinite() && s.gyr_bias_radps.allFinite() && s.P.allFinite();
}

}  // namespace

void ElbowRanges::Validate() const {
  const ParamCheck check("ElbowRanges");
  RequireRange(check, "flexion_min_rad", flexion_min_rad, "flexion_max_rad", flexion_max_rad);
  RequireRange(check, "pronation_min_rad", pronation_min_rad, "pronation_max_rad",
               pronation_max_rad);
  check.Finite("carrying_nominal_rad", carrying_nominal_rad);
  check.NonNegative("carrying_tol_rad", carrying_tol_rad);
  // carrying is the pitch of the Euler split, so the feasible band must lie inside (−π/2, π/2).
  check.Require(std::abs(carrying_nominal_rad) + carrying_tol_rad < 0.5 * kPi, "carrying_tol_rad",
                "+- carrying_nominal_rad must lie inside (-pi/2, pi/2)",
                std::abs(carrying_nominal_rad) + carrying_tol_rad);
}

void PseudoMeasurementParams::Validate() const {
  const ParamCheck check("PseudoMeasurementParams");
  check.Positive("noise_rad", noise_rad);
}

bool ConstraintModeFromString(const std::string& name, ConstraintMode& out) {
  for (const ConstraintMode mode : {ConstraintMode::kNone, ConstraintMode::kReject,
                                    ConstraintMode::kProject, ConstraintMode::kPseudoMeasurement}) {
    if (name == ToString(mode)) {
      out = mode;
      return true;
    }
  }
  return false;
}

const char* ToString(ConstraintMode mode) {
  switch (mode) {
    case ConstraintMode::kNone:
      return "none";
    case ConstraintMode::kReject:
      return "reject";
    case ConstraintMode::kProject:
      return "project";
    case ConstraintMode::kPseudoMeasurement:
      return "pseudo_measurement";
  }
  return "unknown";
}

ConstraintCheck CheckElbow(const Eigen::Quaterniond& q_world_upper,
                           const Eigen::Quaterniond& q_world_fore, const ElbowRanges& ranges) {
  ConstraintCheck check;
  check.angles = ElbowAnglesFrom(q_world_upper, q_world_fore);
  const ElbowAngles& a = check.angles;
  if (!(std::isfinite(a.flexion_rad) && std::isfinite(a.carrying_rad) &&
        std::isfinite(a.pronation_rad))) {
    // no orientation to judge: never feasible, so `reject` holds the last good pair.
    check.violation_rad = std::numeric_limits<double>::infinity();
    return check;
  }
  check.violation_rad = ClampAngles(a, ranges, /*clamp_carrying=*/true).violation_rad;
  return check;
}

SegmentPair ProjectElbow(const SegmentPair& pair, const ElbowRanges& ranges, double upper_share) {
  if (!(upper_share >= 0.0 && upper_share <= 1.0)) {
    throw std::invalid_argument("ProjectElbow: upper_share must be in [0, 1], got " +
                                std::to_string(upper_share));
  }
  const ConstraintCheck check = CheckElbow(pair.q_world_upper, pair.q_world_fore, ranges);
  // feasible: unchanged, bit for bit. Non-finite: nothing to project from.
  if (check.feasible() || !std::isfinite(check.violation_rad)) return pair;
  // eq. (16) with the tolerance band, (17) and (18)–(19) as ranges of the chain's angles.
  const ElbowAngles target = ClampAngles(check.angles, ranges, /*clamp_carrying=*/true).target;
  const Eigen::Quaterniond q_wu = pair.q_world_upper.normalized();
  const Eigen::Quaterniond q_wf = pair.q_world_fore.normalized();
  const Corrections c = SplitCorrection(q_wu, q_wf, QuatUpperFore(target), upper_share);
  SegmentPair out;
  out.q_world_upper = (c.upper * q_wu).normalized();
  out.q_world_fore = (c.fore * q_wf).normalized();
  return out;
}

CarryingMeasurement CarryingWithJacobian(const Eigen::Quaterniond& q_world_upper,
                                         const Eigen::Quaterniond& q_world_fore) {
  CarryingMeasurement m;
  const Eigen::Vector3d z_upper = q_world_upper.normalized() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x_fore = q_world_fore.normalized() * Eigen::Vector3d::UnitX();
  if (!(z_upper.allFinite() && x_fore.allFinite())) return m;
  // R_uf(2,0) = Z_u·X_f = −sin(carrying) (the split of arm_kinematics.h); |Z_u × X_f| = cos.
  // atan2 of the two keeps full precision everywhere, unlike asin near ±π/2.
  const double sin_c = -z_upper.dot(x_fore);
  const Eigen::Vector3d n = z_upper.cross(x_fore);
  const double cos_c = n.norm();
  m.carrying_rad = std::atan2(sin_c, cos_c);
  if (!(cos_c > kMinCosCarrying)) return m;
  // q ← Exp(δθ)⊗q moves Z_u by δθ×Z_u, so δsin = −X_f·(δθ_u×Z_u) = −δθ_u·(Z_u×X_f), and
  // likewise δsin = +δθ_f·(Z_u×X_f). Dividing by cos(carrying) = |n| turns δsin into δcarrying:
  // a unit axis, because both X_f and Z_u are perpendicular to n, so a turn about n̂ changes
  // the angle between them by exactly the turn.
  const Eigen::RowVector3d axis = (n / cos_c).transpose();
  m.d_upper = -axis;
  m.d_fore = axis;
  m.valid = true;
  return m;
}

double PseudoMeasurementUpdate(QuatFilterState& upper, QuatFilterState& fore,
                               const Eigen::Quaterniond& q_upper_sensor,
                               const Eigen::Quaterniond& q_fore_sensor, const ElbowRanges& ranges,
                               const PseudoMeasurementParams& params) {
  if (!(upper.initialised && fore.initialised && AllFinite(upper) && AllFinite(fore))) return 0.0;
  // the arguments are segment ← sensor: q_world_segment = q_world_sensor ⊗ q_sensor_segment.
  const Eigen::Quaterniond q_sensor_upper = q_upper_sensor.normalized().conjugate();
  const Eigen::Quaterniond q_sensor_fore = q_fore_sensor.normalized().conjugate();
  const Eigen::Quaterniond q_wu = upper.q_world_sensor.normalized() * q_sensor_upper;
  const Eigen::Quaterniond q_wf = fore.q_world_sensor.normalized() * q_sensor_fore;
  const CarryingMeasurement m = CarryingWithJacobian(q_wu, q_wf);
  if (!m.valid) return 0.0;

  // stacked error state (δθ_u, δb_u, δθ_f, δb_f). δθ is global, so a world-frame error of the
  // sensor is the same world-frame error of its segment: the Jacobian needs no mounting term.
  Eigen::Matrix<double, 1, 12> H = Eigen::Matrix<double, 1, 12>::Zero();
  H.segment<3>(0) = m.d_upper;
  H.segment<3>(6) = m.d_fore;
  Matrix12d P = Matrix12d::Zero();
  P.topLeftCorner<6, 6>() = upper.P;
  P.bottomRightCorner<6, 6>() = fore.P;
  // eq. (16) with the carrying angle as h: carrying = nominal + ω, ω ~ N(0, noise²). A soft
  // constraint: applied at every call, inside the tolerance band too (ω is the band's width).
  const double r = params.noise_rad * params.noise_rad;
  const double innovation_rad = ranges.carrying_nominal_rad - m.carrying_rad;
  const Vector12d PHt = P * H.transpose();
  const double s = H.dot(PHt) + r;
  if (!(s > 0.0 && std::isfinite(s) && std::isfinite(innovation_rad))) return 0.0;
  const Vector12d K = PHt / s;
  const Vector12d dx = K * innovation_rad;
  // Joseph form keeps P symmetric positive semi-definite under round-off.
  const Matrix12d I_KH = Matrix12d::Identity() - K * H;
  Matrix12d P_post = I_KH * P * I_KH.transpose() + (r * K) * K.transpose();
  P_post = 0.5 * (P_post + P_post.transpose()).eval();

  upper.q_world_sensor =
      (QuatFromRotationVector(dx.segment<3>(0)) * upper.q_world_sensor).normalized();
  upper.gyr_bias_radps += dx.segment<3>(3);
  fore.q_world_sensor =
      (QuatFromRotationVector(dx.segment<3>(6)) * fore.q_world_sensor).normalized();
  fore.gyr_bias_radps += dx.segment<3>(9);
  // the marginals only: the cross-covariance the update creates between the two filters is
  // dropped, since each filter keeps a 6×6 P (docs/tracker.md, "Elbow constraints").
  upper.P = P_post.topLeftCorner<6, 6>();
  fore.P = P_post.bottomRightCorner<6, 6>();

  if (params.clamp_ranges) {
    // eqs. (17)–(19) are inequalities, not measurements: a hard clamp of flexion and pronation,
    // carrying left to the soft update above. P is left as it is.
    const Eigen::Quaterniond q_wu_post = upper.q_world_sensor * q_sensor_upper;
    const Eigen::Quaterniond q_wf_post = fore.q_world_sensor * q_sensor_fore;
    const ElbowClamp clamp =
        ClampAngles(ElbowAnglesFrom(q_wu_post, q_wf_post), ranges, /*clamp_carrying=*/false);
    if (clamp.violation_rad > 0.0) {
      // the more uncertain segment moves more: share = tr P_θθ,u / (tr P_θθ,u + tr P_θθ,f), the
      // first-order minimiser of the variance-weighted squared corrections.
      const double var_u = upper.P.topLeftCorner<3, 3>().trace();
      const double var_f = fore.P.topLeftCorner<3, 3>().trace();
      const double sum = var_u + var_f;
      const double share =
          (sum > 0.0 && std::isfinite(sum)) ? std::clamp(var_u / sum, 0.0, 1.0) : 0.5;
      const Corrections c =
          SplitCorrection(q_wu_post, q_wf_post, QuatUpperFore(clamp.target), share);
      // a world-frame turn of the segment is the same turn of its sensor.
      upper.q_world_sensor = (c.upper * upper.q_world_sensor).normalized();
      fore.q_world_sensor = (c.fore * fore.q_world_sensor).normalized();
    }
  }
  return innovation_rad;
}

}  // namespace armsim::tracker
