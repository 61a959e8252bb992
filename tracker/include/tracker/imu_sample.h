#pragma once

#include <Eigen/Core>

namespace armsim::tracker {

/// One timestamped sample of a 9-axis IMU, in the sensor frame, SI units inside.
/// This is everything the tracker ever sees of a sensor: the same type carries simulated signals
/// and real recordings.
struct ImuSample {
  double t_s = 0.0;                                     ///< sample time, s
  Eigen::Vector3d gyr_radps = Eigen::Vector3d::Zero();  ///< angular rate, rad/s, sensor frame
  Eigen::Vector3d acc_mps2 = Eigen::Vector3d::Zero();   ///< specific force, m/s² (+g up at rest)
  Eigen::Vector3d mag_uT = Eigen::Vector3d::Zero();     ///< magnetic field, µT, sensor frame
};

}  // namespace armsim::tracker
