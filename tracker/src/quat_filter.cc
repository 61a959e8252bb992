#include "tracker/quat_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tracker/euler_kf.h"
#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

// a vector shorter than this carries no direction (acc in m/s², mag in µT).
constexpr double kMinNorm = 1e-9;
// the magnetometer delay estimator's window, memory and prior (tracker/mag_delay.h)
constexpr MagDelayEstimator::Settings kMagDelaySettings{};
// error-state layout: δθ (world frame) then δb (sensor frame).
constexpr int kTheta = 0;
constexpr int kBias = 3;
// the world vertical is the heading axis: the only attitude component the magnetometer may touch.
constexpr int kHeading = kTheta + 2;
// the raw/offset-corrected choice follows its disagreement with the reference over about a second:
// long enough to ignore a lucky sample, short enough to follow a magnet being removed.
constexpr double kModelSelectTau_s = 1.0;
// a failing raw field counts as passing again once its low-passed disagreement is below this (in
// tolerances): hysteresis against the flicker of a field near the tolerance. the disagreement is
// not clipped, so after a strong disturbance this takes a few seconds; clipped, it would let lucky
// stretches inside BROAD 32's magnet phase restart the sphere fit (2.0° there instead of 1.7°).
constexpr double kRawBackBelow = 0.5;
// how often the sphere fit is re-solved: the solve costs a few per-sample updates, and the offset
// changes only when the sensor has turned, which takes longer than this.
constexpr double kFitInterval_s = 0.1;
// a sphere fit needs at least this many stored points before it is judged at all.
constexpr double kMinFitWeight = 20.0;
// a new-reference candidate only gathers time while the sensor turns faster than this (20°/s): a
// static sensor sees a constant field whatever disturbs it.
constexpr double kNewRefMinRate_radps = 0.35;
// the candidate's own norm and dip are smoothed over this long.
constexpr double kCandidateTau_s = 1.0;
// a horizontal field below this fraction of |m| (a field almost along the vertical) gives no
// usable heading.
constexpr double kMinHorizontalFraction = 0.05;

bool IsFinite(const ImuSample& s) {
  return std::isfinite(s.t_s) && s.gyr_radps.allFinite() && s.acc_mps2.allFinite() &&
         s.mag_uT.allFinite();
}

// gain of a first-order low-pass with time constant tau over one step dt; exact at any rate.
double LowPassGain(double dt_s, double tau_s) {
  return tau_s > 0.0 ? -std::expm1(-dt_s / tau_s) : 1.0;
}

Vec6 Unit(int index) {
  Vec6 e = Vec6::Zero();
  e[index] = 1.0;
  return e;
}

// norm and dip (positive down, NED) of a sensor-frame field seen through q_world_sensor.
struct FieldLook {
  double norm_uT = 0.0;
  double dip_rad = 0.0;
  Eigen::Vector3d world_uT = Eigen::Vector3d::Zero();
};

FieldLook Look(const Eigen::Quaterniond& q_world_sensor, const Eigen::Vector3d& mag_uT) {
  FieldLook look;
  look.world_uT = q_world_sensor * mag_uT;
  look.norm_uT = look.world_uT.norm();
  look.dip_rad = std::atan2(look.world_uT.z(), std::hypot(look.world_uT.x(), look.world_uT.y()));
  return look;
}

}  // namespace

const char* GyroSamplesName(GyroSamples g) {
  return g == GyroSamples::kIntervalMean ? "interval_mean" : "instantaneous";
}

bool GyroSamplesFromString(std::string_view name, GyroSamples& out) {
  for (GyroSamples g : {GyroSamples::kInstantaneous, GyroSamples::kIntervalMean}) {
    if (name == GyroSamplesName(g)) {
      out = g;
      return true;
    }
  }
  return false;
}

void QuatFilterParams::Validate() const {
  const ParamCheck check("QuatFilterParams");
  check.Positive("gravity_mps2", gravity_mps2);
  check.Require(
      gyro_samples == GyroSamples::kInstantaneous || gyro_samples == GyroSamples::kIntervalMean,
      "gyro_samples", "must be kInstantaneous or kIntervalMean", static_cast<double>(gyro_samples));
  check.Positive("gyro_noise_radps", gyro_noise_radps);
  check.NonNegative("gyro_scale_noise", gyro_scale_noise);
  check.Positive("gyro_bias_walk_radps2", gyro_bias_walk_radps2);
  check.Positive("gyro_bias_init_radps", gyro_bias_init_radps);
  check.Positive("acc_noise_mps2", acc_noise_mps2);
  check.Finite("acc_gate_mps2", acc_gate_mps2);
  check.NonNegative("acc_lp_tau_s", acc_lp_tau_s);
  check.Positive("heading_noise_rad", heading_noise_rad);
  check.InOpen("mag_norm_tol", mag_norm_tol, 0.0, 1.0, "(0, 1)");
  check.Positive("mag_dip_tol_rad", mag_dip_tol_rad);
  check.Require(mag_dip_tol_rad < 0.5 * kPi, "mag_dip_tol_rad", "must be < pi/2", mag_dip_tol_rad);
  check.Positive("mag_ref_tau_s", mag_ref_tau_s);
  check.Finite("mag_new_ref_s", mag_new_ref_s);
  check.NonNegative("mag_ref_settle_s", mag_ref_settle_s);
  check.Require(hard_iron_memory >= 10.0, "hard_iron_memory", "must be >= 10", hard_iron_memory);
  check.Finite("hard_iron_memory", hard_iron_memory);
  check.Positive("hard_iron_step_rad", hard_iron_step_rad);
  check.InOpen("hard_iron_min_spread", hard_iron_min_spread, 0.0, 1.0, "(0, 1)");
  check.Positive("hard_iron_max_rms_uT", hard_iron_max_rms_uT);
  check.Positive("rest_gyro_radps", rest_gyro_radps);
  check.Positive("rest_acc_mps2", rest_acc_mps2);
  check.Positive("rest_mag_uT", rest_mag_uT);
  check.Positive("rest_lp_tau_s", rest_lp_tau_s);
  check.NonNegative("rest_min_s", rest_min_s);
  check.Positive("rest_bias_noise_radps", rest_bias_noise_radps);
  check.Positive("max_gap_s", max_gap_s);
  check.Require(std::isfinite(mag_delay_s) && std::abs(mag_delay_s) <= 0.1, "mag_delay_s",
                "must be in [-0.1, 0.1] s", mag_delay_s);
}

QuatFilter::QuatFilter(const QuatFilterParams& params) : params_(params) { params_.Validate(); }

void QuatFilter::Update(const ImuSample& sample) { Step(sample, nullptr); }

bool QuatFilter::Update(const ImuSample& sample, QuatFilterStep& step) {
  return Step(sample, &step);
}

bool QuatFilter::Step(const ImuSample& sample, QuatFilterStep* step) {
  if (!IsFinite(sample) || (state_.initialised && !(sample.t_s > state_.t_s))) {
    ++state_.rejected;
    return false;
  }
  const double dt_s = sample.t_s - state_.t_s;
  if (!state_.initialised || dt_s > params_.max_gap_s) {
    Initialise(sample);
    if (step != nullptr) step->linked = false;
  } else {
    Predict(sample.gyr_radps, dt_s);
    if (step != nullptr) {
      step->linked = true;
      step->dt_s = dt_s;
      step->q_pred = state_.q_world_sensor;
      step->b_pred = state_.gyr_bias_radps;
      step->P_pred = state_.P;
    }
    UpdateRest(sample, dt_s);
    UpdateAcc(sample, dt_s);
    UpdateMag(sample, dt_s);
    if (params_.use_mag && params_.estimate_mag_delay) {
      const QuatFilterState& st = state_;
      const bool usable = st.mag_ref_valid && st.mag_ref_settle_left_s <= 0.0 &&
                          !st.mag_disturbed && !st.hard_iron_in_use && !st.mag_raw_bad;
      state_.mag_delay.Add(st.q_world_sensor, sample.mag_uT, sample.gyr_radps - st.gyr_bias_radps,
                           sample.t_s, dt_s, usable, kMagDelaySettings);
    }
    // the updates are symmetric in exact arithmetic; rounding is not.
    state_.P = 0.5 * (state_.P + state_.P.transpose()).eval();
  }
  state_.t_s = sample.t_s;
  state_.last_gyr_radps = sample.gyr_radps;
  ++state_.samples;
  if (step != nullptr) {
    step->q = state_.q_world_sensor;
    step->b = state_.gyr_bias_radps;
    step->P = state_.P;
  }
  return true;
}

void QuatFilter::Initialise(const ImuSample& sample) {
  QuatFilterState& st = state_;
  const double acc_norm = sample.acc_mps2.norm();
  const double mag_norm = sample.mag_uT.norm();
  bool heading_from_mag = false;
  if (acc_norm > kMinNorm && params_.use_mag && mag_norm > kMinNorm) {
    // the world axes seen from the sensor: down against the specific force, east = down × field
    // (down × (H·north + V·down) = H·east), north = east × down. Exact for any orientation.
    const Eigen::Vector3d down_s = -sample.acc_mps2 / acc_norm;
    Eigen::Vector3d east_s = down_s.cross(sample.mag_uT);
    const double east_norm = east_s.norm();
    if (east_norm > kMinHorizontalFraction * mag_norm) {
      east_s /= east_norm;
      const Eigen::Vector3d north_s = east_s.cross(down_s);
      Eigen::Matrix3d R_world_sensor;
      R_world_sensor.row(0) = north_s.transpose();
      R_world_sensor.row(1) = east_s.transpose();
      R_world_sensor.row(2) = down_s.transpose();
      st.q_world_sensor = Eigen::Quaterniond(R_world_sensor).normalized();
      heading_from_mag = true;
    }
  }
  if (!heading_from_mag) {
    // no usable field: tilt from the accelerometer, heading zero (a level or zero reading gives
    // the identity).
    st.q_world_sensor = QuatFromEuler(TiltFromAccel(sample.acc_mps2));
  }

  // attitude block: one accelerometer reading for tilt, one magnetometer reading for heading (as
  // EulerKf's P = R). the bias is a property of the gyro, not of the pose: a re-initialisation
  // keeps it and its variance, and only forgets the cross terms.
  const double tilt_var = std::pow(params_.acc_noise_mps2 / params_.gravity_mps2, 2);
  const double heading_var = params_.heading_noise_rad * params_.heading_noise_rad;
  const Eigen::Matrix3d P_bb = st.initialised
                                   ? Eigen::Matrix3d(st.P.block<3, 3>(kBias, kBias))
                                   : Eigen::Matrix3d(Eigen::Matrix3d::Identity() *
                                                     std::pow(params_.gyro_bias_init_radps, 2));
  st.P.setZero();
  st.P.diagonal().segment<3>(kTheta) << tilt_var, tilt_var, heading_var;
  if (params_.estimate_gyro_bias) {
    st.P.block<3, 3>(kBias, kBias) = P_bb;
  } else {
    st.gyr_bias_radps.setZero();
  }

  st.acc_lp_world_mps2 = st.q_world_sensor * sample.acc_mps2;
  st.acc_lp_age_s = 0.0;
  if (heading_from_mag && !st.mag_ref_valid) {
    const FieldLook look = Look(st.q_world_sensor, sample.mag_uT);
    st.mag_ref_norm_uT = look.norm_uT;
    st.mag_ref_dip_rad = look.dip_rad;
    st.mag_ref_valid = true;
    st.mag_ref_settle_left_s = params_.mag_ref_settle_s;
  }
  st.mag_cand_time_s = 0.0;
  st.mag_disturbed = false;
  st.hard_iron_in_use = false;
  st.at_rest = false;
  st.rest_time_s = 0.0;
  st.rest_gyr_lp = sample.gyr_radps;
  st.rest_acc_lp = sample.acc_mps2;
  st.rest_mag_lp = sample.mag_uT;
  st.initialised = true;
}

void QuatFilter::Predict(const Eigen::Vector3d& gyr_radps, double dt_s) {
  QuatFilterState& st = state_;
  // the exact rotation by the interval's rate (GyroSamples: the mean of the two bracketing
  // samples, or the interval's own mean), bias removed; a body-frame increment, so it multiplies
  // q_world_sensor from the right.
  Eigen::Vector3d sample_rate_radps;
  if (params_.gyro_samples == GyroSamples::kInstantaneous)
    sample_rate_radps = 0.5 * (st.last_gyr_radps + gyr_radps);
  else  // the interval's own mean: the newest sample, or backwards the one just left
    sample_rate_radps = st.time_reversed ? st.last_gyr_radps : gyr_radps;
  const Eigen::Vector3d rate_radps = sample_rate_radps - st.gyr_bias_radps;
  st.q_world_sensor = (st.q_world_sensor * QuatFromRotationVector(rate_radps * dt_s)).normalized();

  // with a global attitude error, a bias error δb turns the world frame by −R·δb·Δt:
  // F = [[I, G], [0, I]], G = −R·Δt. P ← F·P·Fᵀ + Q, written out per block.
  // white rate noise plus a scale/misalignment error proportional to the rate: a gyro drifts
  // fastest while it turns fastest.
  const double q_theta = (params_.gyro_noise_radps * params_.gyro_noise_radps +
                          std::pow(params_.gyro_scale_noise * rate_radps.norm(), 2)) *
                         dt_s * dt_s;
  Eigen::Matrix<double, 6, 6>& P = st.P;
  if (params_.estimate_gyro_bias) {
    const Eigen::Matrix3d G = -dt_s * st.q_world_sensor.toRotationMatrix();
    const Eigen::Matrix3d GPbb = G * P.block<3, 3>(kBias, kBias);
    const Eigen::Matrix3d GPbt = G * P.block<3, 3>(kBias, kTheta);
    P.block<3, 3>(kTheta, kTheta) += GPbt + GPbt.transpose() + GPbb * G.transpose();
    P.block<3, 3>(kTheta, kBias) += GPbb;
    P.block<3, 3>(kBias, kTheta) = P.block<3, 3>(kTheta, kBias).transpose();
    P.diagonal().segment<3>(kBias).array() +=
        params_.gyro_bias_walk_radps2 * params_.gyro_bias_walk_radps2 * dt_s;
  }
  // R·(σΔt)²I·Rᵀ = (σΔt)²I: the rate noise is isotropic in the world frame too.
  P.diagonal().segment<3>(kTheta).array() += q_theta;
}

void QuatFilter::UpdateRest(const ImuSample& sample, double dt_s) {
  QuatFilterState& st = state_;
  // steadiness against each signal's own recent mean (the bias cancels out of the gyro's)
  const double a = LowPassGain(dt_s, params_.rest_lp_tau_s);
  st.rest_gyr_lp += a * (sample.gyr_radps - st.rest_gyr_lp);
  st.rest_acc_lp += a * (sample.acc_mps2 - st.rest_acc_lp);
  st.rest_mag_lp += a * (sample.mag_uT - st.rest_mag_lp);
  const bool gyr_steady = (sample.gyr_radps - st.rest_gyr_lp).norm() < params_.rest_gyro_radps;
  const bool acc_steady =
      (sample.acc_mps2 - st.rest_acc_lp).norm() < params_.rest_acc_mps2 &&
      std::abs(sample.acc_mps2.norm() - params_.gravity_mps2) < params_.rest_acc_mps2;
  // a steady turn about the vertical leaves ω and a steady too; only the field's turn in the
  // sensor frame shows it. Without a magnetometer, fall back on |ω − b| (rest only once the bias
  // is known).
  const bool mag_steady =
      params_.use_mag ? (sample.mag_uT - st.rest_mag_lp).norm() < params_.rest_mag_uT
                      : (sample.gyr_radps - st.gyr_bias_radps).norm() < params_.rest_gyro_radps;
  if (gyr_steady && acc_steady && mag_steady) {
    st.rest_time_s += dt_s;
  } else {
    st.rest_time_s = 0.0;
  }
  st.at_rest = st.rest_time_s >= params_.rest_min_s;
  if (!st.at_rest) return;
  ++st.rest_samples;
  if (!params_.estimate_gyro_bias) return;
  // at rest the true rate is zero, so each gyro sample reads the bias plus white noise.
  const double r = params_.rest_bias_noise_radps * params_.rest_bias_noise_radps;
  Vec6 dx = Vec6::Zero();
  for (int i = 0; i < 3; ++i) {
    ScalarUpdate(Unit(kBias + i), sample.gyr_radps[i] - st.gyr_bias_radps[i], r, dx);
  }
  Inject(dx);
}

void QuatFilter::UpdateAcc(const ImuSample& sample, double dt_s) {
  QuatFilterState& st = state_;
  // low-pass in the estimated world frame: gravity stays put there while linear accelerations of
  // a hand or an arm (bounded velocity) average towards zero. every sample goes in, so that the
  // two halves of a swing cancel.
  const double lp_gain = LowPassGain(dt_s, params_.acc_lp_tau_s);
  st.acc_lp_world_mps2 += lp_gain * (st.q_world_sensor * sample.acc_mps2 - st.acc_lp_world_mps2);
  // mean age of what the low-pass holds (→ τ − Δt/2): the new sample enters at age zero.
  st.acc_lp_age_s = (1.0 - lp_gain) * (st.acc_lp_age_s + dt_s);
  const double lp_norm = st.acc_lp_world_mps2.norm();
  // the gate looks at the low-passed vector, the one that is used: a sustained acceleration (or a
  // low-pass still settling after a large one) shows as a norm away from g. single samples far from
  // g are normal in a swing or a tap and average out; gating on them would starve fast motion of
  // tilt corrections (BROAD trial 28: 4.8° total with a 3 m/s² per-sample gate, 2.2° without).
  const bool usable =
      lp_norm > kMinNorm && (params_.acc_gate_mps2 <= 0.0 ||
                             std::abs(lp_norm - params_.gravity_mps2) <= params_.acc_gate_mps2);
  if (!usable) return;
  const Eigen::Vector3d u = st.acc_lp_world_mps2 / lp_norm;
  // the specific force should point up, e = (0, 0, −1). the rotation taking u onto e is the
  // measured attitude error: axis u × e = (−u_y, u_x, 0), angle atan2(|u × e|, u·e). scaling the
  // small-angle form by angle/sin keeps the pseudo-measurement exact for large errors.
  const double sin_angle = std::hypot(u.x(), u.y());
  ++st.acc_updates;
  if (!(sin_angle > kMinNorm)) return;  // aligned: nothing to correct
  const double scale = std::atan2(sin_angle, -u.z()) / sin_angle;
  const double r = std::pow(params_.acc_noise_mps2 / params_.gravity_mps2, 2);
  // each sample in the low-pass was moved along by the later corrections but not by the drift a
  // bias error δb has caused since (−R·δb per second): the low-pass sees today's error plus
  // R·δb·age. without this term the filter reads the low-pass lag as bias, and the bias loop rings
  // under sustained linear accelerations.
  const Eigen::Matrix3d R_world_sensor = st.q_world_sensor.toRotationMatrix();
  Vec6 h_x = Unit(kTheta + 0);
  Vec6 h_y = Unit(kTheta + 1);
  if (params_.estimate_gyro_bias) {
    h_x.segment<3>(kBias) = st.acc_lp_age_s * R_world_sensor.row(0).transpose();
    h_y.segment<3>(kBias) = st.acc_lp_age_s * R_world_sensor.row(1).transpose();
  }
  Vec6 dx = Vec6::Zero();
  ScalarUpdate(h_x, -u.y() * scale, r, dx);
  ScalarUpdate(h_y, u.x() * scale, r, dx);
  Inject(dx);
}

void QuatFilter::UpdateMag(const ImuSample& sample, double dt_s) {
  QuatFilterState& st = state_;
  st.mag_disturbed = false;
  st.hard_iron_in_use = false;
  if (!params_.use_mag) return;
  // the field as it was when the gyro's sample was taken: turned back by the field's lag
  const double delay_s = params_.estimate_mag_delay ? st.mag_delay.delay_s() : params_.mag_delay_s;
  const Eigen::Vector3d raw_uT =
      delay_s == 0.0 ? sample.mag_uT
                     : Eigen::Vector3d(QuatFromRotationVector(
                                           -delay_s * (sample.gyr_radps - st.gyr_bias_radps)) *
                                       sample.mag_uT);
  if (!(raw_uT.norm() > kMinNorm)) return;

  const FieldLook raw = Look(st.q_world_sensor, raw_uT);
  if (!st.mag_ref_valid) {
    st.mag_ref_norm_uT = raw.norm_uT;
    st.mag_ref_dip_rad = raw.dip_rad;
    st.mag_ref_valid = true;
    st.mag_ref_settle_left_s = params_.mag_ref_settle_s;
  }
  if (st.mag_ref_settle_left_s > 0.0) {
    // still learning the first reference: it follows every sample, and every sample steers the
    // heading (nothing to test it against yet, as for the first sample when mag_ref_settle_s = 0).
    st.mag_ref_settle_left_s -= dt_s;
    const double settle_gain = LowPassGain(dt_s, params_.mag_ref_settle_s / 3.0);
    st.mag_ref_norm_uT += settle_gain * (raw.norm_uT - st.mag_ref_norm_uT);
    st.mag_ref_dip_rad += settle_gain * (raw.dip_rad - st.mag_ref_dip_rad);
    st.mag_cand_norm_uT = raw.norm_uT;
    st.mag_cand_dip_rad = raw.dip_rad;
    UpdateHeading(raw.world_uT, raw.norm_uT);
    return;
  }
  // disagreement with the reference in units of the tolerance: ≤ 1 passes both tests.
  const auto disagreement = [&](const FieldLook& look) {
    const double norm_err =
        std::abs(look.norm_uT - st.mag_ref_norm_uT) / (params_.mag_norm_tol * st.mag_ref_norm_uT);
    const double dip_err = std::abs(look.dip_rad - st.mag_ref_dip_rad) / params_.mag_dip_tol_rad;
    return std::max(norm_err, dip_err);
  };
  const double select_gain = LowPassGain(dt_s, kModelSelectTau_s);
  const double raw_err = disagreement(raw);
  st.mag_err_raw_lp += select_gain * (raw_err - st.mag_err_raw_lp);
  // the raw field over the last second, with hysteresis: failing (> 1) starts a fresh sphere fit,
  // so that the points of the old environment do not linger in it; clearly passing again (< ½)
  // ends it. a second of orientations where |m + c| happens to look right does not.
  const bool raw_was_bad = st.mag_raw_bad;
  st.mag_raw_bad = raw_was_bad ? st.mag_err_raw_lp >= kRawBackBelow : st.mag_err_raw_lp > 1.0;
  if (st.mag_raw_bad != raw_was_bad) ResetHardIron();
  // the offset is estimated and used only while the raw field fails: a small fitted offset in a
  // passing field is as likely a field gradient or a soft-iron remnant as a hard iron.
  if (params_.estimate_hard_iron && st.mag_raw_bad) FeedHardIron(raw_uT, dt_s);

  FieldLook chosen = raw;
  // a raw sample that passes inside a failing stretch is luck (an orientation where the offset
  // happens to cancel in norm and dip), not a usable heading.
  double chosen_err = st.mag_raw_bad ? std::max(raw_err, 1.0 + kRawBackBelow) : raw_err;
  if (st.hard_iron_valid) {
    const FieldLook cor = Look(st.q_world_sensor, raw_uT - st.hard_iron_uT);
    const double cor_err = disagreement(cor);
    st.mag_err_cor_lp += select_gain * (cor_err - st.mag_err_cor_lp);
    // the model that has explained the recent field better wins.
    if (st.mag_err_cor_lp < st.mag_err_raw_lp) {
      chosen = cor;
      chosen_err = cor_err;
      st.hard_iron_in_use = true;
    }
  } else {
    st.mag_err_cor_lp = st.mag_err_raw_lp;
  }

  if (chosen_err > 1.0) {
    // disturbed: heading rides on the gyro. track a candidate in case this is the new normal.
    st.mag_disturbed = true;
    ++st.mag_rejected;
    // with a sound sphere fit the corrected field is the best guess at the earth's: if even that
    // disagrees with the reference, the reference itself may have been learned with the magnet on
    // (the filter started with it), and the corrected field is the candidate to replace it.
    const FieldLook cand =
        st.hard_iron_fit_ok ? Look(st.q_world_sensor, raw_uT - st.hard_iron_uT) : chosen;
    const bool matches = std::abs(cand.norm_uT - st.mag_cand_norm_uT) <=
                             params_.mag_norm_tol * st.mag_cand_norm_uT &&
                         std::abs(cand.dip_rad - st.mag_cand_dip_rad) <= params_.mag_dip_tol_rad;
    if (!matches) {
      st.mag_cand_norm_uT = cand.norm_uT;
      st.mag_cand_dip_rad = cand.dip_rad;
      st.mag_cand_time_s = 0.0;
      return;
    }
    const double cand_gain = LowPassGain(dt_s, kCandidateTau_s);
    st.mag_cand_norm_uT += cand_gain * (cand.norm_uT - st.mag_cand_norm_uT);
    st.mag_cand_dip_rad += cand_gain * (cand.dip_rad - st.mag_cand_dip_rad);
    if ((sample.gyr_radps - st.gyr_bias_radps).norm() > kNewRefMinRate_radps) {
      st.mag_cand_time_s += dt_s;
    }
    if (params_.mag_new_ref_s > 0.0 && st.mag_cand_time_s >= params_.mag_new_ref_s) {
      // a field that has stayed self-consistent over many orientations is the local field.
      st.mag_ref_norm_uT = st.mag_cand_norm_uT;
      st.mag_ref_dip_rad = st.mag_cand_dip_rad;
      st.mag_cand_time_s = 0.0;
    }
    return;
  }

  st.mag_cand_norm_uT = chosen.norm_uT;
  st.mag_cand_dip_rad = chosen.dip_rad;
  st.mag_cand_time_s = 0.0;
  // the reference follows the undisturbed field slowly (the field differs a little from room to
  // room and across a desk).
  const double ref_gain = LowPassGain(dt_s, params_.mag_ref_tau_s);
  st.mag_ref_norm_uT += ref_gain * (chosen.norm_uT - st.mag_ref_norm_uT);
  st.mag_ref_dip_rad += ref_gain * (chosen.dip_rad - st.mag_ref_dip_rad);
  UpdateHeading(chosen.world_uT, chosen.norm_uT);
}

void QuatFilter::UpdateHeading(const Eigen::Vector3d& m_world, double norm_uT) {
  QuatFilterState& st = state_;
  // tilt-compensated heading: the field is already in the (levelled) world frame. magnetic north
  // is +x, so its heading ψ there is the attitude error about the vertical with the sign flipped.
  const double horizontal_uT = std::hypot(m_world.x(), m_world.y());
  if (!(horizontal_uT > kMinHorizontalFraction * norm_uT)) return;
  const double y = -std::atan2(m_world.y(), m_world.x());
  const double r = params_.heading_noise_rad * params_.heading_noise_rad;

  // scalar update with h = e_heading and a gain restricted so that the field can never tilt the
  // estimate: the tilt entries are zeroed, and the bias may only move along the sensor-frame image
  // of the world vertical (the bias component that makes heading drift). a gain that is not the
  // Kalman gain needs the Joseph form: P ← P − k·uᵀ − u·kᵀ + s·k·kᵀ with u = P·h, s = hᵀPh + r.
  Eigen::Matrix<double, 6, 6>& P = st.P;
  const Vec6 u = P.col(kHeading);
  const double s = u[kHeading] + r;
  Vec6 k = u / s;
  k[kTheta + 0] = 0.0;
  k[kTheta + 1] = 0.0;
  if (params_.estimate_gyro_bias) {
    const Eigen::Vector3d vertical_s = st.q_world_sensor.conjugate() * Eigen::Vector3d::UnitZ();
    k.segment<3>(kBias) = vertical_s * vertical_s.dot(k.segment<3>(kBias));
  }
  JosephUpdate(u, s, k);
  Inject(k * y);
  ++st.heading_updates;
}

void QuatFilter::ReverseTime() {
  QuatFilterState& st = state_;
  // backwards, the reading −ω = −(ω_true + b) is the rate −ω_true plus the bias −b: δb changes
  // sign with b, δθ does not, so only the cross blocks of P do.
  st.t_s = -st.t_s;
  st.time_reversed = !st.time_reversed;
  st.mag_delay.ReverseTime();
  st.gyr_bias_radps = -st.gyr_bias_radps;
  st.last_gyr_radps = -st.last_gyr_radps;
  st.rest_gyr_lp = -st.rest_gyr_lp;
  st.P.block<3, 3>(kTheta, kBias) = -st.P.block<3, 3>(kTheta, kBias);
  st.P.block<3, 3>(kBias, kTheta) = -st.P.block<3, 3>(kBias, kTheta);
  // what the low-passes remember lies ahead in the new direction, not behind: a rest found on
  // it, or an age read with the flipped bias, would be wrong. the rest test starts over, and the
  // accelerometer low-pass counts as fresh.
  st.rest_time_s = 0.0;
  st.at_rest = false;
  st.acc_lp_age_s = 0.0;
}

double WarmStart(QuatFilter& filter, const std::vector<ImuSample>& head) {
  const QuatFilterState fresh = filter.state();
  for (const ImuSample& s : head) filter.Update(s);
  if (!filter.state().initialised) {
    filter.set_state(fresh);
    return std::numeric_limits<double>::quiet_NaN();
  }
  filter.ReverseTime();
  // the newest sample is where the filter already stands; the rest in reverse, rates negated
  for (std::size_t i = head.size(); i-- > 0;) {
    ImuSample s = head[i];
    s.t_s = -s.t_s;
    s.gyr_radps = -s.gyr_radps;
    filter.Update(s);  // the newest (time not increasing) and invalid ones are skipped
  }
  filter.ReverseTime();
  QuatFilterState st = filter.state();
  st.samples = 1;
  st.acc_updates = st.heading_updates = st.mag_rejected = st.rest_samples = 0;
  st.hard_iron_points = st.rejected = 0;
  filter.set_state(st);
  return st.t_s;
}

void QuatFilter::FeedHardIron(const Eigen::Vector3d& mag_uT, double dt_s) {
  QuatFilterState& st = state_;
  // store a point only when the sensor has turned since the last one: only rotation reveals an
  // offset fixed in the sensor frame, and the fit then depends on the orientations seen, not on
  // how long the sensor dwelt at each, nor on the sample rate or the field noise.
  // |q·q_last| = cos(angle/2): no trig needed for the comparison.
  const bool turned =
      std::abs(st.q_world_sensor.dot(st.hi_last_q)) < std::cos(0.5 * params_.hard_iron_step_rad);
  if (st.hi_info(3, 3) == 0.0 || turned) {
    const double keep = 1.0 - 1.0 / params_.hard_iron_memory;
    const Eigen::Vector4d phi(mag_uT.x(), mag_uT.y(), mag_uT.z(), 1.0);
    const double y = mag_uT.squaredNorm();
    st.hi_info = keep * st.hi_info + phi * phi.transpose();
    st.hi_rhs = keep * st.hi_rhs + y * phi;
    st.hi_yy = keep * st.hi_yy + y * y;
    st.hi_last_q = st.q_world_sensor;
    ++st.hard_iron_points;
  }
  st.hi_fit_clock_s += dt_s;
  if (st.hi_fit_clock_s < kFitInterval_s) return;
  st.hi_fit_clock_s = 0.0;
  const double weight = st.hi_info(3, 3);
  if (weight < kMinFitWeight) return;

  // linear least squares for θ = (2c, k): |m|² = 2·m·c + k.
  const Eigen::Vector4d theta = st.hi_info.ldlt().solve(st.hi_rhs);
  const Eigen::Vector3d center_uT = 0.5 * theta.head<3>();
  const double radius2 = theta[3] + center_uT.squaredNorm();
  bool valid = theta.allFinite() && radius2 > 0.0;
  if (valid) {
    const double radius_uT = std::sqrt(radius2);
    // Σ(y − φᵀθ)² from the accumulated moments; a residual δ in |m|² is ≈ 2r·δ|m|.
    const double ssr = st.hi_yy - 2.0 * theta.dot(st.hi_rhs) + theta.dot(st.hi_info * theta);
    const double rms_uT = std::sqrt(std::max(ssr, 0.0) / weight) / (2.0 * radius_uT);
    // coverage: the points' scatter must be wide in every direction, or the centre slides along
    // the thin one (a circle fixes no centre along its axis).
    const Eigen::Vector3d mean_uT = st.hi_info.block<3, 1>(0, 3) / weight;
    const Eigen::Matrix3d scatter =
        st.hi_info.block<3, 3>(0, 0) / weight - mean_uT * mean_uT.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(scatter, Eigen::EigenvaluesOnly);
    const double spread = std::sqrt(std::max(eig.eigenvalues()[0], 0.0)) / radius_uT;
    // a hard iron leaves the sphere's radius at the earth's field: a radius that disagrees with
    // the reference means the points were not one sphere (e.g. a magnet fixed in the room).
    const bool radius_ok = !st.mag_ref_valid || std::abs(radius_uT - st.mag_ref_norm_uT) <=
                                                    params_.mag_norm_tol * st.mag_ref_norm_uT;
    st.hard_iron_fit_ok =
        spread >= params_.hard_iron_min_spread && rms_uT <= params_.hard_iron_max_rms_uT;
    valid = st.hard_iron_fit_ok && radius_ok;
    st.hard_iron_radius_uT = radius_uT;
    st.hard_iron_rms_uT = rms_uT;
    st.hard_iron_spread = spread;
    if (st.hard_iron_fit_ok) st.hard_iron_uT = center_uT;
  } else {
    st.hard_iron_fit_ok = false;
  }
  st.hard_iron_valid = valid;
}

void QuatFilter::ResetHardIron() {
  QuatFilterState& st = state_;
  st.hi_info.setZero();
  st.hi_rhs.setZero();
  st.hi_yy = 0.0;
  st.hard_iron_valid = false;
  st.hard_iron_fit_ok = false;
  st.hard_iron_radius_uT = 0.0;
  st.hard_iron_rms_uT = 0.0;
  st.hard_iron_spread = 0.0;
}

void QuatFilter::ScalarUpdate(const Vec6& h, double y, double r, Vec6& dx) {
  Eigen::Matrix<double, 6, 6>& P = state_.P;
  const Vec6 ph = P * h;
  const double s = h.dot(ph) + r;
  const Vec6 k = ph / s;
  // the innovation is taken against the estimate already moved by the earlier scalar updates.
  dx += k * (y - h.dot(dx));
  // P − P·h·hᵀ·P / s: the optimal-gain form, symmetric by construction.
  P.noalias() -= k * ph.transpose();
}

void QuatFilter::JosephUpdate(const Vec6& ph, double s, const Vec6& k) {
  // (I − k·hᵀ)·P·(I − k·hᵀ)ᵀ + r·k·kᵀ = P − k·uᵀ − u·kᵀ + s·k·kᵀ with u = P·h, s = hᵀPh + r:
  // valid for any gain, so a deliberately restricted one keeps P honest.
  state_.P += s * k * k.transpose() - k * ph.transpose() - ph * k.transpose();
}

void QuatFilter::Inject(const Vec6& dx) {
  QuatFilterState& st = state_;
  const Eigen::Vector3d dtheta_rad = dx.segment<3>(kTheta);
  if (dtheta_rad.squaredNorm() > 0.0) {
    const Eigen::Quaterniond dq = QuatFromRotationVector(dtheta_rad);
    st.q_world_sensor = (dq * st.q_world_sensor).normalized();
    // the low-passed specific force was expressed in the old estimate's frame: move it along.
    st.acc_lp_world_mps2 = dq * st.acc_lp_world_mps2;
  }
  if (params_.estimate_gyro_bias) st.gyr_bias_radps += dx.segment<3>(kBias);
}

}  // namespace armsim::tracker
