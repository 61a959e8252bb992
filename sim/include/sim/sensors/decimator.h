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

/// A read-only window onto a series of `total` samples of which indices [first, first + count)
/// are held at `data` (a whole vector: first = 0, count = total). The filter clamps to the
/// record's ends, [0, total − 1], not to the window; reading outside the window throws.
struct SeriesView {
  const Eigen::Vector3d* data = nullptr;
  std::size_t first = 0, count = 0, total = 0;
  static SeriesView Of(const std::vector<Eigen::Vector3d>& x) {
    return {x.data(), 0, x.size(), x.size()};
  }
};

/// The tail of a series that arrives one sample at a time (streaming playback): the samples a
/// consumer may still read, the older ones dropped. Memory stays bounded by how far back the
/// consumer reads, not by the length of the record.
class SlidingSeries {
 public:
  explicit SlidingSeries(std::size_t total) : total_(total) {}
  void Push(const Eigen::Vector3d& v) { held_.push_back(v); }
  /// samples received so far (the next Push is index received())
  std::size_t received() const { return first_ + held_.size(); }
  /// the consumer reads no index below `i` again
  void DropBefore(std::size_t i);
  SeriesView view() const { return {held_.data(), first_, held_.size(), total_}; }

 private:
  std::size_t total_, first_ = 0;
  std::vector<Eigen::Vector3d> held_;
};

class Decimator {
 public:
  /// input_rate_hz must be an integer multiple `factor` of output_rate_hz (checked by the caller).
  Decimator(double input_rate_hz, double output_rate_hz, double span_periods = 8.0);
  int factor() const { return factor_; }
  const std::vector<double>& taps() const { return taps_; }
  /// Number of output samples for `n_in` input samples: floor((n_in − 1)/factor) + 1.
  std::size_t OutputCount(std::size_t n_in) const;
  /// Filtered value at output index k (input index k·factor).
  Eigen::Vector3d At(const std::vector<Eigen::Vector3d>& x, std::size_t k) const {
    return At(SeriesView::Of(x), k);
  }
  Eigen::Vector3d At(const SeriesView& x, std::size_t k) const;
  /// Filtered value at an arbitrary time t_s (input index t·rate, linear between input samples).
  Eigen::Vector3d AtTime(const std::vector<Eigen::Vector3d>& x, double t_s) const {
    return AtTime(SeriesView::Of(x), t_s);
  }
  Eigen::Vector3d AtTime(const SeriesView& x, double t_s) const;
  /// Input samples the kernel reaches on either side of its centre.
  int half_width() const { return half_; }
  /// Gain of the filter at frequency f_hz (for tests and docs).
  double GainAt(double f_hz) const;

 private:
  Eigen::Vector3d AtInput(const SeriesView& x, long c) const;
  double input_rate_hz_;
  int factor_;
  int half_;  // taps span −half_ … +half_
  std::vector<double> taps_;
};

}  // namespace armsim::sim
