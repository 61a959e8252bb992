#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string_view>
#include <vector>

#include "tracker/imu_sample.h"
#include "tracker/mag_delay.h"

/// armsim's own attitude filter for one IMU: a multiplicative (error-state) Kalman filter on the
/// unit quaternion with gyro-bias estimation, tilt-compensated magnetic heading, acceleration
/// gating, rest detection and magnetic-disturbance rejection. World frame north-east-down, like
/// EulerKf (tracker/euler_kf.h); the design and its parameters are in docs/tracker.md.
///
/// Error state (6): δx = (δθ, δb). The attitude error is global (world frame):
///   q_true = Exp(δθ) ⊗ q_est, δθ in rad;   b_true = b_est + δb, rad/s (sensor frame).
/// P is the 6×6 covariance of δx. Code outside the filter (the elbow constraints) may read the
/// state, apply its own correction to q, b and P, and write it back with set_state().
namespace armsim::tracker {

/// What a gyro sample is, which decides how two samples become a rotation.
enum class GyroSamples {
  /// the rate at the sample's time stamp (the harness's zero-phase decimated signals): the
  /// rotation over (t_{k−1}, t_k] is by the mean of the two bracketing samples, (ω_{k−1} + ω_k)/2
  /// (trapezoidal, second order)
  kInstantaneous,
  /// the mean rate over the interval that ends at its time stamp (what a part's decimation filter
  /// delivers; its group delay is then at least half a sample): the rotation over (t_{k−1}, t_k]
  /// is by ω_k, exact for such samples
  kIntervalMean,
};

/// "instantaneous" | "interval_mean" (scenario files, `armsim track --gyro-samples`).
const char* GyroSamplesName(GyroSamples g);
/// The value of a name above; false (and `out` unchanged) for any other text.
bool GyroSamplesFromString(std::string_view name, GyroSamples& out);

struct QuatFilterParams {
  double gravity_mps2 = 9.80665;  ///< local gravity, m/s²
  /// instantaneous for simulated signals; real recordings: kIntervalMean (armsim track's default)
  GyroSamples gyro_samples = GyroSamples::kInstantaneous;
  // Process noise.
  double gyro_noise_radps = 0.005;  ///< σ of the rate error, rad/s (white, per sample: σ·Δt)
  /// σ of the gyro's scale/misalignment error as a fraction of the rate (0.2 %): adds
  /// (σ·|ω|·Δt)² to the attitude process noise, so the filter leans on acc/mag in fast turns.
  double gyro_scale_noise = 0.002;
  double gyro_bias_walk_radps2 = 1e-4;  ///< bias random walk, rad/s per √s
  double gyro_bias_init_radps = 0.05;   ///< initial σ of each bias component, rad/s
  bool estimate_gyro_bias = true;       ///< false: bias held at zero (ablation)
  // Accelerometer (inclination).
  double acc_noise_mps2 = 0.5;  ///< σ of the specific-force direction measurement, m/s²
  double acc_gate_mps2 = 1.5;   ///< skip the update when | |a| − g | exceeds this; ≤ 0: never
                                ///< (|a| of the low-passed specific force, see acc_lp_tau_s)
  /// τ of the low-pass applied to the specific force in the (estimated) world frame before it is
  /// used as the gravity direction, s: linear accelerations average out, gravity does not; 0: raw.
  double acc_lp_tau_s = 1.0;
  // Magnetometer (heading only: the update never tilts the estimate).
  double heading_noise_rad = 0.10;  ///< σ of the tilt-compensated heading, rad
  bool use_mag = true;              ///< false: 6-D filter, heading on the gyro alone
  /// estimate how far the field's samples lag the gyro's from the recording (tracker/mag_delay.h)
  /// and read each field sample as turned back by that delay, Exp(−ω·δ)·m. false (default): use
  /// the fixed mag_delay_s (0: the field as sampled). Off by default: on BROAD the estimate is
  /// consistent (12–13 ms on every trial), but the compensated field then passes the disturbance
  /// tests near a stationary magnet that the delayed one failed (docs/tracker.md).
  bool estimate_mag_delay = false;
  double mag_delay_s = 0.0;         ///< the fixed delay, s, when not estimated (|δ| ≤ 0.1 s)
  double mag_norm_tol = 0.10;       ///< disturbed if | |m| − reference | > tol·reference
  double mag_dip_tol_rad = 0.0873;  ///< disturbed if |dip − reference dip| > tol (5°)
  double mag_ref_tau_s = 30.0;      ///< the reference follows undisturbed samples with this τ, s
  /// a disturbed field that stays self-consistent this long while the sensor turns becomes the new
  /// reference (the sensor was moved to another place), s; ≤ 0: never.
  double mag_new_ref_s = 20.0;
  /// the first reference is learned over this long after the initialisation, from every sample
  /// (low-pass τ = a third of it), not from the first sample alone: one sample's tilt is off by
  /// its linear acceleration (skin-mounted sensors: several degrees), and a reference dip that far
  /// off would reject every later field. s; 0: the first sample's field.
  double mag_ref_settle_s = 3.0;
  // Hard iron (a field offset fixed in the sensor frame, e.g. a magnet on the sensor), estimated
  // online by a sphere fit while the raw field fails the disturbance tests, and used only while
  // the fit is well determined.
  bool estimate_hard_iron = true;     ///< false: the raw field is always used
  double hard_iron_memory = 300.0;    ///< fit memory, in stored field points (≥ 10)
  double hard_iron_step_rad = 0.1;    ///< a field point is stored when the sensor turned this far
  double hard_iron_min_spread = 0.2;  ///< need √(smallest scatter eigenvalue) ≥ this·radius
  double hard_iron_max_rms_uT = 2.5;  ///< need the fit's RMS residual ≤ this, µT
  // Rest detection (gyro bias is observed directly at rest).
  // A sensor is still when its readings stay steady, whatever its bias: each of ω, a (and m,
  // with use_mag) within a band of its own low-passed value (time constant rest_lp_tau_s), with
  // | |a| − g | small, for rest_min_s. Testing |ω − b| instead would never see rest while the
  // bias estimate is still far off (an L3G4200D's zero-rate level is up to ±10 °/s). A steady
  // turn about the vertical is told apart by the field turning in the sensor frame; with
  // use_mag = false, |ω − b| < rest_gyro_radps is required as well.
  double rest_gyro_radps = 0.035;       ///< |ω − ω_lp| below this …
  double rest_acc_mps2 = 0.5;           ///< … and |a − a_lp| and | |a| − g | below this …
  double rest_mag_uT = 2.0;             ///< … and |m − m_lp| below this (use_mag) …
  double rest_lp_tau_s = 0.5;           ///< time constant of those low-passes, s
  double rest_min_s = 0.5;              ///< … for this long = at rest
  double rest_bias_noise_radps = 0.01;  ///< σ of one gyro sample read as the bias at rest, rad/s
  double max_gap_s = 1.0;               ///< a larger time step re-initialises from acc/mag
  /// Throws ParamError (tracker/param_error.h) naming the offending field.
  void Validate() const;
};

/// Everything the filter remembers; readable and restorable (set_state).
struct QuatFilterState {
  bool initialised = false;
  double t_s = 0.0;  ///< time of the last accepted sample
  Eigen::Quaterniond q_world_sensor = Eigen::Quaterniond::Identity();  ///< NED ← sensor
  Eigen::Vector3d gyr_bias_radps = Eigen::Vector3d::Zero();            ///< sensor frame
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Vector3d last_gyr_radps = Eigen::Vector3d::Zero();  ///< for trapezoidal integration
  /// fed backwards in time (ReverseTime): an interval-mean sample then belongs to the interval
  /// after it, the one just left, so the last sample is the one that covers it
  bool time_reversed = false;
  /// low-passed specific force in the estimated world frame; rotated with every correction, so it
  /// stays expressed in the current estimate's frame.
  Eigen::Vector3d acc_lp_world_mps2 = Eigen::Vector3d::Zero();
  double acc_lp_age_s = 0.0;  ///< mean age of the samples in that low-pass, s
  // Learned magnetic reference (from undisturbed samples).
  bool mag_ref_valid = false;
  double mag_ref_norm_uT = 0.0;
  double mag_ref_dip_rad = 0.0;
  double mag_ref_settle_left_s = 0.0;  ///< while > 0 the reference is still being learned
  // Candidate for a new reference while disturbed (see QuatFilterParams::mag_new_ref_s).
  double mag_cand_norm_uT = 0.0;
  double mag_cand_dip_rad = 0.0;
  double mag_cand_time_s = 0.0;  ///< how long the disturbed field has matched the candidate
  // Hard-iron sphere fit: |m|² = 2·m·c + k over the stored points, k = r² − |c|², with forgetting.
  Eigen::Matrix4d hi_info = Eigen::Matrix4d::Zero();              ///< Σ w·φφᵀ, φ = (m, 1)
  Eigen::Vector4d hi_rhs = Eigen::Vector4d::Zero();               ///< Σ w·φ·|m|²
  double hi_yy = 0.0;                                             ///< Σ w·|m|⁴
  Eigen::Quaterniond hi_last_q = Eigen::Quaterniond::Identity();  ///< orientation at the last point
  double hi_fit_clock_s = 0.0;    ///< time since the fit was last solved
  bool hard_iron_fit_ok = false;  ///< the last fit is well determined (coverage and residual)
  bool hard_iron_valid = false;  ///< … and its radius matches the reference: the offset is usable
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();  ///< last sound offset, sensor frame, µT
  double hard_iron_radius_uT = 0.0;
  double hard_iron_rms_uT = 0.0;
  double hard_iron_spread = 0.0;  ///< √(smallest scatter eigenvalue) / radius of the last fit
  /// low-passed normalised disagreement with the reference of the raw and the offset-corrected
  /// field: the smaller one is used (1 = at the tolerance).
  double mag_err_raw_lp = 0.0;
  double mag_err_cor_lp = 0.0;
  bool hard_iron_in_use = false;  ///< the newest sample's field was offset-corrected
  /// the raw field has failed the tests over the last second (the fit runs only then).
  bool mag_raw_bad = false;
  // Flags for the newest sample.
  bool at_rest = false;
  double rest_time_s = 0.0;                               ///< how long the rest condition has held
  Eigen::Vector3d rest_gyr_lp = Eigen::Vector3d::Zero();  ///< low-passed readings, sensor frame
  Eigen::Vector3d rest_acc_lp = Eigen::Vector3d::Zero();
  Eigen::Vector3d rest_mag_lp = Eigen::Vector3d::Zero();
  bool mag_disturbed = false;
  MagDelayEstimator mag_delay;  ///< the field's lag behind the gyro (estimate_mag_delay)
  // Counters.
  std::uint64_t samples = 0;
  std::uint64_t acc_updates = 0;
  std::uint64_t heading_updates = 0;
  std::uint64_t mag_rejected = 0;  ///< samples whose field was judged disturbed
  std::uint64_t rest_samples = 0;
  std::uint64_t hard_iron_points = 0;  ///< field points stored in the sphere fit, all fits
  std::uint64_t rejected = 0;  ///< samples ignored: non-finite values or time not increasing
};

/// One accepted sample as the fixed-interval smoother needs it (tracker/quat_smoother.h): the
/// prediction to this sample from the previous one and the estimate after this sample's updates.
struct QuatFilterStep {
  bool linked = false;  ///< predicted from the previous accepted sample (false: initialised here)
  double dt_s = 0.0;    ///< the prediction's time step (linked)
  Eigen::Quaterniond q_pred = Eigen::Quaterniond::Identity();  ///< after Predict (linked)
  Eigen::Vector3d b_pred = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> P_pred = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< after the updates
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
};

class QuatFilter {
 public:
  explicit QuatFilter(const QuatFilterParams& params = {});  ///< validates params

  /// Feeds one sample. The first (or one after a gap > max_gap_s) initialises the orientation
  /// from the accelerometer and magnetometer. Non-finite samples and samples whose time does not
  /// increase are counted in state().rejected and ignored. Does not allocate or throw.
  void Update(const ImuSample& sample);
  /// The same, and for an accepted sample fills `step` (returns true); false for an ignored one.
  bool Update(const ImuSample& sample, QuatFilterStep& step);

  /// Current orientation, sensor → world (NED).
  Eigen::Quaterniond q_world_sensor() const { return state_.q_world_sensor; }
  const QuatFilterState& state() const { return state_; }
  void set_state(const QuatFilterState& state) { state_ = state; }
  const QuatFilterParams& params() const { return params_; }

  /// Re-expresses the state for the same samples fed backwards in time (t → −t, ω → −ω: the
  /// bias and its cross-covariance change sign), so that a backward pass runs through Update
  /// unchanged. A second call restores the forward form.
  void ReverseTime();

 private:
  bool Step(const ImuSample& sample, QuatFilterStep* step);
  void Initialise(const ImuSample& sample);
  void Predict(const Eigen::Vector3d& gyr_radps, double dt_s);
  void UpdateRest(const ImuSample& sample, double dt_s);
  void UpdateAcc(const ImuSample& sample, double dt_s);
  void UpdateMag(const ImuSample& sample, double dt_s);
  /// the tilt-compensated heading update from a field already seen through the estimate.
  void UpdateHeading(const Eigen::Vector3d& m_world_uT, double norm_uT);
  void FeedHardIron(const Eigen::Vector3d& mag_uT, double dt_s);
  void ResetHardIron();
  /// sequential scalar update h·δx = y with variance r, accumulating the correction in dx.
  void ScalarUpdate(const Eigen::Matrix<double, 6, 1>& h, double y, double r,
                    Eigen::Matrix<double, 6, 1>& dx);
  /// P ← (I − k·hᵀ)·P·(I − k·hᵀ)ᵀ + r·k·kᵀ for any gain k, given ph = P·h and s = hᵀPh + r.
  void JosephUpdate(const Eigen::Matrix<double, 6, 1>& ph, double s,
                    const Eigen::Matrix<double, 6, 1>& k);
  /// moves the estimate by dx (q ← Exp(δθ) ⊗ q, b ← b + δb) and the world-frame low-pass with it.
  void Inject(const Eigen::Matrix<double, 6, 1>& dx);

  QuatFilterParams params_;
  QuatFilterState state_;
};

/// Warm start, for a recording whose first seconds may be held before the output starts: feeds
/// `head` (time order) forward, then backward (ReverseTime), and leaves the filter at the first
/// accepted sample's time with the orientation, gyro bias and magnetic reference learned from the
/// whole head instead of from its first sample. The counters restart as if only that sample had
/// been fed. Returns its time (the next sample to feed is the one after it); NaN when no sample
/// was accepted (the filter is then left as new).
double WarmStart(QuatFilter& filter, const std::vector<ImuSample>& head);

}  // namespace armsim::tracker
