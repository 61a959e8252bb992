#include "sim/motion/motion_builder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace armsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGeomTol_m = 1e-12;  // closed-form geometry

TEST(SquarePath, LengthAndCorners) {
  WristPathMotionSpec s;
  s.side_m = 0.25;
  s.corner_radius_m = 0.02;
  s.center_m = Eigen::Vector3d(0.3, 0.0, -0.2);
  EXPECT_NEAR(SquarePathLength(s), 4 * (0.25 - 0.04) + 2 * kPi * 0.02, kGeomTol_m);
  // start: middle of the near side (−x), then along −y (counter-clockwise seen from above)
  EXPECT_TRUE(
      SquarePathPoint(s, 0.0).isApprox(Eigen::Vector3d(0.3 - 0.125, 0.0, -0.2), kGeomTol_m));
  EXPECT_NEAR(SquarePathPoint(s, 0.05).y(), -0.05, kGeomTol_m);
  // the loop closes, and one lap later it is the same point
  const double len = SquarePathLength(s);
  EXPECT_TRUE(SquarePathPoint(s, len).isApprox(SquarePathPoint(s, 0.0), 1e-12));
  EXPECT_TRUE(SquarePathPoint(s, 0.3 + len).isApprox(SquarePathPoint(s, 0.3), 1e-12));
  // every point lies on the square's outline (within the rounded corners)
  for (double d = 0.0; d < len; d += 0.001) {
    const Eigen::Vector3d p = SquarePathPoint(s, d) - s.center_m;
    EXPECT_NEAR(std::max(std::abs(p.x()), std::abs(p.y())), 0.125,
                0.02 * (1 - std::sqrt(0.5)) + 1e-9);
    EXPECT_NEAR(p.z(), 0.0, kGeomTol_m);
  }
  // consecutive points are as far apart as the arc length between them: constant speed
  for (double d = 0.0; d < len; d += 0.01)
    EXPECT_NEAR((SquarePathPoint(s, d + 1e-4) - SquarePathPoint(s, d)).norm(), 1e-4, 1e-9) << d;
  s.clockwise = true;
  EXPECT_NEAR(SquarePathPoint(s, 0.05).y(), 0.05, kGeomTol_m);
}

TEST(SquarePath, SpeedProfile) {
  WristPathMotionSpec s;
  s.lap_time_s = 10.0;
  s.laps = 2;
  s.ramp_s = 1.0;
  const double len = SquarePathLength(s), v = len / 10.0;
  EXPECT_DOUBLE_EQ(SquarePathDistance(s, 0.0), 0.0);
  EXPECT_NEAR(SquarePathDistance(s, 1.0), 0.5 * v, 1e-12);  // half the ramp time's distance
  EXPECT_NEAR(SquarePathDistance(s, 21.0), 2.0 * len, 1e-12);
  // constant speed between the ramps: exactly one lap per lap_time_s
  EXPECT_NEAR(SquarePathDistance(s, 13.0) - SquarePathDistance(s, 3.0), len, 1e-12);
}

TEST(BuildMotion, WristPathFollowsTheSquare) {
  ModelPtr m = testing::ArmModelForTest();
  WristPathMotionSpec s;  // the paper's square with defaults
  const auto motion = BuildMotion(m.get(), s);
  EXPECT_NEAR(motion->duration_s(),
              s.hold_start_s + s.laps * s.lap_time_s + s.ramp_s + s.hold_end_s, 1e-9);
  DataPtr d = MakeData(m.get());
  const ArmModel arm(m.get());
  double q[kArmDof], qd[kArmDof], qdd[kArmDof];
  double worst = 0.0;
  for (double t = s.hold_start_s; t < s.hold_start_s + 21.0; t += 0.0137) {
    motion->Evaluate(t, q, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
    mj_kinematics(m.get(), d.get());
    Eigen::Vector3d w;
    for (int k = 0; k < 3; ++k)
      w[k] = d->site_xpos[3 * arm.site_wrist + k] - d->site_xpos[3 * arm.site_shoulder + k];
    const Eigen::Vector3d target = SquarePathPoint(s, SquarePathDistance(s, t - s.hold_start_s));
    worst = std::max(worst, (w - target).norm());
  }
  // the spline through 100 Hz IK knots stays on the path to well under a millimetre
  EXPECT_LT(worst, 1e-4);
}

TEST(BuildMotion, UnreachablePathIsAnError) {
  ModelPtr m = testing::ArmModelForTest();
  WristPathMotionSpec s;
  s.center_m = Eigen::Vector3d(0.6, 0.0, -0.25);
  try {
    BuildMotion(m.get(), s);
    FAIL() << "expected MotionError";
  } catch (const MotionError& e) {
    EXPECT_NE(std::string(e.what()).find("out of reach"), std::string::npos) << e.what();
  }
}

TEST(BuildMotion, KeyframeOutOfRangeIsAnError) {
  ModelPtr m = testing::ArmModelForTest();
  KeyframesMotionSpec s;
  s.keyframes.push_back({{{"elbow_flexion", 170.0}}, 1.0, 1.0});
  try {
    BuildMotion(m.get(), s);
    FAIL() << "expected MotionError";
  } catch (const MotionError& e) {
    EXPECT_NE(std::string(e.what()).find("elbow_flexion"), std::string::npos) << e.what();
  }
}

TEST(BuildMotion, ElbowCyclesReachTheirBounds) {
  ModelPtr m = testing::ArmModelForTest();
  ElbowCyclesMotionSpec s;
  s.count = 2;
  s.period_s = 4.0;
  const auto motion = BuildMotion(m.get(), s);
  EXPECT_DOUBLE_EQ(motion->duration_s(), 1.0 + 8.0 + 1.0);
  double q[kArmDof], qd[kArmDof], qdd[kArmDof];
  motion->Evaluate(1.0 + 2.0, q, qd, qdd);  // top of the first cycle
  EXPECT_NEAR(q[kElbowFlexion], 90.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(q[kShoulderFlexion], 30.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(qd[kShoulderFlexion], 0.0);
}

// a joint-angle file: the built motion holds, plays, holds, returns and plays again, its length
// as MotionDurationS says; the file's joint follows its samples exactly in the constant-speed
// part; a joint without a column holds its posture; samples just past a range are clamped and
// counted, and one far past it is refused naming the file's line and column
class JointAnglesBuild : public testing::ScratchTest {};

TEST_F(JointAnglesBuild, PlaysTheFileClampsAndRefuses) {
  ModelPtr m = testing::ArmModelForTest();
  std::string text = "t_s,elbow_flexion\n";
  for (int i = 0; i <= 200; ++i)  // 2 s at 100 Hz, 10°…130° and a dip to −2° (range 0…145°)
    text += std::to_string(0.01 * i) + "," +
            std::to_string(i == 100 ? -2.0 : 70.0 - 60.0 * std::cos(0.0314 * i)) + "\n";
  JointAnglesMotionSpec s;
  s.track = std::make_shared<const JointAngleTrack>(ReadJointAngleCsv(Write("e.csv", text)));
  s.posture_deg = {{"shoulder_flexion", 30.0}};
  s.repeat = 2, s.rest_s = 0.5, s.ramp_s = 0.4, s.return_s = 1.0;
  const auto motion = BuildMotion(m.get(), s);
  const double play = 2.0 + s.ramp_s;
  EXPECT_NEAR(motion->duration_s(), 0.5 + 2 * (play + 0.5) + (1.0 + 0.5), 1e-12);
  EXPECT_NEAR(motion->duration_s(), MotionDurationS(s, {}), 1e-12);
  double q[kArmDof], qd[kArmDof], qdd[kArmDof];
  for (int i = 30; i <= 170; i += 7) {  // first play: from 0.5 s; sample i at 0.5 + 0.2 + 0.01·i
    motion->Evaluate(0.5 + 0.5 * s.ramp_s + 0.01 * i, q, qd, qdd);
    const double want = i == 100 ? 0.0 : s.track->deg[i][kElbowFlexion];  // as written
    EXPECT_NEAR(q[kElbowFlexion] * 180.0 / kPi, want, 1e-9) << "sample " << i;
    EXPECT_NEAR(q[kShoulderFlexion] * 180.0 / kPi, 30.0, 1e-12);
  }
  // the second play starts where the first did, after the return
  const double second = 0.5 + play + 0.5 + 1.0 + 0.5;
  double q1[kArmDof];
  motion->Evaluate(0.0, q, qd, qdd);
  motion->Evaluate(second, q1, qd, qdd);
  EXPECT_NEAR(q1[kElbowFlexion], q[kElbowFlexion], 1e-12);
  const auto clamps = JointAngleClamps(m.get(), s);
  EXPECT_EQ(clamps[kElbowFlexion].samples, 1u);
  EXPECT_NEAR(clamps[kElbowFlexion].max_deg, 2.0, 1e-9);
  s.clamp_tolerance_deg = 1.0;
  try {
    BuildMotion(m.get(), s);
    ADD_FAILURE() << "a sample 2° past the range with a 1° tolerance was accepted";
  } catch (const MotionError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir_ / "e.csv").string() +
                  ":102: column 'elbow_flexion': -2° is beyond the joint's range 0.0…145.0° by "
                  "more than clamp_tolerance_deg (1°)");
  }
}

// a sequence: each part as built alone, shifted in time, with a rest and a minimum-jerk move
// between parts; continuous in position and at rest at every join; its length as
// MotionDurationS says
TEST_F(JointAnglesBuild, SequenceChainsPartsWithRestsAndMoves) {
  ModelPtr m = testing::ArmModelForTest();
  KeyframesMotionSpec a;
  a.keyframes = {{{{"shoulder_flexion", 40.0}}, 1.0, 0.5}, {{{"elbow_flexion", 60.0}}, 1.0, 0.5}};
  ElbowCyclesMotionSpec b;
  b.count = 1;
  SequenceMotionSpec seq;
  seq.parts = {a, b};
  seq.kinds = {"keyframes", "elbow_cycles"};
  seq.rest_s = 0.7, seq.move_s = 1.2;
  const auto motion = BuildMotion(m.get(), seq);
  const auto pa = BuildMotion(m.get(), a), pb = BuildMotion(m.get(), b);
  const double join = pa->duration_s() + 0.7 + 1.2;
  EXPECT_NEAR(motion->duration_s(), join + pb->duration_s(), 1e-12);
  EXPECT_NEAR(motion->duration_s(), MotionDurationS(seq, {}), 1e-12);
  double q[kArmDof], qd[kArmDof], qdd[kArmDof], r[kArmDof];
  for (double t : {0.3, 1.2, 1.9}) {  // the first part as it is (2 s long)
    motion->Evaluate(t, q, qd, qdd);
    pa->Evaluate(t, r, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) EXPECT_NEAR(q[j], r[j], 1e-12);
  }
  for (double t : {0.0, 1.1, 3.9}) {  // the second, shifted
    motion->Evaluate(join + t, q, qd, qdd);
    pb->Evaluate(t, r, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) EXPECT_NEAR(q[j], r[j], 1e-12);
  }
  for (double t : {pa->duration_s(), pa->duration_s() + 0.7, join}) {  // at rest at each join
    motion->Evaluate(t, q, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) EXPECT_NEAR(qd[j], 0.0, 1e-9) << "t " << t;
  }
}

}  // namespace
}  // namespace armsim::sim
