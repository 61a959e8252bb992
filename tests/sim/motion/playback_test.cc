#include "sim/motion/playback.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/model/arm_model.h"
#include "sim/model/frames.h"
#include "sim/motion/motion.h"
#include "test_util.h"
#include "tracker/rotation.h"

namespace armsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;
// mj_inverse reproduces analytic kinematics to rounding (~1e-14 m/s² with qpos, qvel, qacc set
// before it)
constexpr double kSignalTol = 1e-9;
constexpr double kRad = kPi / 180.0;

Eigen::VectorXd Pose(double shoulder_flexion_deg, double elbow_deg) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kArmDof);
  q[kShoulderFlexion] = shoulder_flexion_deg * kRad;
  q[kElbowFlexion] = elbow_deg * kRad;
  return q;
}

// Upper arm held forward (the paper's reference pose); the elbow flexes 10° → 100° in 2 s by a
// minimum-jerk move. The forearm IMU then moves on a circle about the fixed flexion axis, and its
// specific force, rate and field have closed forms.
TEST(Playback, ForearmSignalsMatchClosedForm) {
  ModelPtr m = testing::ArmModelForTest();
  const ArmModel arm(m.get());
  const double r = m->site_pos[3 * arm.site_imu_fore];  // IMU distance from the elbow
  ASSERT_NEAR(r, 0.27, 1e-12);
  const double b0 = 10 * kRad, b1 = 100 * kRad, T = 2.0;
  MinimumJerkMotion motion({{0.0, Pose(90, 10)}, {0.5, Pose(90, 10)}, {0.5 + T, Pose(90, 100)}});
  const PlaybackResult pb = Play(m.get(), motion, 1000.0, 25.0);
  ASSERT_EQ(pb.steps, 2501u);

  // NED world; upper arm frame = (south, down, east) in the reference pose
  const Eigen::Vector3d xu(-1, 0, 0), yu(0, 0, 1);
  const Eigen::Vector3d field_ned(27.56, 0.0, 44.10);
  double worst_acc = 0, worst_gyr = 0, worst_mag = 0;
  for (std::size_t i = 0; i < pb.steps; i += 7) {
    const double t = i / 1000.0;
    const Blend bl = MinimumJerkBlend((t - 0.5) / T);
    const double beta = b0 + (b1 - b0) * bl.s;
    const double dbeta = (t < 0.5) ? 0.0 : (b1 - b0) * bl.ds / T;
    const double ddbeta = (t < 0.5) ? 0.0 : (b1 - b0) * bl.dds / (T * T);
    // forearm axes: X_f = cos β X_u − sin β Y_u (flexion about −Z), Y_f = sin β X_u + cos β Y_u
    const Eigen::Vector3d xf = std::cos(beta) * xu - std::sin(beta) * yu;
    const Eigen::Vector3d yf = std::sin(beta) * xu + std::cos(beta) * yu;
    const Eigen::Vector3d zf = xf.cross(yf);
    // site on a circle of radius r: a = −r β̇² X_f + r β̈ dX_f/dβ, dX_f/dβ = −Y_f
    const Eigen::Vector3d a_ned = -r * dbeta * dbeta * xf - r * ddbeta * yf;
    const Eigen::Vector3d f_ned = a_ned - Eigen::Vector3d(0, 0, kG);  // specific force = a − g
    Eigen::Matrix3d R;
    R << xf, yf, zf;  // columns: sensor axes in NED
    const Eigen::Vector3d f_s = R.transpose() * f_ned;
    const Eigen::Vector3d w_s(0, 0, -dbeta);
    const Eigen::Vector3d mag_s = R.transpose() * field_ned;
    worst_acc = std::max(worst_acc, (pb.fore.acc_mps2[i] - f_s).norm());
    worst_gyr = std::max(worst_gyr, (pb.fore.gyr_radps[i] - w_s).norm());
    worst_mag = std::max(worst_mag, (pb.fore.mag_uT[i] - mag_s).norm());
  }
  EXPECT_LT(worst_acc, kSignalTol);
  EXPECT_LT(worst_gyr, kSignalTol);
  EXPECT_LT(worst_mag,
            1e-6);  // the model's field is given to 0.01 µT; compared to the same numbers
  // the upper arm is still: it reads +1 g up (= −Y_upper, Y points down) and no rotation
  EXPECT_LT((pb.upper.acc_mps2[1234] - Eigen::Vector3d(0, -kG, 0)).norm(), kSignalTol);
  EXPECT_LT(pb.upper.gyr_radps[1234].norm(), kSignalTol);
}

TEST(Playback, TruthUsesThePapersFrames) {
  ModelPtr m = testing::ArmModelForTest();
  // arm forward, elbow straight, palm down: the paper's reference pose
  MinimumJerkMotion motion({{0.0, Pose(90, 0)}, {1.0, Pose(90, 0)}});
  const PlaybackResult pb = Play(m.get(), motion, 1000.0, 25.0);
  ASSERT_EQ(pb.truth.size(), 26u);
  const TruthSample& t = pb.truth[10];
  EXPECT_NEAR(t.t_s, 0.4, 1e-12);
  const Eigen::Matrix3d R = t.q_world_fore.toRotationMatrix();
  // X distal = forward = south (−north), Y down, Z = X × Y = east (toward the left hand)
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(t.elbow_m.isApprox(Eigen::Vector3d(-0.30, 0, 0), 1e-12));
  EXPECT_TRUE(t.wrist_m.isApprox(Eigen::Vector3d(-0.60, 0, 0), 1e-12));
  // heading of the arm pointing south is 180°
  EXPECT_NEAR(std::abs(tracker::EulerFromQuat(t.q_world_upper).yaw_rad), kPi, 1e-12);
}

TEST(Playback, RejectsRateThatDoesNotDivide) {
  ModelPtr m = testing::ArmModelForTest();
  MinimumJerkMotion motion({{0.0, Pose(90, 0)}, {1.0, Pose(90, 0)}});
  EXPECT_THROW(Play(m.get(), motion, 1000.0, 30.0), std::invalid_argument);
}

// Field sources in the room: each magnetometer reads the model's uniform field plus the sources'
// field at its own site, in its frame; with no sources, the uniform field alone. The arm moves, so
// the forearm's added field changes while the upper arm's stays.
TEST(Playback, FieldSourcesAddTheirFieldAtEachSite) {
  ModelPtr m = testing::ArmModelForTest();
  const ArmModel arm(m.get());
  MinimumJerkMotion motion({{0.0, Pose(90, 10)}, {1.0, Pose(90, 100)}});
  FieldSources field;
  field.dipoles.push_back({Eigen::Vector3d(0.4, -0.2, -0.1), Eigen::Vector3d(0.0, 0.0, 2.0)});
  field.gradient_uT_per_m.diagonal() << 5.0, -2.0, -3.0;
  std::vector<IdealImuPoint> plain, with;
  const auto collect = [](std::vector<IdealImuPoint>& v) {
    return [&v](const IdealImuPoint& u, const IdealImuPoint& f) {
      v.push_back(u);
      v.push_back(f);
    };
  };
  Play(m.get(), motion, 1000.0, 25.0, {}, {}, nullptr, collect(plain));
  Play(m.get(), motion, 1000.0, 25.0, {}, {}, nullptr, collect(with), {}, &field);
  ASSERT_EQ(plain.size(), with.size());
  DataPtr d = MakeData(m.get());
  double q[kArmDof], qd[kArmDof], qdd[kArmDof];
  double fore_change = 0.0;
  for (std::size_t i = 0; i < plain.size() / 2; i += 97) {
    motion.Evaluate(i / 1000.0, q, qd, qdd);
    for (int j = 0; j < kArmDof; ++j) d->qpos[arm.qpos_adr[j]] = q[j];
    mj_kinematics(m.get(), d.get());
    const Eigen::Vector3d shoulder =
        Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.site_shoulder);
    for (int k = 0; k < 2; ++k) {
      const int site = k == 0 ? arm.site_imu_upper : arm.site_imu_fore;
      const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->site_xmat +
                                                                             9 * site);
      const Eigen::Vector3d p =
          Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site) - shoulder;
      const Eigen::Vector3d added = with[2 * i + k].mag_uT - plain[2 * i + k].mag_uT;
      EXPECT_LT((added - R.transpose() * field.At(p)).norm(), 1e-9) << "step " << i << " imu " << k;
      if (k == 1)
        fore_change = std::max(fore_change, (added - (with[1].mag_uT - plain[1].mag_uT)).norm());
    }
  }
  EXPECT_GT(fore_change, 1.0);  // µT: the forearm moved through the inhomogeneous field
}

}  // namespace
}  // namespace armsim::sim
