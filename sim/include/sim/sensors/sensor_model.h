#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tracker/imu_sample.h"

/// The seam between the exact signals of the simulation and what a sensor reports.
/// Every error model (docs/sensor-models.md) is a SensorModel; each draws its randomness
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

/// One internal-rate sample of an IMU site's exact signals (sensor frame, SI units).
struct IdealImuPoint {
  Eigen::Vector3d gyr_radps, acc_mps2, mag_uT;
};

/// A part measuring while the playback runs, so that a run never holds its internal-rate
/// signals (an hour at 1 kHz would be 0.5 GB): Push the internal-rate samples in order; each
/// output sample is appended to the vector given at SensorModel::Start as soon as the samples it
/// depends on have arrived, and the samples no longer needed are dropped.
class MeasureStream {
 public:
  virtual ~MeasureStream() = default;
  virtual void Push(const IdealImuPoint& x) = 0;
  /// After the last of the `input_count` samples: appends the rest. Throws std::logic_error when
  /// fewer or more samples were pushed than were declared.
  virtual void Finish() = 0;
};

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  virtual std::string name() const = 0;
  /// Starts measuring a signal of `input_count` samples at `input_rate_hz`, sampled at
  /// `output_rate_hz` (sample k at t = k / output_rate_hz), appending to `out`. `rng` and `out`
  /// must outlive the stream. Pushing the samples of a whole signal gives exactly Measure's
  /// samples, and leaves `rng` in the same state.
  virtual std::unique_ptr<MeasureStream> Start(double input_rate_hz, std::size_t input_count,
                                               double output_rate_hz, Rng& rng,
                                               std::vector<tracker::ImuSample>& out) const = 0;
  /// Turns the internal-rate ideal signal into the samples the part would output at
  /// `output_rate_hz`: Start, every sample pushed, Finish.
  std::vector<tracker::ImuSample> Measure(const IdealImuSignal& ideal, double output_rate_hz,
                                          Rng& rng) const;
};

/// A perfect part: the anti-alias filter and decimation of sim/sensors/decimator.h, nothing else.
class IdealSensorModel final : public SensorModel {
 public:
  std::string name() const override { return "ideal"; }
  std::unique_ptr<MeasureStream> Start(double input_rate_hz, std::size_t input_count,
                                       double output_rate_hz, Rng& rng,
                                       std::vector<tracker::ImuSample>& out) const override;
};

}  // namespace armsim::sim
