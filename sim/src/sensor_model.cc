#include "sim/sensor_model.h"

#include "sim/decimator.h"

namespace armsim::sim {

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<tracker::ImuSample> IdealSensorModel::Measure(const IdealImuSignal& ideal,
                                                          double output_rate_hz, Rng&) const {
  const Decimator dec(ideal.rate_hz, output_rate_hz);
  const std::size_t n = dec.OutputCount(ideal.size());
  std::vector<tracker::ImuSample> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].t_s = static_cast<double>(k) / output_rate_hz;
    out[k].gyr_radps = dec.At(ideal.gyr_radps, k);
    out[k].acc_mps2 = dec.At(ideal.acc_mps2, k);
    out[k].mag_uT = dec.At(ideal.mag_uT, k);
  }
  return out;
}

std::unique_ptr<SensorModel> MakeSensorModel(const std::string& name) {
  if (name == "ideal") return std::make_unique<IdealSensorModel>();
  return nullptr;
}

std::vector<std::string> SensorModelNames() { return {"ideal"}; }

}  // namespace armsim::sim
