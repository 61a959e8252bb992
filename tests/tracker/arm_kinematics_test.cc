#include "tracker/arm_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

constexpr double kPositionTol_m = 1e-12;  // closed form, 0.3 m lengths
constexpr double kAngleTol_rad = 1e-10;   // Euler split through a quaternion product

Eigen::Quaterniond AxisAngle(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

::testing::AssertionResult VectorNear(const Eigen::Vector3d& actual,
                                      const Eigen::Vector3d& expected, double tol) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(actual[i] - expected[i]) <= tol)) {
      return ::testing::AssertionFailure() << "component " << i << ": (" << actual.transpose()
                                           << ") vs (" << expected.transpose() << "), tol " << tol;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(ForwardKinematicsTest, StretchedArmPointsAlongX) {
  const ArmPose pose = ForwardKinematics(Eigen::Quaterniond::Identity(),
                                         Eigen::Quaterniond::Identity(), ArmGeometry{});
  EXPECT_TRUE(VectorNear(pose.elbow_m, Eigen::Vector3d(0.3, 0.0, 0.0), kPositionTol_m));
  EXPECT_TRUE(VectorNear(pose.wrist_m, Eigen::Vector3d(0.6, 0.0, 0.0), kPositionTol_m));
}

TEST(ForwardKinematicsTest, HandPickedOrientations) {
  const ArmGeometry geometry;
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  // forearm turned by Rot(−Z, 90°): its x axis points along −Y
  const Eigen::Quaterniond fore_minus_y = AxisAngle(0.5 * kPi, -Eigen::Vector3d::UnitZ());
  ArmPose pose = ForwardKinematics(identity, fore_minus_y, geometry);
  EXPECT_TRUE(VectorNear(pose.elbow_m, Eigen::Vector3d(0.3, 0.0, 0.0), kPositionTol_m));
  EXPECT_TRUE(VectorNear(pose.wrist_m, Eigen::Vector3d(0.3, -0.3, 0.0), kPositionTol_m));

  // upper arm pitched +90° about y: x goes to −z, which is up in NED
  const Eigen::Quaterniond up = AxisAngle(0.5 * kPi, Eigen::Vector3d::UnitY());
  pose = ForwardKinematics(up, up, geometry);
  EXPECT_TRUE(VectorNear(pose.elbow_m, Eigen::Vector3d(0.0, 0.0, -0.3), kPositionTol_m));
  EXPECT_TRUE(VectorNear(pose.wrist_m, Eigen::Vector3d(0.0, 0.0, -0.6), kPositionTol_m));

  // arm hanging down (pitch −90°), forearm bent forward to yaw 180° (south, −X)
  const Eigen::Quaterniond down = AxisAngle(-0.5 * kPi, Eigen::Vector3d::UnitY());
  const Eigen::Quaterniond south = AxisAngle(kPi, Eigen::Vector3d::UnitZ());
  ArmGeometry unequal;
  unequal.upper_length_m = 0.32;
  unequal.fore_length_m = 0.27;
  pose = ForwardKinematics(down, south, unequal);
  EXPECT_TRUE(VectorNear(pose.elbow_m, Eigen::Vector3d(0.0, 0.0, 0.32), kPositionTol_m));
  EXPECT_TRUE(VectorNear(pose.wrist_m, Eigen::Vector3d(-0.27, 0.0, 0.32), kPositionTol_m));

  // q and −q give the same joints; so does an unnormalised quaternion
  const Eigen::Quaterniond q = QuatFromEuler({0.3, -0.4, 1.2});
  const Eigen::Quaterniond minus_2q(Eigen::Vector4d(-2.0 * q.coeffs()));
  const ArmPose a = ForwardKinematics(q, q, geometry);
  const ArmPose b = ForwardKinematics(minus_2q, minus_2q, geometry);
  EXPECT_TRUE(VectorNear(a.wrist_m, b.wrist_m, kPositionTol_m));
  EXPECT_NEAR(a.elbow_m.norm(), 0.3, kPositionTol_m);
  EXPECT_NEAR((a.wrist_m - a.elbow_m).norm(), 0.3, kPositionTol_m);
}

TEST(ElbowAnglesTest, SignConventions) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  constexpr double kSmall_rad = 0.2;
  // flexion > 0 bends the forearm toward −Y_upper
  ElbowAngles flex;
  flex.flexion_rad = kSmall_rad;
  const Eigen::Vector3d x_fore_flexed = QuatUpperFore(flex) * Eigen::Vector3d::UnitX();
  EXPECT_LT(x_fore_flexed.y(), 0.0);
  EXPECT_NEAR(x_fore_flexed.z(), 0.0, kAngleTol_rad);
  // …and the forearm x axis stays in the upper arm's x-y plane: eq. (16) holds with carrying = 0
  EXPECT_NEAR(x_fore_flexed.dot(Eigen::Vector3d::UnitZ()), 0.0, kAngleTol_rad);

  // the 90° case of the FK test: Rot(−Z, 90°) is flexion 90°
  const ElbowAngles ninety =
      ElbowAnglesFrom(identity, AxisAngle(0.5 * kPi, -Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(ninety.flexion_rad, 0.5 * kPi, kAngleTol_rad);
  EXPECT_NEAR(ninety.carrying_rad, 0.0, kAngleTol_rad);
  EXPECT_NEAR(ninety.pronation_rad, 0.0, kAngleTol_rad);

  // pronation > 0 turns the palm normal (+Y, down) toward +Z_upper (medial for a right arm)
  ElbowAngles pron;
  pron.pronation_rad = kSmall_rad;
  const Eigen::Vector3d palm = QuatUpperFore(pron) * Eigen::Vector3d::UnitY();
  EXPECT_GT(palm.z(), 0.0);
  EXPECT_NEAR(palm.x(), 0.0, kAngleTol_rad);
  // pronation leaves the forearm axis where it was
  EXPECT_TRUE(VectorNear(QuatUpperFore(pron) * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(),
                         kAngleTol_rad));

  // carrying > 0 (Rot(Y, +)) tips the forearm x axis toward −Z_upper, out of the x-y plane
  ElbowAngles carry;
  carry.carrying_rad = kSmall_rad;
  const Eigen::Vector3d x_fore_carried = QuatUpperFore(carry) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_fore_carried.z(), -std::sin(kSmall_rad), kAngleTol_rad);
  EXPECT_NEAR(x_fore_carried.dot(Eigen::Vector3d::UnitZ()), -std::sin(kSmall_rad), kAngleTol_rad);
}

TEST(ElbowAnglesTest, ChainOrderIsFlexionCarryingPronation) {
  ElbowAngles angles;
  angles.flexion_rad = 1.1;
  angles.carrying_rad = 0.15;
  angles.pronation_rad = -0.7;
  const Eigen::Quaterniond chain = AxisAngle(angles.flexion_rad, -Eigen::Vector3d::UnitZ()) *
                                   AxisAngle(angles.carrying_rad, Eigen::Vector3d::UnitY()) *
                                   AxisAngle(angles.pronation_rad, Eigen::Vector3d::UnitX());
  EXPECT_LE(QuatUpperFore(angles).angularDistance(chain), kAngleTol_rad);
}

TEST(ElbowAnglesTest, RoundTripOverGrid) {
  std::mt19937 rng(2015);
  std::uniform_real_distribution<double> uniform(-kPi, kPi);
  int cases = 0;
  for (int i_flex = -5; i_flex <= 5; ++i_flex) {
    for (int i_carry = -4; i_carry <= 4; ++i_carry) {
      for (int i_pron = -5; i_pron <= 5; ++i_pron) {
        ElbowAngles truth;
        truth.flexion_rad = i_flex * 30.0 * kRadPerDeg;
        truth.carrying_rad = i_carry * 20.0 * kRadPerDeg;  // ±80°, short of the singular ±90°
        truth.pronation_rad = i_pron * 30.0 * kRadPerDeg;
        // any upper-arm orientation: the split is relative
        const Eigen::Quaterniond q_world_upper =
            QuatFromEuler({uniform(rng), 0.45 * uniform(rng), uniform(rng)});
        const Eigen::Quaterniond q_world_fore = q_world_upper * QuatUpperFore(truth);
        const ElbowAngles back = ElbowAnglesFrom(q_world_upper, q_world_fore);
        EXPECT_NEAR(WrapAngle(back.flexion_rad - truth.flexion_rad), 0.0, kAngleTol_rad);
        EXPECT_NEAR(back.carrying_rad, truth.carrying_rad, kAngleTol_rad);
        EXPECT_NEAR(WrapAngle(back.pronation_rad - truth.pronation_rad), 0.0, kAngleTol_rad);
        EXPECT_LE(QuatUpperFore(back).angularDistance(QuatUpperFore(truth)), kAngleTol_rad);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 11 * 9 * 11);
}

TEST(ArmGeometryTest, ValidateNamesTheField) {
  EXPECT_NO_THROW(ArmGeometry{}.Validate());
  for (const double bad : {0.0, -0.3, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    ArmGeometry upper_bad;
    upper_bad.upper_length_m = bad;
    ArmGeometry fore_bad;
    fore_bad.fore_length_m = bad;
    try {
      upper_bad.Validate();
      ADD_FAILURE() << "upper_length_m = " << bad << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("upper_length_m"), std::string::npos);
    }
    try {
      fore_bad.Validate();
      ADD_FAILURE() << "fore_length_m = " << bad << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("fore_length_m"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace armsim::tracker
