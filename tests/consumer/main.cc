// Downstream use of an installed armsim::tracker: filter a level, motionless IMU and place the
// wrist of a stretched-out arm. Returns non-zero (and says why) if anything is off.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "tracker/arm_kinematics.h"
#include "tracker/euler_kf.h"

namespace tk = armsim::tracker;

int main() {
  tk::EulerKf filter;
  for (int i = 0; i < 10; ++i) {
    tk::ImuSample sample;
    sample.t_s = 0.01 * i;
    sample.gyr_radps = Eigen::Vector3d::Zero();
    sample.acc_mps2 = Eigen::Vector3d(0.0, 0.0, -9.80665);  // level, at rest (NED sensor frame)
    sample.mag_uT = Eigen::Vector3d(27.56, 0.0, 44.10);     // pointing north
    filter.Update(sample);
  }
  const Eigen::Quaterniond q = filter.q_world_sensor();
  const double tilt_rad = q.angularDistance(Eigen::Quaterniond::Identity());
  if (!filter.state().initialised || filter.state().samples != 10 || !(tilt_rad < 1e-6)) {
    std::printf("armsim_consumer: FAIL filter: initialised=%d samples=%llu angle=%g rad\n",
                filter.state().initialised ? 1 : 0,
                static_cast<unsigned long long>(filter.state().samples), tilt_rad);
    return 1;
  }

  const tk::ArmPose pose = tk::ForwardKinematics(Eigen::Quaterniond::Identity(),
                                                 Eigen::Quaterniond::Identity(), tk::ArmGeometry{});
  const Eigen::Vector3d expected(0.6, 0.0, 0.0);
  const double error_m = (pose.wrist_m - expected).norm();
  if (!(error_m <= 1e-9)) {
    std::printf("armsim_consumer: FAIL wrist at (%.12g, %.12g, %.12g), expected (0.6, 0, 0)\n",
                pose.wrist_m.x(), pose.wrist_m.y(), pose.wrist_m.z());
    return 1;
  }
  std::printf("armsim_consumer: OK (filter level within %.1e rad, wrist at (%.3f, %.3f, %.3f) m)\n",
              tilt_rad, pose.wrist_m.x(), pose.wrist_m.y(), pose.wrist_m.z());
  return 0;
}
