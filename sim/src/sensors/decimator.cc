#include "sim/sensors/decimator.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "tracker/rotation.h"

namespace armsim::sim {
namespace {
using tracker::kPi;
}

Decimator::Decimator(double input_rate_hz, double output_rate_hz, double span_periods)
    : input_rate_hz_(input_rate_hz) {
  const double ratio = input_rate_hz / output_rate_hz;
  factor_ = static_cast<int>(std::lround(ratio));
  if (factor_ < 1 || std::abs(ratio - factor_) > 1e-9 * ratio)
    throw std::invalid_argument("internal rate must be an integer multiple of the output rate");
  half_ = (factor_ == 1) ? 0 : static_cast<int>(std::ceil(span_periods * factor_));
  taps_.resize(2 * half_ + 1);
  const double fc = 0.4 * output_rate_hz / input_rate_hz;  // cycles per input sample
  double sum = 0.0;
  for (int i = -half_; i <= half_; ++i) {
    const double sinc = (i == 0) ? 2.0 * fc : std::sin(2.0 * kPi * fc * i) / (kPi * i);
    const double x = (half_ == 0) ? 0.0 : static_cast<double>(i + half_) / (2.0 * half_);
    const double w = 0.42 - 0.5 * std::cos(2.0 * kPi * x) + 0.08 * std::cos(4.0 * kPi * x);
    taps_[i + half_] = (half_ == 0) ? 1.0 : sinc * w;
    sum += taps_[i + half_];
  }
  for (double& t : taps_) t /= sum;
}

std::size_t Decimator::OutputCount(std::size_t n_in) const {
  return n_in == 0 ? 0 : (n_in - 1) / static_cast<std::size_t>(factor_) + 1;
}

void SlidingSeries::DropBefore(std::size_t i) {
  if (i <= first_) return;
  const std::size_t dead = std::min(i, received()) - first_;
  // erase in large blocks only: amortised O(1) a sample, the buffer at most twice what is read
  if (dead < 4096 || 2 * dead < held_.size()) return;
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(dead));
  first_ += dead;
}

Eigen::Vector3d Decimator::At(const SeriesView& x, std::size_t k) const {
  return AtInput(x, static_cast<long>(k) * factor_);
}

Eigen::Vector3d Decimator::AtTime(const SeriesView& x, double t_s) const {
  const double u = t_s * input_rate_hz_;
  const double f = std::floor(u);
  const long c = static_cast<long>(f);
  const double w = u - f;
  if (w < 1e-12) return AtInput(x, c);
  return (1.0 - w) * AtInput(x, c) + w * AtInput(x, c + 1);
}

Eigen::Vector3d Decimator::AtInput(const SeriesView& x, long c) const {
  const long n = static_cast<long>(x.total), first = static_cast<long>(x.first);
  // the window must hold every index the kernel reads (clamped to the record)
  if (std::max(c - half_, 0L) < first ||
      std::min(c + half_, n - 1) >= first + static_cast<long>(x.count))
    throw std::logic_error("decimator: read outside the held window of the signal");
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  if (c - half_ >= 0 && c + half_ < n) {  // interior: no clamping in the hot loop
    const Eigen::Vector3d* p = x.data + (c - half_ - first);
    for (int i = 0; i <= 2 * half_; ++i) acc += taps_[i] * p[i];
    return acc;
  }
  for (int i = -half_; i <= half_; ++i) {
    const long j = std::min(std::max(c + i, 0L), n - 1);
    acc += taps_[i + half_] * x.data[j - first];
  }
  return acc;
}

double Decimator::GainAt(double f_hz) const {
  std::complex<double> h = 0.0;
  for (int i = -half_; i <= half_; ++i)
    h += taps_[i + half_] * std::polar(1.0, -2.0 * kPi * f_hz * i / input_rate_hz_);
  return std::abs(h);
}

}  // namespace armsim::sim
