#include "tracker/euler_kf.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/param_error.h"

namespace armsim::tracker {
namespace {

// a vector shorter than this carries no direction (acc in m/s², mag in µT).
constexpr double kMinNorm = 1e-9;

enum StateIndex { kRoll = 0, kPitch = 1, kYaw = 2 };

bool IsFinite(const ImuSample& s) {
  return std::isfinite(s.t_s) && s.gyr_radps.allFinite() && s.acc_mps2.allFinite() &&
         s.mag_uT.allFinite();
}

Eigen::Vector3d ToVector(const EulerZyx& e) {
  return Eigen::Vector3d(e.roll_rad, e.pitch_rad, e.yaw_rad);
}

EulerZyx ToEuler(const Eigen::Vector3d& x) {
  EulerZyx e;
  e.roll_rad = x[kRoll];
  e.pitch_rad = x[kPitch];
  e.yaw_rad = x[kYaw];
  return e;
}

}  // namespace

void EulerKfParams::Validate() const {
  const ParamCheck check("EulerKfParams");
  if (heading != HeadingMode::kPaper && heading != HeadingMode::kTiltCompensated) {
    throw ParamError("EulerKfParams", "heading", "must be kPaper or kTiltCompensated");
  }
  if (integration != GyroIntegration::kFirstOrder && integration != GyroIntegration::kTrapezoidal) {
    throw ParamError("EulerKfParams", "integration", "must be kFirstOrder or kTrapezoidal");
  }
  check.Positive("gravity_mps2", gravity_mps2);
  check.Positive("gyro_noise_radps", gyro_noise_radps);
  check.Positive("tilt_noise_rad", tilt_noise_rad);
  check.Positive("heading_noise_rad", heading_noise_rad);
  check.Finite("acc_gate_mps2", acc_gate_mps2);
  check.InOpen("gimbal_guard_rad", gimbal_guard_rad, 0.0, 0.5 * kPi, "(0, pi/2)");
  check.Positive("max_gap_s", max_gap_s);
}

EulerZyx TiltFromAccel(const Eigen::Vector3d& acc_mps2) {
  EulerZyx tilt;
  const double norm = acc_mps2.norm();
  // no direction to read: report level rather than NaN (callers skip such samples anyway).
  if (!(norm > kMinNorm)) return tilt;
  // at rest f = Rᵀ·(0, 0, −g) = g·(sinθ, −sinφ·cosθ, −cosφ·cosθ): eqs. (7)–(8), quadrant-correct.
  tilt.pitch_rad = std::asin(std::clamp(acc_mps2.x() / norm, -1.0, 1.0));
  tilt.roll_rad = std::atan2(-acc_mps2.y(), -acc_mps2.z());
  return tilt;
}

double HeadingFromMag(const Eigen::Vector3d& mag_uT, double roll_rad, double pitch_rad,
                      HeadingMode mode) {
  Eigen::Vector3d m = mag_uT;
  if (mode == HeadingMode::kTiltCompensated) {
    // Ry(θ)·Rx(φ)·m undoes the tilt, leaving Rz(ψ)ᵀ·(H, 0, V) = (H·cosψ, −H·sinψ, V).
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()).matrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).matrix();
    m = Ry * (Rx * mag_uT);
  }
  // eq. (9) with the sign that NED needs: a level sensor at heading ψ reads m_y = −H·sinψ.
  return WrapAngle(std::atan2(-m.y(), m.x()));
}

EulerKf::EulerKf(const EulerKfParams& params) : params_(params) { params_.Validate(); }

void EulerKf::Update(const ImuSample& sample) {
  if (!IsFinite(sample) || (state_.initialised && !(sample.t_s > state_.t_s))) {
    ++state_.rejected;
    return;
  }
  const double dt_s = sample.t_s - state_.t_s;
  if (!state_.initialised || dt_s > params_.max_gap_s) {
    Initialise(sample);
  } else {
    Predict(sample.gyr_radps, dt_s);
    Correct(sample);
  }
  state_.t_s = sample.t_s;
  state_.last_gyr_radps = sample.gyr_radps;
  ++state_.samples;
}

Eigen::Quaterniond EulerKf::q_world_sensor() const { return QuatFromEuler(state_.angles); }

void EulerKf::Initialise(const ImuSample& sample) {
  const EulerZyx tilt = TiltFromAccel(sample.acc_mps2);
  state_.angles.roll_rad = tilt.roll_rad;
  state_.angles.pitch_rad = tilt.pitch_rad;
  state_.angles.yaw_rad =
      HeadingFromMag(sample.mag_uT, tilt.roll_rad, tilt.pitch_rad, params_.heading);
  // P = R: the first estimate is exactly as good as one measurement.
  const double tilt2 = params_.tilt_noise_rad * params_.tilt_noise_rad;
  const double heading2 = params_.heading_noise_rad * params_.heading_noise_rad;
  state_.P = Eigen::Vector3d(tilt2, tilt2, heading2).asDiagonal();
  state_.initialised = true;
}

void EulerKf::Predict(const Eigen::Vector3d& gyr_radps, double dt_s) {
  // the gyro acts on the rotation, not on the angles, so the Euler-rate singularity at ±90°
  // never enters the process (F = I).
  if (params_.integration == GyroIntegration::kFirstOrder) {
    // eq. (12) as the paper integrates it: one Euler step, newest rate, no re-orthonormalisation.
    Eigen::Matrix3d R = RotationFromEuler(state_.angles);
    R += R * Skew(gyr_radps) * dt_s;
    state_.angles = EulerFromRotation(R);
  } else {
    // body-frame increment, so it multiplies q_world_sensor from the right.
    const Eigen::Vector3d rotvec_rad = 0.5 * (state_.last_gyr_radps + gyr_radps) * dt_s;
    const Eigen::Quaterniond q =
        (QuatFromEuler(state_.angles) * QuatFromRotationVector(rotvec_rad)).normalized();
    state_.angles = EulerFromQuat(q);
  }
  // Q = (σ·Δt)²·I: the rate error integrated over one step.
  const double sigma_rad = params_.gyro_noise_radps * dt_s;
  state_.P.diagonal().array() += sigma_rad * sigma_rad;
}

void EulerKf::Correct(const ImuSample& sample) {
  const double roll_pred_rad = state_.angles.roll_rad;
  const double pitch_pred_rad = state_.angles.pitch_rad;
  // roll and heading are unobservable near ±90° pitch: only pitch is corrected there.
  const bool near_gimbal_lock = std::abs(pitch_pred_rad) > params_.gimbal_guard_rad;

  const double tilt2 = params_.tilt_noise_rad * params_.tilt_noise_rad;
  const double acc_norm = sample.acc_mps2.norm();
  const bool acc_usable =
      acc_norm > kMinNorm && (params_.acc_gate_mps2 <= 0.0 ||
                              std::abs(acc_norm - params_.gravity_mps2) <= params_.acc_gate_mps2);
  // the heading is levelled with the predicted tilt, before the accelerometer moves it.
  const bool mag_usable = !near_gimbal_lock && sample.mag_uT.norm() > kMinNorm;
  const double yaw_mag_rad =
      mag_usable ? HeadingFromMag(sample.mag_uT, roll_pred_rad, pitch_pred_rad, params_.heading)
                 : 0.0;

  if (acc_usable) {
    // eqs. (7)–(8) as the tilt measurement.
    const EulerZyx tilt = TiltFromAccel(sample.acc_mps2);
    if (!near_gimbal_lock) {
      ScalarUpdate(kRoll, WrapAngle(tilt.roll_rad - state_.angles.roll_rad), tilt2);
    }
    ScalarUpdate(kPitch, WrapAngle(tilt.pitch_rad - state_.angles.pitch_rad), tilt2);
    ++state_.tilt_updates;
  }
  if (mag_usable) {
    // eq. (9) as the heading measurement.
    const double heading2 = params_.heading_noise_rad * params_.heading_noise_rad;
    ScalarUpdate(kYaw, WrapAngle(yaw_mag_rad - state_.angles.yaw_rad), heading2);
    ++state_.heading_updates;
  }
}

void EulerKf::ScalarUpdate(int index, double innovation_rad, double variance_rad2) {
  Eigen::Matrix3d& P = state_.P;
  const double s = P(index, index) + variance_rad2;
  const Eigen::Vector3d K = P.col(index) / s;
  // joseph form with H = e_indexᵀ: (I − K·H)·P·(I − K·H)ᵀ + K·r·Kᵀ stays symmetric and positive.
  Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity();
  I_KH.col(index) -= K;
  P = I_KH * P * I_KH.transpose() + variance_rad2 * K * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();

  Eigen::Vector3d x = ToVector(state_.angles) + K * innovation_rad;
  x[kRoll] = WrapAngle(x[kRoll]);
  x[kYaw] = WrapAngle(x[kYaw]);
  if (std::abs(x[kPitch]) > 0.5 * kPi) {
    // pitch past ±90° names the same rotation as (roll ± π, π − pitch, yaw ± π): re-derive it.
    state_.angles = EulerFromQuat(QuatFromEuler(ToEuler(x)));
  } else {
    state_.angles = ToEuler(x);
  }
}

}  // namespace armsim::tracker
