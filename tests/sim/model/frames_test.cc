#include "sim/model/frames.h"

#include <gtest/gtest.h>

#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

constexpr double kTol = 1e-15;  // exact sign flips

TEST(Frames, VectorsMapToNed) {
  // MuJoCo x forward (south), y left (east), z up → NED (north, east, down)
  EXPECT_TRUE(NedFromMj(Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(-1, 0, 0), kTol));
  EXPECT_TRUE(NedFromMj(Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(0, 1, 0), kTol));
  EXPECT_TRUE(NedFromMj(Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(0, 0, -1), kTol));
}

TEST(Frames, QuaternionAgreesWithVectorMap) {
  const Eigen::Quaterniond q = QuatNedFromMj();
  EXPECT_NEAR(q.norm(), 1.0, kTol);
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-0.3, 0.1, 0.9)})
    EXPECT_TRUE((q * v).isApprox(NedFromMj(v), 1e-14));
  // a body rotated in MuJoCo's world keeps its body axes: q_ned_b · e = R_ned_mj · (q_mj_b · e)
  const Eigen::Quaterniond q_mj_b(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()));
  const Eigen::Quaterniond q_ned_b = NedFromMj(q_mj_b);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    EXPECT_TRUE((q_ned_b * e).isApprox(NedFromMj(Eigen::Vector3d(q_mj_b * e)), 1e-14));
  }
}

}  // namespace
}  // namespace armsim::sim
