#pragma once

#include <Eigen/Core>
#include <vector>

/// Anti-alias filter and decimation from the internal simulation rate to a sensor's output rate.
///
/// A linear-phase FIR low-pass (Blackman-windowed sinc, unity DC gain) centred on each output
/// instant, so it adds no delay: the ideal output sample at time t is the band-limited signal at t.
/// Cut-off 0.4 × output rate; the kernel spans ±`span_periods` output periods. At the ends of the
/// recording the first/last internal sample is repeated (motions start and end at rest).
namespace armsim::sim {

class Decimator {
 public:
  /// input_rate_hz must be an integer multiple `factor` of output_rate_hz (checked by the caller).
  Decimator(double input_rate_hz, double output_rate_hz, double span_periods = 8.0);
  int factor() const { return factor_; }
  const std::vector<double>& taps() const { return taps_; }
  /// Number of output samples for `n_in` input samples: floor((n_in − 1)/factor) + 1.
  std::size_t OutputCount(std::size_t n_in) const;
  /// Filtered value at output index k (input index k·factor).
  Eigen::Vector3d At(const std::vector<Eigen::Vector3d>& x, std::size_t k) const;
  /// Filtered value at an arbitrary time t_s (input index t·rate, linear between input samples).
  Eigen::Vector3d AtTime(const std::vector<Eigen::Vector3d>& x, double t_s) const;
  /// Gain of the filter at frequency f_hz (for tests and docs).
  double GainAt(double f_hz) const;

 private:
  Eigen::Vector3d AtInput(const std::vector<Eigen::Vector3d>& x, long c) const;
  double input_rate_hz_;
  int factor_;
  int half_;  // taps span −half_ … +half_
  std::vector<double> taps_;
};

}  // namespace armsim::sim
