#include "sim/model/arm_ik.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace armsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kIkTol_m = 1e-9;  // the solver's own convergence bound

struct Fk {
  Eigen::Vector3d wrist, elbow;
};
Fk Forward(const mjModel* m, const Eigen::VectorXd& q) {
  DataPtr d = MakeData(m);
  const ArmModel arm(m);
  for (int j = 0; j < kArmDof; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
  mj_kinematics(m, d.get());
  Fk f;
  for (int k = 0; k < 3; ++k) {
    const double s = d->site_xpos[3 * arm.site_shoulder + k];
    f.wrist[k] = d->site_xpos[3 * arm.site_wrist + k] - s;
    f.elbow[k] = d->xpos[3 * arm.body_fore + k] - s;
  }
  return f;
}

TEST(ArmIk, ReachesTargetsAndFollowsTheSwivelRule) {
  ModelPtr m = testing::ArmModelForTest();
  ArmIk ik(m.get());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kArmDof);
  q[kShoulderFlexion] = 0.8;
  q[kElbowFlexion] = 1.5;
  const Eigen::Vector3d target(0.35, -0.05, -0.25);
  double lowest = 1e9;
  for (double swivel_deg : {0.0, 20.0, 40.0}) {
    const IkTarget t{target, swivel_deg * kPi / 180.0, 0.0, 0.1};
    ASSERT_FALSE(ik.Solve(t, q).has_value());
    const Fk f = Forward(m.get(), q);
    EXPECT_LT((f.wrist - target).norm(), kIkTol_m);
    EXPECT_NEAR(q[kForearmPronation], 0.1, 1e-15);  // fixed, not solved
    if (swivel_deg == 0.0) {
      lowest = f.elbow.z();
    } else {
      EXPECT_GT(f.elbow.z(), lowest);  // swivel 0 is the lowest elbow
    }
    if (swivel_deg > 0.0) {
      EXPECT_LT(f.elbow.y(), 0.0);  // outward: the right arm's lateral side
    }
  }
}

TEST(ArmIk, SaysWhyATargetIsUnreachable) {
  ModelPtr m = testing::ArmModelForTest();
  ArmIk ik(m.get());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kArmDof);
  const auto err = ik.Solve({Eigen::Vector3d(0.7, 0.0, 0.0), 0.0, 0.0, 0.0}, q);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->find("out of reach"), std::string::npos) << *err;
}

}  // namespace
}  // namespace armsim::sim
