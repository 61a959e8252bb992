#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tracker/imu_sample.h"

/// The seam between the exact signals of the simulation and what a sensor reports.
/// Every error model (issue: sensor error models) is a SensorModel; each draws its randomness
/// only from the run-owned generator it is handed, so a run is reproducible from its seed.
namespace armsim::sim {

using Rng = std::mt19937_64;

/// A well-mixed seed for stream `stream` of a run seeded with `seed` (SplitMix64), so each sensor
/// (and each run of a sweep) gets an independent generator.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

/// Exact signals of one IMU site at the internal simulation rate, sensor frame, SI units.
struct IdealImuSignal {
  double rate_hz = 1000.0;
  std::vector<Eigen::Vector3d> gyr_radps;
  std::vector<Eigen::Vector3d> acc_mps2;
  std::vector<Eigen::Vector3d> mag_uT;
  std::size_t size() const { return acc_mps2.size(); }
};

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  virtual std::string name() const = 0;
  /// Turns the internal-rate ideal signal into the samples the part would output at
  /// `output_rate_hz` (sample k at t = k / output_rate_hz).
  virtual std::vector<tracker::ImuSample> Measure(const IdealImuSignal& ideal,
                                                  double output_rate_hz, Rng& rng) const = 0;
};

/// A perfect part: the anti-alias filter and decimation of sim/decimator.h, nothing else.
class IdealSensorModel final : public SensorModel {
 public:
  std::string name() const override { return "ideal"; }
  std::vector<tracker::ImuSample> Measure(const IdealImuSignal& ideal, double output_rate_hz,
                                          Rng& rng) const override;
};

/// The model named in a scenario (`imu.*.sensor_model`), or nullptr for an unknown name.
std::unique_ptr<SensorModel> MakeSensorModel(const std::string& name);
/// Names MakeSensorModel knows.
std::vector<std::string> SensorModelNames();

}  // namespace armsim::sim
