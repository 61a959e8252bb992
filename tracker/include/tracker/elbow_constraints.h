#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "tracker/arm_kinematics.h"
#include "tracker/quat_filter.h"
#include "tracker/rotation.h"

/// The elbow's geometric constraints (paper §4, eqs. 16–19) and three ways of using them.
///
/// With the split of tracker/arm_kinematics.h, R_upper_fore = Rot(−Z, flexion)·Rot(Y, carrying)·
/// Rot(X, pronation), the forearm's X axis in the upper-arm frame has Z component −sin(carrying):
/// eq. (16), X_f · Z_u = 0, is carrying = 0; eq. (17) bounds flexion; eqs. (18)–(19) bound the
/// forearm's roll, i.e. pronation. A real elbow has a small carrying angle and some laxity, so the
/// feasible set is carrying ∈ [nominal − tol, nominal + tol].
namespace armsim::tracker {

/// Feasible elbow angles, radians. Defaults: anatomical ranges (elbow flexion 0–145°, pronation ≈
/// 80°, supination ≈ 85°; models/arm.xml).
struct ElbowRanges {
  double flexion_min_rad = 0.0;
  double flexion_max_rad = 145.0 * kRadPerDeg;
  double pronation_min_rad = -80.0 * kRadPerDeg;
  double pronation_max_rad = 85.0 * kRadPerDeg;
  double carrying_nominal_rad = 0.0;           ///< eq. (16): 0
  double carrying_tol_rad = 5.0 * kRadPerDeg;  ///< |carrying − nominal| ≤ tol
  void Validate() const;                       ///< throws ParamError naming the field
};

enum class ConstraintMode {
  kNone,               ///< orientations used as estimated
  kReject,             ///< the paper: infeasible pairs are dropped, the last feasible pair held
  kProject,            ///< nearest feasible pair (carrying → range, flexion/pronation clamped)
  kPseudoMeasurement,  ///< eq. (16) as a measurement with noise ω in both filters jointly
};
/// "none" | "reject" | "project" | "pseudo_measurement"; false for anything else.
bool ConstraintModeFromString(const std::string& name, ConstraintMode& out);
const char* ToString(ConstraintMode mode);

/// How far a pair is from the feasible set.
struct ConstraintCheck {
  ElbowAngles angles;          ///< of the pair as given
  double violation_rad = 0.0;  ///< largest distance of any angle outside its range; 0 = feasible
  bool feasible() const { return violation_rad <= 0.0; }
};
/// Flexion and pronation are measured on the circle (to the nearer edge either way round, so
/// flexion −170° is 45° past 145°); violations up to 1e-12 rad (round-off) count as 0, so that a
/// projected pair reads as feasible; a non-finite pair has violation +∞.
ConstraintCheck CheckElbow(const Eigen::Quaterniond& q_world_upper,
                           const Eigen::Quaterniond& q_world_fore, const ElbowRanges& ranges);

/// A pair of segment orientations (world ← segment).
struct SegmentPair {
  Eigen::Quaterniond q_world_upper = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_world_fore = Eigen::Quaterniond::Identity();
};

/// `project`: the feasible pair nearest to the given one. The elbow angles are moved into their
/// ranges and the needed relative correction is shared between the segments: a fraction
/// `upper_share` ∈ [0, 1] of the rotation goes to the upper arm, the rest to the forearm (the
/// pipeline passes the share from the filters' attitude variances). A feasible pair is returned
/// unchanged (bit for bit), and so is a non-finite one. The split: with the target
/// q_uf* = QuatUpperFore(clamped angles) and C = q_wu·q_uf*·q_wf⁻¹ = Exp(c) (world frame,
/// |c| ≤ π), upper ← Exp(−s·c)·q_wu and fore ← Exp((1 − s)·c)·q_wf, s = upper_share: the result
/// has exactly q_uf*, and the total turn |c| is the least possible for every s.
/// Throws std::invalid_argument naming upper_share unless it is in [0, 1].
SegmentPair ProjectElbow(const SegmentPair& pair, const ElbowRanges& ranges, double upper_share);

/// The measurement of `pseudo_measurement`: the carrying angle of a segment pair and its
/// derivatives with respect to global (world-frame) attitude errors of the two segments,
/// q ← Exp(δθ) ⊗ q (the error of tracker/quat_filter.h). carrying = atan2(−X_f·Z_u, |Z_u × X_f|);
/// d_upper = −n̂ᵀ, d_fore = +n̂ᵀ with n̂ = (Z_u × X_f)/|Z_u × X_f|. valid is false when the pair is
/// non-finite or X_f ∥ Z_u (carrying ±90°, where the axis n̂ is undefined).
struct CarryingMeasurement {
  double carrying_rad = 0.0;
  Eigen::RowVector3d d_upper = Eigen::RowVector3d::Zero();  ///< ∂carrying/∂δθ_upper, rad/rad
  Eigen::RowVector3d d_fore = Eigen::RowVector3d::Zero();   ///< ∂carrying/∂δθ_fore, rad/rad
  bool valid = false;
};
CarryingMeasurement CarryingWithJacobian(const Eigen::Quaterniond& q_world_upper,
                                         const Eigen::Quaterniond& q_world_fore);

struct PseudoMeasurementParams {
  double noise_rad =
      5.0 * kRadPerDeg;      ///< σ of ω in eq. (16), as an angle (= the default ±5° band)
  bool clamp_ranges = true;  ///< also project flexion/pronation back into range afterwards
  void Validate() const;
};

/// `pseudo_measurement`: one Kalman update of both filters' error states (12 = 2 × (δθ, δb), see
/// tracker/quat_filter.h) with the scalar measurement carrying − nominal = 0 (eq. 16), noise ω.
/// The two states are stacked with their own covariances (block diagonal prior); the posterior is
/// written back to each as its marginal (the cross-covariance the update creates is not kept:
/// documented in docs/tracker.md). q_upper_sensor / q_fore_sensor are the mounting rotations
/// (segment ← sensor) so that the constraint acts on the segments, not the sensors. Returns the
/// innovation (rad) applied, 0 when skipped (non-finite or near-singular geometry).
/// A soft constraint: applied at every call with target carrying = nominal, inside the tolerance
/// band too (ω stands for the laxity; carrying_tol_rad is not used here). With clamp_ranges,
/// flexion and pronation (not carrying) are then clamped as in ProjectElbow, shared by
/// tr P_θθ,u / (tr P_θθ,u + tr P_θθ,f); P is not changed by the clamp. Does not allocate or throw.
double PseudoMeasurementUpdate(QuatFilterState& upper, QuatFilterState& fore,
                               const Eigen::Quaterniond& q_upper_sensor,
                               const Eigen::Quaterniond& q_fore_sensor, const ElbowRanges& ranges,
                               const PseudoMeasurementParams& params);

}  // namespace armsim::tracker
