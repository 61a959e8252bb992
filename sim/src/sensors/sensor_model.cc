#include "sim/sensors/sensor_model.h"

#include <algorithm>
#include <stdexcept>

#include "sim/sensors/decimator.h"

namespace armsim::sim {

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<tracker::ImuSample> SensorModel::Measure(const IdealImuSignal& ideal,
                                                     double output_rate_hz, Rng& rng) const {
  std::vector<tracker::ImuSample> out;
  const std::unique_ptr<MeasureStream> s =
      Start(ideal.rate_hz, ideal.size(), output_rate_hz, rng, out);
  for (std::size_t i = 0; i < ideal.size(); ++i)
    s->Push({ideal.gyr_radps[i], ideal.acc_mps2[i], ideal.mag_uT[i]});
  s->Finish();
  return out;
}

namespace {

/// The ideal part: output sample k is the filter centred on input sample k·factor, emitted once
/// the input reaches k·factor + half (or the record's end).
class IdealStream final : public MeasureStream {
 public:
  IdealStream(double input_rate_hz, std::size_t n, double output_rate_hz,
              std::vector<tracker::ImuSample>& out)
      : dec_(input_rate_hz, output_rate_hz),
        n_(n),
        n_out_(dec_.OutputCount(n)),
        output_rate_hz_(output_rate_hz),
        out_(out),
        gyr_(n),
        acc_(n),
        mag_(n) {
    out_.reserve(out_.size() + n_out_);
  }
  void Push(const IdealImuPoint& x) override {
    if (gyr_.received() == n_) throw std::logic_error("sensor stream: more samples than declared");
    gyr_.Push(x.gyr_radps), acc_.Push(x.acc_mps2), mag_.Push(x.mag_uT);
    Drain();
  }
  void Finish() override {
    if (gyr_.received() != n_) throw std::logic_error("sensor stream: fewer samples than declared");
    Drain();
  }

 private:
  void Drain() {
    const auto half = static_cast<std::size_t>(dec_.half_width()),
               factor = static_cast<std::size_t>(dec_.factor());
    for (; k_ < n_out_; ++k_) {
      const std::size_t c = k_ * factor;
      if (std::min(c + half, n_ - 1) >= gyr_.received()) return;
      tracker::ImuSample s;
      s.t_s = static_cast<double>(k_) / output_rate_hz_;
      s.gyr_radps = dec_.At(gyr_.view(), k_);
      s.acc_mps2 = dec_.At(acc_.view(), k_);
      s.mag_uT = dec_.At(mag_.view(), k_);
      out_.push_back(s);
      const std::size_t keep = (k_ + 1) * factor > half ? (k_ + 1) * factor - half : 0;
      for (SlidingSeries* x : {&gyr_, &acc_, &mag_}) x->DropBefore(keep);
    }
  }
  Decimator dec_;
  std::size_t n_, n_out_, k_ = 0;
  double output_rate_hz_;
  std::vector<tracker::ImuSample>& out_;
  SlidingSeries gyr_, acc_, mag_;
};

}  // namespace

std::unique_ptr<MeasureStream> IdealSensorModel::Start(double input_rate_hz, std::size_t n,
                                                       double output_rate_hz, Rng&,
                                                       std::vector<tracker::ImuSample>& out) const {
  return std::make_unique<IdealStream>(input_rate_hz, n, output_rate_hz, out);
}

}  // namespace armsim::sim
