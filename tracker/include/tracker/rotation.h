#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

/// Rotation helpers shared by the tracker and the harness.
///
/// Conventions (see docs/frames.md):
/// - `q_a_b` maps vectors from frame b into frame a: v_a = q_a_b * v_b.
/// - Files and MuJoCo store quaternions scalar first (w, x, y, z); Eigen's coeffs() is (x, y, z,
/// w).
///   Convert only through QuatFromWxyz / QuatToWxyz.
/// - Euler angles are the paper's Z-Y-X sequence (eq. 10): R = Rz(yaw) · Ry(pitch) · Rx(roll),
///   world frame north-east-down, so yaw is the heading about the down axis.
namespace armsim::tracker {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

/// Quaternion from four numbers stored scalar first (w, x, y, z). Not normalised.
Eigen::Quaterniond QuatFromWxyz(const double* wxyz);
/// Writes q scalar first (w, x, y, z) into wxyz[0..3].
void QuatToWxyz(const Eigen::Quaterniond& q, double* wxyz);

/// Paper eq. (10) angles, radians.
struct EulerZyx {
  double roll_rad = 0.0;   ///< about x, (−π, π]
  double pitch_rad = 0.0;  ///< about y, [−π/2, π/2]
  double yaw_rad = 0.0;    ///< about z (heading in NED), (−π, π]
};

/// R = Rz(yaw) · Ry(pitch) · Rx(roll).
Eigen::Matrix3d RotationFromEuler(const EulerZyx& e);
Eigen::Quaterniond QuatFromEuler(const EulerZyx& e);
/// Inverse of RotationFromEuler. R need only be close to orthonormal (it is not re-orthonormalised:
/// the paper's first-order update produces such matrices). At gimbal lock (|pitch| = π/2) the
/// split between roll and yaw is not unique: roll is set to 0 and the whole rotation about the
/// vertical goes to yaw.
EulerZyx EulerFromRotation(const Eigen::Matrix3d& R);
EulerZyx EulerFromQuat(const Eigen::Quaterniond& q);

/// Wraps an angle into (−π, π].
double WrapAngle(double rad);

/// Unit quaternion of the rotation vector `rotvec_rad` (axis × angle), exact for any angle.
Eigen::Quaterniond QuatFromRotationVector(const Eigen::Vector3d& rotvec_rad);

/// Its inverse, the log of a quaternion (normalised here): the rotation vector of the shorter of
/// q and −q (angle ≤ π).
Eigen::Vector3d RotationVectorFromQuat(const Eigen::Quaterniond& q);

/// Skew-symmetric matrix S(w) with S(w) v = w × v (paper eq. 12).
Eigen::Matrix3d Skew(const Eigen::Vector3d& w);

/// Orientation error split as in BROAD (Laidig et al. 2021): q_err = q_est ⊗ q_true⁻¹, expressed in
/// the world frame; heading is the rotation about the world's vertical axis (z, which is "down" in
/// NED and "up" in ENU: the magnitude is the same), inclination the rest. q and −q are the same.
struct OrientationError {
  double total_rad = 0.0;        ///< 2·acos|w|
  double heading_rad = 0.0;      ///< 2·atan(|z| / |w|)
  double inclination_rad = 0.0;  ///< 2·acos(√(w² + z²))
};
OrientationError ErrorBetween(const Eigen::Quaterniond& q_world_est,
                              const Eigen::Quaterniond& q_world_true);

}  // namespace armsim::tracker
