#pragma once

#include <cstdint>

/// The random streams of one run. Each is DeriveSeed(run seed, stream) (sim/sensors/
/// sensor_model.h), a stream per purpose and per unit (+0 upper arm, +1 forearm), so that adding
/// an error term to one IMU, or a soft-tissue model, moves no other draw; a sweep derives each
/// run's seed from its own and the run's index the same way.
namespace armsim::sim::seed_stream {

constexpr std::uint64_t kSensorNoise = 0;       ///< + unit: the unit's noise, jitter and drops
constexpr std::uint64_t kUnitTolerances = 100;  ///< + unit: the unit's drawn tolerances
constexpr std::uint64_t kLaxity = 200;          ///< the elbow's wandering carrying hinge
constexpr std::uint64_t kCalibration = 300;     ///< the `calibration:` fit (its random solvers)
constexpr std::uint64_t kMountingAxis = 400;    ///< + unit: imu.*.mounting_random_deg's axis
/// + unit: the soft tissue's random motion, and the noise of the unit's bench calibration
constexpr std::uint64_t kSoftTissue = 500;

}  // namespace armsim::sim::seed_stream
