#include "render/world.h"

#include <gtest/gtest.h>

#include "sim/model/frames.h"

namespace armsim::render {
namespace {

constexpr double kExact = 1e-14;  // a sign flip and a swap: exact up to rounding

TEST(WorldTest, MjFromNedUndoesNedFromMj) {
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                   Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.2, 0.7)}) {
    EXPECT_LT((MjFromNed(sim::NedFromMj(v)) - v).norm(), kExact);
    EXPECT_LT((sim::NedFromMj(MjFromNed(v)) - v).norm(), kExact);
  }
}

TEST(WorldTest, NedAxesInMujoco) {
  // north = −x_mj (behind the person), east = +y_mj (left), down = −z_mj
  EXPECT_LT((MjFromNed(Eigen::Vector3d(1, 0, 0)) - Eigen::Vector3d(-1, 0, 0)).norm(), kExact);
  EXPECT_LT((MjFromNed(Eigen::Vector3d(0, 1, 0)) - Eigen::Vector3d(0, 1, 0)).norm(), kExact);
  EXPECT_LT((MjFromNed(Eigen::Vector3d(0, 0, 1)) - Eigen::Vector3d(0, 0, -1)).norm(), kExact);
}

TEST(WorldTest, QuaternionRoundTrip) {
  const Eigen::Quaterniond q_mj_b(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond back = MjFromNed(sim::NedFromMj(q_mj_b));
  EXPECT_LT(back.angularDistance(q_mj_b), 1e-12);
  // and it rotates vectors as the vector conversion says: R_mj_b v = MjFromNed(R_ned_b v)
  const Eigen::Quaterniond q_ned_b = sim::NedFromMj(q_mj_b);
  const Eigen::Vector3d v(0.1, -0.4, 0.25);
  EXPECT_LT((MjFromNed(q_ned_b) * v - MjFromNed(Eigen::Vector3d(q_ned_b * v))).norm(), 1e-12);
}

TEST(WorldTest, PointsAreRelativeToTheShoulder) {
  const Eigen::Vector3d shoulder(0, 0, 1.0);
  // 0.3 m straight down from the shoulder (NED z = +0.3)
  EXPECT_LT((MjPointFromNed(shoulder, {0, 0, 0.3}) - Eigen::Vector3d(0, 0, 0.7)).norm(), kExact);
}

}  // namespace
}  // namespace armsim::render
