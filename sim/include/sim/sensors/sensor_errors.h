#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/sensors/sensor_model.h"

/// Error models of a MEMS IMU: one `TriadErrors` per sensor (accelerometer, gyroscope,
/// magnetometer) plus the unit's timing. Every field is a scenario key (docs/sensor-models.md);
/// values are SI in the sensor's quantity: m/s² (accelerometer), rad/s (gyroscope), µT
/// (magnetometer). Noise conventions are IEEE Std 952: a white-noise density N gives discrete
/// samples of σ = N·√f_s and an Allan deviation N/√τ.
namespace armsim::sim {

/// Deterministic and stochastic errors of one three-axis sensor: m = K·x + b + noise, then
/// saturation and quantisation.
struct TriadErrors {
  // --- scale and misalignment: the paper's eq. (2) K = diag(1 + scale)·T, or a full K (eq. 3)
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();  ///< scale_factor error per axis (0.01 = +1 %)
  /// misalignment_deg: the paper's T angles (t_xy, t_xz, t_yx, t_yz, t_zx, t_zy), degrees in the
  /// file, radians here: T = [[1, −t_xy, t_xz], [t_yx, 1, −t_yz], [−t_zx, t_zy, 1]].
  std::array<double, 6> misalignment_rad{};
  std::optional<Eigen::Matrix3d> K;  ///< full 3×3 matrix; replaces scale/misalignment
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< constant bias b
  // --- noise (per axis), IEEE 952 units
  Eigen::Vector3d noise_density = Eigen::Vector3d::Zero();     ///< white noise N, unit/√Hz
  Eigen::Vector3d bias_instability = Eigen::Vector3d::Zero();  ///< B (Allan floor / 0.664), unit
  double bias_correlation_time_s = 100.0;  ///< Gauss–Markov correlation time of the bias
  /// 1: one Gauss–Markov process (σ = 1.075·B, Allan peak 0.664·B near 1.89·T). n > 1: a
  /// flicker-like bank of n processes with correlation times T, T/10, …, T/10ⁿ⁻¹, each of
  /// σ = 0.856·B, whose Allan deviation is flat at ≈ 0.664·B over those decades.
  int bias_decades = 1;
  Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();  ///< K (rate random walk), unit/√s
  // --- output stage
  double resolution = 0.0;          ///< one LSB; 0: no quantisation
  double range = 0.0;               ///< full scale ±range; 0: unlimited
  bool overflow_value_set = false;  ///< true: an axis past range reads overflow_value (HMC5883L)
  double overflow_value = 0.0;      ///< the overflow reading, in the sensor's unit
  /// The part's own output filter: a first-order low-pass of this −3 dB bandwidth, run at the
  /// internal rate on signal + white noise and then sampled at each output instant (as a part
  /// that filters internally and is polled). 0: the ideal anti-alias filter instead.
  double bandwidth_hz = 0.0;
  double bandwidth_odr_ratio = 0.0;  ///< the same as a fraction of the output rate (ADXL345: 0.5)
  /// The bandwidth in Hz at this output rate (0 when none is set).
  double BandwidthAt(double output_rate_hz) const {
    return bandwidth_hz > 0.0 ? bandwidth_hz : bandwidth_odr_ratio * output_rate_hz;
  }
  // --- per-unit tolerances: each unit draws its own scale, bias and misalignment once per run
  Eigen::Vector3d bias_tolerance = Eigen::Vector3d::Zero();   ///< ± limit, uniform draw
  Eigen::Vector3d scale_tolerance = Eigen::Vector3d::Zero();  ///< ± limit, uniform draw
  double misalignment_tolerance_rad = 0.0;                    ///< ± limit on each T angle
  // --- sensor-specific terms
  Eigen::Matrix3d g_sensitivity =
      Eigen::Matrix3d::Zero();                          ///< gyro: rad/s per m/s² of specific force
  Eigen::Vector3d hard_iron = Eigen::Vector3d::Zero();  ///< magnetometer: offset, µT
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  ///< magnetometer: m = S·B + h
  struct Disturbance {
    double start_s = 0.0, end_s = 0.0,
           ramp_s = 0.0;  ///< full field between start+ramp and end−ramp
    Eigen::Vector3d field = Eigen::Vector3d::Zero();  ///< added field, sensor frame, µT
  };
  std::vector<Disturbance> disturbances;  ///< magnetometer: time-windowed added fields

  /// The effective K of eq. (2)/(3).
  Eigen::Matrix3d Matrix() const;
  /// True when the triad adds nothing (the ideal part).
  bool IsIdeal() const;
  /// Throws tracker::ParamError for impossible values; the field is the scenario key.
  void Validate() const;
};

/// Timing of one wireless unit against true time.
struct TimingErrors {
  double clock_offset_s = 0.0;    ///< the unit's clock reads true time + offset
  double clock_drift_ppm = 0.0;   ///< and runs fast by this many parts per million
  double jitter_s = 0.0;          ///< σ of each sample instant around its tick (timestamp = tick)
  double drop_probability = 0.0;  ///< each sample is lost with this probability
  bool IsIdeal() const;
  void Validate() const;
};

struct ImuErrors {
  TriadErrors acc, gyr, mag;
  TimingErrors timing;
};

/// A unit built from ImuErrors: draws its tolerances once (from `unit_seed`), then measures.
/// Signal path per output sample: the anti-alias filter and decimation of sim/sensors/decimator.h,
/// evaluated at the unit's true sampling instant; K·x + b (+ g-sensitivity, hard/soft iron,
/// disturbances); + white noise, Gauss–Markov bias and random walk; saturation; quantisation.
class ErrorSensorModel final : public SensorModel {
 public:
  ErrorSensorModel(ImuErrors errors, std::uint64_t unit_seed);
  std::string name() const override { return "errors"; }
  std::unique_ptr<MeasureStream> Start(double input_rate_hz, std::size_t input_count,
                                       double output_rate_hz, Rng& rng,
                                       std::vector<tracker::ImuSample>& out) const override;
  /// The unit's drawn instance (tolerances applied): what a calibration should recover.
  const ImuErrors& unit() const { return unit_; }
  /// A part with its own filter (`bandwidth_*`) draws its internal-rate noise up front and holds
  /// it for records of at most this many internal samples (24 bytes a sample); a longer record
  /// draws it twice instead, holding nothing. Both give the same samples. Default 2¹⁷ (131 s at
  /// 1 kHz, 3 MB a sensor).
  void set_noise_buffer_limit(std::size_t samples) { noise_buffer_limit_ = samples; }

 private:
  ImuErrors unit_;
  std::size_t noise_buffer_limit_ = std::size_t{1} << 17;
};

/// True when a reading `m` of triad `e` is at full scale on any axis: ±range (saturated) or the
/// part's overflow code. A triad without a range never is.
bool AtFullScale(const TriadErrors& e, const Eigen::Vector3d& m);

/// A part's own first-order filter of −3 dB `bandwidth_hz`, run at `internal_rate_hz` and sampled
/// at `output_rate_hz`: how much it multiplies the white density of noise added before it, as an
/// Allan deviation of the output reads it (≥ 1: power above the output's Nyquist frequency folds
/// into the band; → 1 as the bandwidth falls). The internal noise is divided by it.
double NoiseFoldingGain(double internal_rate_hz, double output_rate_hz, double bandwidth_hz);
/// σ of the first-order Gauss–Markov bias whose Allan deviation peak equals 0.664·B.
double GaussMarkovSigmaForBiasInstability(double b);
/// σ of each process of a bank one decade apart whose Allan floor is 0.664·B.
double GaussMarkovBankSigmaForBiasInstability(double b);

}  // namespace armsim::sim
