#include "sim/sensors/sensor_errors.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sim/model/min_jerk.h"
#include "sim/sensors/decimator.h"
#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

constexpr double kHalfPi = 1.5707963267948966;

// finite and ≥ 0, each axis; the message quotes the smallest (or a non-finite) axis
void RequireNonNegative(const tracker::ParamCheck& check, const char* field,
                        const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i)
    check.Require(std::isfinite(v[i]) && v[i] >= 0.0, field, "must be finite and ≥ 0", v[i]);
}
void RequireNonNegative(const tracker::ParamCheck& check, const char* field, double v) {
  check.Require(std::isfinite(v) && v >= 0.0, field, "must be finite and ≥ 0", v);
}

/// Per-axis stochastic state of one triad: Gauss–Markov bias and random walk.
constexpr int kMaxBiasDecades = 6;

struct NoiseState {
  std::array<Eigen::Vector3d, kMaxBiasDecades> gm{};  // one Gauss–Markov process per decade
  Eigen::Vector3d rw = Eigen::Vector3d::Zero();
};

class TriadPath {
 public:
  TriadPath(const TriadErrors& e, double rate_hz, Rng& rng) : e_(e), K_(e.Matrix()) {
    const double dt = 1.0 / rate_hz;
    // IEEE 952: σ_d = N·√f_s; with the part's own filter the white noise went in before it
    white_sigma_ = e.BandwidthAt(rate_hz) > 0.0
                       ? Eigen::Vector3d::Zero()
                       : Eigen::Vector3d(e.noise_density * std::sqrt(rate_hz));
    n_gm_ = std::clamp(e.bias_decades, 1, kMaxBiasDecades);
    gm_sigma_ = e.bias_instability.unaryExpr([this](double b) {
      return n_gm_ == 1 ? GaussMarkovSigmaForBiasInstability(b)
                        : GaussMarkovBankSigmaForBiasInstability(b);
    });
    for (int j = 0; j < n_gm_; ++j) {
      gm_phi_[j] = std::exp(-dt / (e.bias_correlation_time_s * std::pow(10.0, -j)));
      gm_drive_[j] = gm_sigma_ * std::sqrt(1.0 - gm_phi_[j] * gm_phi_[j]);
      for (auto& st : state_.gm) st.setZero();
    }
    rw_step_ = e.random_walk * std::sqrt(dt);
    stochastic_ = (white_sigma_.array() > 0).any() || (gm_sigma_.array() > 0).any() ||
                  (rw_step_.array() > 0).any();
    // the Gauss–Markov bias starts in its stationary distribution: no warm-up transient
    for (int j = 0; j < n_gm_; ++j)
      for (int i = 0; i < 3; ++i) state_.gm[j][i] = gm_sigma_[i] * normal_(rng);
  }

  /// x: the true (band-limited) quantity at the sampling instant; extra: already in sensor units.
  Eigen::Vector3d Measure(const Eigen::Vector3d& x, const Eigen::Vector3d& extra, Rng& rng) {
    Eigen::Vector3d m = K_ * x + e_.bias + extra;
    if (stochastic_) {
      for (int i = 0; i < 3; ++i) {
        const double w = white_sigma_[i] > 0 ? white_sigma_[i] * normal_(rng) : 0.0;
        m[i] += w + state_.rw[i];
        if (gm_sigma_[i] > 0) {
          for (int j = 0; j < n_gm_; ++j) {
            m[i] += state_.gm[j][i];
            state_.gm[j][i] = gm_phi_[j] * state_.gm[j][i] + gm_drive_[j][i] * normal_(rng);
          }
        }
        if (rw_step_[i] > 0) state_.rw[i] += rw_step_[i] * normal_(rng);
      }
    }
    for (int i = 0; i < 3; ++i) {
      if (e_.range > 0.0 && std::abs(m[i]) > e_.range) {
        m[i] = e_.overflow_value_set ? e_.overflow_value : std::copysign(e_.range, m[i]);
        continue;  // an overflow code is not re-quantised
      }
      if (e_.resolution > 0.0) m[i] = std::round(m[i] / e_.resolution) * e_.resolution;
    }
    return m;
  }

 private:
  const TriadErrors& e_;
  Eigen::Matrix3d K_;
  Eigen::Vector3d white_sigma_, gm_sigma_, rw_step_;
  int n_gm_ = 1;
  std::array<double, kMaxBiasDecades> gm_phi_{};
  std::array<Eigen::Vector3d, kMaxBiasDecades> gm_drive_{};
  bool stochastic_ = false;
  NoiseState state_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

double DisturbanceWeight(const TriadErrors::Disturbance& d, double t) {
  if (t <= d.start_s || t >= d.end_s) return 0.0;
  if (d.ramp_s <= 0.0) return 1.0;
  const double up = (t - d.start_s) / d.ramp_s, down = (d.end_s - t) / d.ramp_s;
  return MinimumJerkBlend(std::min({up, down, 1.0})).s;
}

/// The part's filter: white noise added at the internal rate, then
/// y[n] = y[n−1] + α·(x[n] − y[n−1]) with α = 1 − exp(−2π·f_c/f_int), started at rest on x[0],
/// and sampled every D = f_int/f_out internal samples. The sampled noise is a first-order
/// autoregression of coefficient ρ^D (ρ = 1 − α) and variance σ²·α/(2 − α), so its white density
/// (the low-frequency level an Allan deviation reads) is N_int·g with
///   g² = D·α/(2 − α)·(1 + ρ^D)/(1 − ρ^D)   (NoiseFoldingGain),
/// which exceeds 1 when the filter passes power above the output's Nyquist frequency (it folds
/// into the band: ADXL345's ODR/2 filter, 1 kHz → 100 Hz, gives g = 1.30). The internal-rate
/// density is N/g, so the output shows the stated N at any bandwidth and rate, as a data sheet's
/// figure is measured on the part's output.
/// Noise is added to the true quantity (K and the offsets are applied after; they commute with
/// the linear filter except for their noise, which is what a real part's noise does).
/// It runs as the samples arrive. Its noise must be the draws the whole-record filter made,
/// taken from the run's generator before any per-sample draw: for a record of at most
/// `buffer_limit` samples the noise is drawn up front and held (3 doubles a sample); for a longer
/// one, the filter draws from a copy of the generator as it goes and the run's generator skips
/// the same draws now, which costs each draw twice but holds nothing.
class PartFilter {
 public:
  PartFilter(double rate_hz, double output_rate_hz, double bandwidth_hz,
             const Eigen::Vector3d& density, std::size_t n, std::size_t buffer_limit, Rng& rng)
      : alpha_(1.0 - std::exp(-2.0 * tracker::kPi * bandwidth_hz / rate_hz)),
        // K acts on x, so noise in the sensor's output unit is referred to its input by K ≈ I
        sigma_(density * std::sqrt(rate_hz) /
               NoiseFoldingGain(rate_hz, output_rate_hz, bandwidth_hz)),
        y_(n) {
    std::normal_distribution<double> normal(0.0, 1.0);
    if (n <= buffer_limit) {
      noise_.resize(n, Eigen::Vector3d::Zero());
      for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
          if (sigma_[a] > 0.0) noise_[i][a] = sigma_[a] * normal(rng);
      return;
    }
    rng_ = rng;
    for (std::size_t i = 0; i < n; ++i)  // the run's generator goes on past these draws
      for (int a = 0; a < 3; ++a)
        if (sigma_[a] > 0.0) normal(rng);
  }
  void Push(const Eigen::Vector3d& x) {
    const std::size_t i = y_.received();
    if (i == 0) state_ = x;
    Eigen::Vector3d in = x;
    for (int a = 0; a < 3; ++a)
      if (sigma_[a] > 0.0) in[a] += noise_.empty() ? sigma_[a] * normal_(rng_) : noise_[i][a];
    state_ += alpha_ * (in - state_);
    y_.Push(state_);
  }
  SlidingSeries& output() { return y_; }

 private:
  double alpha_;
  Eigen::Vector3d sigma_, state_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> noise_;  // the record's noise, drawn up front (short records)
  Rng rng_;                             // … or a generator of its own (long ones)
  std::normal_distribution<double> normal_{0.0, 1.0};
  SlidingSeries y_;
};

/// Linear interpolation of an internal-rate series at time t (clamped to the record).
Eigen::Vector3d SampleAt(const SeriesView& y, double rate_hz, double t) {
  const double u = std::clamp(t * rate_hz, 0.0, static_cast<double>(y.total - 1));
  const auto i = static_cast<std::size_t>(std::floor(u));
  const double w = u - static_cast<double>(i);
  const std::size_t last = i + 1 < y.total ? i + 1 : i;
  if (i < y.first || last >= y.first + y.count)
    throw std::logic_error("part filter: read outside the held window of the signal");
  const Eigen::Vector3d* p = y.data - y.first;
  return (i + 1 < y.total) ? Eigen::Vector3d((1.0 - w) * p[i] + w * p[i + 1]) : p[i];
}

void DrawTolerances(TriadErrors& e, Rng& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    e.bias[i] += e.bias_tolerance[i] * u(rng);
    e.scale[i] += e.scale_tolerance[i] * u(rng);
  }
  for (double& t : e.misalignment_rad) t += e.misalignment_tolerance_rad * u(rng);
}

}  // namespace

bool AtFullScale(const TriadErrors& e, const Eigen::Vector3d& m) {
  if (e.range <= 0.0) return false;
  for (int i = 0; i < 3; ++i)
    if (std::abs(m[i]) >= e.range || (e.overflow_value_set && m[i] == e.overflow_value))
      return true;
  return false;
}

double NoiseFoldingGain(double internal_rate_hz, double output_rate_hz, double bandwidth_hz) {
  const double alpha = -std::expm1(-2.0 * tracker::kPi * bandwidth_hz / internal_rate_hz);
  const double d = internal_rate_hz / output_rate_hz;
  const double rho_d = std::exp(-2.0 * tracker::kPi * bandwidth_hz / output_rate_hz);  // ρ^D
  return std::sqrt(d * alpha / (2.0 - alpha) * (1.0 + rho_d) / (1.0 - rho_d));
}

double GaussMarkovBankSigmaForBiasInstability(double b) {
  // a bank one decade apart has an Allan floor of 0.776·σ per process (measured in
  // tests/sim/sensors/sensor_errors_test.cc): σ = 0.664 / 0.776 · B
  return b * 0.664 / 0.776;
}

double GaussMarkovSigmaForBiasInstability(double b) {
  // The Allan deviation of a first-order Gauss–Markov process of σ and correlation time T peaks
  // at 0.6179·σ near τ = 1.89·T (verified by simulation in
  // tests/sim/sensors/sensor_errors_test.cc). Matching that peak to the IEEE 952 floor 0.664·B
  // gives σ = 0.664 / 0.6179 · B.
  constexpr double kFloorPerB = 0.664;
  constexpr double kPeakPerSigma = 0.6179;
  return b * kFloorPerB / kPeakPerSigma;
}

Eigen::Matrix3d TriadErrors::Matrix() const {
  if (K) return *K;
  const auto& t = misalignment_rad;  // t_xy, t_xz, t_yx, t_yz, t_zx, t_zy
  Eigen::Matrix3d T;
  T << 1.0, -t[0], t[1], t[2], 1.0, -t[3], -t[4], t[5], 1.0;  // eq. (2)
  return (Eigen::Vector3d::Ones() + scale).asDiagonal() * T;
}

bool TriadErrors::IsIdeal() const {
  return !K && scale.isZero(0.0) && bias.isZero(0.0) && noise_density.isZero(0.0) &&
         bias_instability.isZero(0.0) && random_walk.isZero(0.0) && resolution == 0.0 &&
         range == 0.0 && bandwidth_hz == 0.0 && bandwidth_odr_ratio == 0.0 &&
         bias_tolerance.isZero(0.0) && scale_tolerance.isZero(0.0) &&
         misalignment_tolerance_rad == 0.0 && g_sensitivity.isZero(0.0) && hard_iron.isZero(0.0) &&
         soft_iron.isIdentity(0.0) && disturbances.empty() &&
         std::all_of(misalignment_rad.begin(), misalignment_rad.end(),
                     [](double a) { return a == 0.0; });
}

void TriadErrors::Validate() const {
  const tracker::ParamCheck check("TriadErrors");
  if (!scale.allFinite() || (scale.array() <= -1.0).any())
    throw tracker::ParamError("TriadErrors", "scale", "must be finite and > −1");
  for (double a : misalignment_rad)
    if (!std::isfinite(a) || std::abs(a) >= kHalfPi)
      throw tracker::ParamError("TriadErrors", "misalignment_deg", "must be within ±90°");
  if (K && (!K->allFinite() || std::abs(K->determinant()) < 1e-9))
    throw tracker::ParamError("TriadErrors", "K", "must be finite and invertible");
  if (!bias.allFinite()) throw tracker::ParamError("TriadErrors", "bias", "must be finite");
  RequireNonNegative(check, "noise_density", noise_density);
  RequireNonNegative(check, "bias_instability", bias_instability);
  RequireNonNegative(check, "random_walk", random_walk);
  if (!(bias_correlation_time_s > 0.0) || !std::isfinite(bias_correlation_time_s))
    throw tracker::ParamError("TriadErrors", "bias_correlation_time_s", "must be > 0");
  if (bias_decades < 1 || bias_decades > kMaxBiasDecades)
    throw tracker::ParamError("TriadErrors", "bias_decades", "must be in [1, 6]");
  RequireNonNegative(check, "resolution", resolution);
  RequireNonNegative(check, "range", range);
  RequireNonNegative(check, "bias_tolerance", bias_tolerance);
  RequireNonNegative(check, "scale_tolerance", scale_tolerance);
  RequireNonNegative(check, "misalignment_tolerance_deg", misalignment_tolerance_rad);
  if (misalignment_tolerance_rad >= kHalfPi)
    throw tracker::ParamError("TriadErrors", "misalignment_tolerance_deg", "must be < 90°");
  if (!std::isfinite(overflow_value))
    throw tracker::ParamError("TriadErrors", "overflow_value", "must be finite");
  if (!std::isfinite(bandwidth_hz) || bandwidth_hz < 0.0 || bandwidth_hz > 2000.0)
    throw tracker::ParamError("TriadErrors", "bandwidth_hz", "must be in [0, 2000] Hz");
  if (!std::isfinite(bandwidth_odr_ratio) || bandwidth_odr_ratio < 0.0 ||
      bandwidth_odr_ratio > 10.0)
    throw tracker::ParamError("TriadErrors", "bandwidth_odr_ratio", "must be in [0, 10]");
  if (bandwidth_hz > 0.0 && bandwidth_odr_ratio > 0.0)
    throw tracker::ParamError("TriadErrors", "bandwidth_hz",
                              "and bandwidth_odr_ratio exclude each other");
  if (!g_sensitivity.allFinite())
    throw tracker::ParamError("TriadErrors", "g_sensitivity", "must be finite");
  if (!hard_iron.allFinite())
    throw tracker::ParamError("TriadErrors", "hard_iron", "must be finite");
  if (!soft_iron.allFinite() || std::abs(soft_iron.determinant()) < 1e-9)
    throw tracker::ParamError("TriadErrors", "soft_iron", "must be finite and invertible");
  for (const auto& d : disturbances) {
    if (!(d.end_s > d.start_s) || d.ramp_s < 0.0 || 2.0 * d.ramp_s > d.end_s - d.start_s ||
        !d.field.allFinite())
      throw tracker::ParamError(
          "TriadErrors", "disturbances",
          "need end_s > start_s, 0 ≤ 2·ramp_s ≤ end_s − start_s, finite field");
  }
}

bool TimingErrors::IsIdeal() const {
  return clock_offset_s == 0.0 && clock_drift_ppm == 0.0 && jitter_s == 0.0 &&
         drop_probability == 0.0;
}

void TimingErrors::Validate() const {
  const tracker::ParamCheck check("TimingErrors");
  if (!std::isfinite(clock_offset_s) || std::abs(clock_offset_s) > 10.0)
    throw tracker::ParamError("TimingErrors", "clock_offset_s", "must be within ±10 s");
  if (!std::isfinite(clock_drift_ppm) || std::abs(clock_drift_ppm) > 1e5)
    throw tracker::ParamError("TimingErrors", "clock_drift_ppm", "must be within ±100000");
  RequireNonNegative(check, "jitter_s", jitter_s);
  if (jitter_s > 0.1) throw tracker::ParamError("TimingErrors", "jitter_s", "must be ≤ 0.1 s");
  if (!(drop_probability >= 0.0 && drop_probability < 1.0))
    throw tracker::ParamError("TimingErrors", "drop_probability", "must be in [0, 1)");
}

ErrorSensorModel::ErrorSensorModel(ImuErrors errors, std::uint64_t unit_seed)
    : unit_(std::move(errors)) {
  // one draw per unit, from its own stream: two ADXL345s in a scenario differ, and the draw does
  // not change when the noise settings do
  Rng rng(unit_seed);
  DrawTolerances(unit_.acc, rng);
  DrawTolerances(unit_.gyr, rng);
  DrawTolerances(unit_.mag, rng);
}

namespace {

/// ErrorSensorModel's signal path, sample by sample as the internal-rate signal arrives. Output
/// sample k is made once the input reaches its sampling instant plus the filter's half width;
/// the generator is drawn in the order of the whole-record computation (the jitter, then the
/// accelerometer, gyroscope and magnetometer noise, then the drop), so a streamed run and a
/// whole-signal Measure give the same samples.
class ErrorStream final : public MeasureStream {
 public:
  ErrorStream(const ImuErrors& unit, double input_rate_hz, std::size_t n, double output_rate_hz,
              std::size_t noise_buffer_limit, Rng& rng, std::vector<tracker::ImuSample>& out)
      : unit_(unit),
        dec_(input_rate_hz, output_rate_hz),
        input_rate_hz_(input_rate_hz),
        output_rate_hz_(output_rate_hz),
        n_(n),
        n_out_(dec_.OutputCount(n)),
        duration_s_(n == 0 ? 0.0 : static_cast<double>(n - 1) / input_rate_hz),
        acc_(unit_.acc, output_rate_hz, rng),
        gyr_(unit_.gyr, output_rate_hz, rng),
        mag_(unit_.mag, output_rate_hz, rng),
        rng_(rng),
        out_(out),
        raw_{SlidingSeries(n), SlidingSeries(n), SlidingSeries(n)} {
    const TriadErrors* triads[3] = {&unit_.acc, &unit_.gyr, &unit_.mag};
    for (int j = 0; j < 3; ++j) {  // parts with their own filter: sampled without the FIR
      const double bw = triads[j]->BandwidthAt(output_rate_hz);
      if (bw > 0.0)
        part_[j].emplace(input_rate_hz, output_rate_hz, bw, triads[j]->noise_density, n,
                         noise_buffer_limit, rng);
    }
    // how far before its nominal instant a jittered sample may read (12 σ: never, in practice;
    // a read further back throws rather than use a dropped sample)
    back_s_ = 12.0 * unit_.timing.jitter_s;
    out_.reserve(out_.size() + n_out_);
  }

  void Push(const IdealImuPoint& x) override {
    if (raw_[0].received() == n_)
      throw std::logic_error("sensor stream: more samples than declared");
    raw_[0].Push(x.acc_mps2), raw_[1].Push(x.gyr_radps), raw_[2].Push(x.mag_uT);
    const Eigen::Vector3d* in[3] = {&x.acc_mps2, &x.gyr_radps, &x.mag_uT};
    for (int j = 0; j < 3; ++j)
      if (part_[j]) part_[j]->Push(*in[j]);
    Drain();
  }
  void Finish() override {
    if (raw_[0].received() != n_)
      throw std::logic_error("sensor stream: fewer samples than declared");
    Drain();
  }

 private:
  /// the unit's clock tick k happens at true time t with (1 + drift)·t + offset = tick
  double Nominal(std::size_t k) const {
    const TimingErrors& tm = unit_.timing;
    const double tick = static_cast<double>(k) / output_rate_hz_;
    return tm.IsIdeal() ? tick : (tick - tm.clock_offset_s) / (1.0 + 1e-6 * tm.clock_drift_ppm);
  }
  /// the input index at or before time t: a sample reads Centre ± (half width + 2) at most
  long Centre(double t) const { return static_cast<long>(std::floor(t * input_rate_hz_)); }

  void Drain() {
    const TimingErrors& tm = unit_.timing;
    const long half = dec_.half_width();
    while (k_ < n_out_) {
      if (!pending_) {  // the sampling instant, jitter drawn once
        t_ = Nominal(k_);
        if (!tm.IsIdeal()) {
          if (tm.jitter_s > 0.0) t_ += tm.jitter_s * normal_(rng_);
          t_ = std::clamp(t_, 0.0, duration_s_);
        }
        pending_ = true;
      }
      const long hi = std::min(Centre(t_) + half + 2, static_cast<long>(n_) - 1);
      if (hi >= static_cast<long>(raw_[0].received())) return;
      Emit();
      pending_ = false;
      ++k_;
      const long keep = Centre(Nominal(k_) - back_s_) - half - 2;
      if (keep > 0)
        for (int j = 0; j < 3; ++j) {
          raw_[j].DropBefore(static_cast<std::size_t>(keep));
          if (part_[j]) part_[j]->output().DropBefore(static_cast<std::size_t>(keep));
        }
    }
  }

  void Emit() {
    const TimingErrors& tm = unit_.timing;
    tracker::ImuSample s;
    s.t_s = static_cast<double>(k_) / output_rate_hz_;  // the unit's own clock tick
    Eigen::Vector3d v[3];                               // acc, gyr, mag at the instant
    for (int j = 0; j < 3; ++j) {
      v[j] = tm.IsIdeal() ? dec_.At(raw_[j].view(), k_) : dec_.AtTime(raw_[j].view(), t_);
      if (part_[j]) v[j] = SampleAt(part_[j]->output().view(), input_rate_hz_, t_);
    }
    const Eigen::Vector3d &a = v[0], &w = v[1], &b = v[2];
    Eigen::Vector3d disturbance = Eigen::Vector3d::Zero();
    for (const auto& d : unit_.mag.disturbances) disturbance += DisturbanceWeight(d, t_) * d.field;
    s.acc_mps2 = acc_.Measure(a, Eigen::Vector3d::Zero(), rng_);
    s.gyr_radps = gyr_.Measure(w, unit_.gyr.g_sensitivity * a, rng_);
    // soft iron acts on the field first, then the sensor's own K: m = K·(S·B) + h + b
    s.mag_uT = mag_.Measure(unit_.mag.soft_iron * b, unit_.mag.hard_iron + disturbance, rng_);
    // a dropped sample is still measured (the noise processes run on), just never delivered
    if (tm.drop_probability > 0.0 && uniform_(rng_) < tm.drop_probability) return;
    out_.push_back(s);
  }

  ImuErrors unit_;  // a copy: the triad paths refer to it
  Decimator dec_;
  double input_rate_hz_, output_rate_hz_;
  std::size_t n_, n_out_;
  double duration_s_, back_s_ = 0.0;
  TriadPath acc_, gyr_, mag_;  // constructed in this order: their first draws
  Rng& rng_;
  std::vector<tracker::ImuSample>& out_;
  SlidingSeries raw_[3];  // acc, gyr, mag
  std::optional<PartFilter> part_[3];
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::size_t k_ = 0;
  bool pending_ = false;
  double t_ = 0.0;
};

}  // namespace

std::unique_ptr<MeasureStream> ErrorSensorModel::Start(double input_rate_hz, std::size_t n,
                                                       double output_rate_hz, Rng& rng,
                                                       std::vector<tracker::ImuSample>& out) const {
  return std::make_unique<ErrorStream>(unit_, input_rate_hz, n, output_rate_hz, noise_buffer_limit_,
                                       rng, out);
}

}  // namespace armsim::sim
