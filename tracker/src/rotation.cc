#include "tracker/rotation.h"

#include <algorithm>
#include <cmath>

namespace armsim::tracker {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
// below this |cos pitch| the roll/yaw split is numerically meaningless (gimbal lock).
constexpr double kGimbalCos = 1e-9;
// below this angle sin(θ/2)/θ is 1/2 to double precision (the next term is θ²/48).
constexpr double kTinyAngle_rad = 1e-8;

}  // namespace

Eigen::Quaterniond QuatFromWxyz(const double* wxyz) {
  // Eigen's constructor takes (w, x, y, z) even though coeffs() stores (x, y, z, w).
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

void QuatToWxyz(const Eigen::Quaterniond& q, double* wxyz) {
  wxyz[0] = q.w();
  wxyz[1] = q.x();
  wxyz[2] = q.y();
  wxyz[3] = q.z();
}

Eigen::Matrix3d RotationFromEuler(const EulerZyx& e) {
  // eq. (10), written out so that it costs no quaternion round trip.
  const double cr = std::cos(e.roll_rad), sr = std::sin(e.roll_rad);
  const double cp = std::cos(e.pitch_rad), sp = std::sin(e.pitch_rad);
  const double cy = std::cos(e.yaw_rad), sy = std::sin(e.yaw_rad);
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

Eigen::Quaterniond QuatFromEuler(const EulerZyx& e) {
  // q = qz(yaw) ⊗ qy(pitch) ⊗ qx(roll), the quaternion form of eq. (10).
  const double cr = std::cos(0.5 * e.roll_rad), sr = std::sin(0.5 * e.roll_rad);
  const double cp = std::cos(0.5 * e.pitch_rad), sp = std::sin(0.5 * e.pitch_rad);
  const double cy = std::cos(0.5 * e.yaw_rad), sy = std::sin(0.5 * e.yaw_rad);
  return Eigen::Quaterniond(cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
                            cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr);
}

EulerZyx EulerFromRotation(const Eigen::Matrix3d& R) {
  EulerZyx e;
  // clamping keeps asin defined for the slightly stretched matrices of the first-order update.
  e.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  // |cos pitch| from the first column, which stays accurate near ±π/2 (1 − R(2,0)² does not).
  if (std::hypot(R(0, 0), R(1, 0)) < kGimbalCos) {
    // gimbal lock: R = Rz(yaw ∓ roll)·Ry(±π/2), only the combination is observable. with roll
    // = 0, R(0,1) = −sin(yaw) and R(1,1) = cos(yaw) for either sign of pitch.
    e.roll_rad = 0.0;
    e.yaw_rad = WrapAngle(std::atan2(-R(0, 1), R(1, 1)));
  } else {
    e.roll_rad = WrapAngle(std::atan2(R(2, 1), R(2, 2)));
    e.yaw_rad = WrapAngle(std::atan2(R(1, 0), R(0, 0)));
  }
  return e;
}

EulerZyx EulerFromQuat(const Eigen::Quaterniond& q) {
  return EulerFromRotation(q.normalized().toRotationMatrix());
}

double WrapAngle(double rad) {
  // remainder() is exact and lands in [−π, π]; move the −π end over to +π.
  double wrapped = std::remainder(rad, kTwoPi);
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

Eigen::Quaterniond QuatFromRotationVector(const Eigen::Vector3d& rotvec_rad) {
  const double angle_rad = rotvec_rad.norm();
  if (angle_rad < kTinyAngle_rad) {
    // series of cos(θ/2) and sin(θ/2)/θ; avoids 0/0 and keeps full relative precision.
    const double angle2 = angle_rad * angle_rad;
    const Eigen::Vector3d xyz = rotvec_rad * (0.5 - angle2 / 48.0);
    return Eigen::Quaterniond(1.0 - angle2 / 8.0, xyz.x(), xyz.y(), xyz.z());
  }
  const double half_rad = 0.5 * angle_rad;
  const Eigen::Vector3d xyz = rotvec_rad * (std::sin(half_rad) / angle_rad);
  return Eigen::Quaterniond(std::cos(half_rad), xyz.x(), xyz.y(), xyz.z());
}

Eigen::Vector3d RotationVectorFromQuat(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double sin_half = v.norm();
  if (sin_half < kTinyAngle_rad) return (2.0 / q.w()) * v;  // angle/sin(angle/2) → 2/cos(…)
  return v * (2.0 * std::atan2(sin_half, q.w()) / sin_half);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return S;
}

OrientationError ErrorBetween(const Eigen::Quaterniond& q_world_est,
                              const Eigen::Quaterniond& q_world_true) {
  const Eigen::Quaterniond q_err = q_world_est.normalized() * q_world_true.normalized().conjugate();
  // q and −q are the same rotation: only magnitudes enter.
  const double w = std::abs(q_err.w());
  const double z = std::abs(q_err.z());
  const double xy = std::hypot(q_err.x(), q_err.y());
  const double wz = std::hypot(w, z);
  OrientationError error;
  // the header's acos forms, written as atan2 of the complementary parts: equal for a unit
  // quaternion, but exact for small angles where acos(1 − ε) has only ~1e-8 rad resolution.
  error.total_rad = 2.0 * std::atan2(std::hypot(xy, z), w);
  error.heading_rad = 2.0 * std::atan2(z, w);
  error.inclination_rad = 2.0 * std::atan2(xy, wz);
  return error;
}

}  // namespace armsim::tracker
