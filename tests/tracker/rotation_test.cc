#include "tracker/rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace armsim::tracker {
namespace {

constexpr double kExactTol = 1e-15;      // storage and reordering: no arithmetic at all
constexpr double kAngleTol_rad = 1e-12;  // closed form, a few dozen flops of rounding
constexpr double kMatrixTol = 1e-12;     // closed form matrix entries

// angle between two orientations, q and −q equal (Eigen's own, independent of ErrorBetween).
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.normalized().angularDistance(b.normalized());
}

Eigen::Quaterniond AxisAngle(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

// reports the first entry that differs, not just "matrices differ".
::testing::AssertionResult MatrixNear(const Eigen::Matrix3d& actual,
                                      const Eigen::Matrix3d& expected, double tol) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (!(std::abs(actual(r, c) - expected(r, c)) <= tol)) {
        return ::testing::AssertionFailure() << "entry (" << r << "," << c << "): " << actual(r, c)
                                             << " vs " << expected(r, c) << " (tol " << tol << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(QuatStorageTest, IdentityIsScalarFirst) {
  const double wxyz[4] = {1.0, 0.0, 0.0, 0.0};
  const Eigen::Quaterniond q = QuatFromWxyz(wxyz);
  EXPECT_EQ(q.w(), 1.0);
  EXPECT_EQ(q.vec().norm(), 0.0);
  EXPECT_LE(AngleBetween(q, Eigen::Quaterniond::Identity()), kExactTol);
}

TEST(QuatStorageTest, QuarterTurnAboutZRotatesXToY) {
  const double h = std::sqrt(0.5);
  const double wxyz[4] = {h, 0.0, 0.0, h};
  const Eigen::Quaterniond q = QuatFromWxyz(wxyz);
  EXPECT_EQ(q.w(), h);
  EXPECT_EQ(q.z(), h);
  // Eigen's coeffs() is (x, y, z, w): the scalar must land last there.
  EXPECT_EQ(q.coeffs()[3], h);
  EXPECT_EQ(q.coeffs()[0], 0.0);
  const Eigen::Vector3d y = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(y.x(), 0.0, kAngleTol_rad);
  EXPECT_NEAR(y.y(), 1.0, kAngleTol_rad);
  EXPECT_NEAR(y.z(), 0.0, kAngleTol_rad);
}

TEST(QuatStorageTest, RoundTripKeepsOrder) {
  const double in[4] = {0.1, -0.2, 0.3, -0.4};
  double out[4] = {0.0, 0.0, 0.0, 0.0};
  QuatToWxyz(QuatFromWxyz(in), out);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out[i], in[i]) << "index " << i;
  // not normalised, as documented
  EXPECT_EQ(QuatFromWxyz(in).x(), -0.2);
}

TEST(EulerTest, YawQuarterTurnMapsNorthToEast) {
  EulerZyx e;
  e.yaw_rad = 0.5 * kPi;
  const Eigen::Vector3d v = RotationFromEuler(e) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(MatrixNear(RotationFromEuler(e),
                         AxisAngle(0.5 * kPi, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                         kMatrixTol));
  EXPECT_NEAR(v.x(), 0.0, kMatrixTol);
  EXPECT_NEAR(v.y(), 1.0, kMatrixTol);
  EXPECT_NEAR(v.z(), 0.0, kMatrixTol);
}

TEST(EulerTest, MatrixAndQuaternionAgreeWithAxisChain) {
  EulerZyx e;
  e.roll_rad = 0.3;
  e.pitch_rad = -0.7;
  e.yaw_rad = 2.1;
  // eq. (10): R = Rz(yaw)·Ry(pitch)·Rx(roll)
  const Eigen::Quaterniond chain = AxisAngle(e.yaw_rad, Eigen::Vector3d::UnitZ()) *
                                   AxisAngle(e.pitch_rad, Eigen::Vector3d::UnitY()) *
                                   AxisAngle(e.roll_rad, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(MatrixNear(RotationFromEuler(e), chain.toRotationMatrix(), kMatrixTol));
  EXPECT_LE(AngleBetween(QuatFromEuler(e), chain), kAngleTol_rad);
  EXPECT_NEAR(QuatFromEuler(e).norm(), 1.0, kExactTol * 4);
}

TEST(EulerTest, RoundTripOverGrid) {
  int cases = 0;
  for (int ir = -12; ir <= 12; ++ir) {
    for (int ip = -8; ip <= 8; ++ip) {
      for (int iy = -12; iy <= 12; ++iy) {
        // 15° steps, pitch stopping short of ±90° (gimbal lock has its own test).
        EulerZyx e;
        e.roll_rad = ir * 15.0 * kRadPerDeg;
        e.pitch_rad = ip * 11.0 * kRadPerDeg;
        e.yaw_rad = iy * 15.0 * kRadPerDeg;
        const EulerZyx back = EulerFromRotation(RotationFromEuler(e));
        const EulerZyx back_q = EulerFromQuat(QuatFromEuler(e));
        // ±180° both name the same angle: compare wrapped differences.
        EXPECT_NEAR(WrapAngle(back.roll_rad - e.roll_rad), 0.0, kAngleTol_rad);
        EXPECT_NEAR(back.pitch_rad, e.pitch_rad, kAngleTol_rad);
        EXPECT_NEAR(WrapAngle(back.yaw_rad - e.yaw_rad), 0.0, kAngleTol_rad);
        EXPECT_NEAR(WrapAngle(back_q.roll_rad - e.roll_rad), 0.0, kAngleTol_rad);
        EXPECT_NEAR(back_q.pitch_rad, e.pitch_rad, kAngleTol_rad);
        EXPECT_NEAR(WrapAngle(back_q.yaw_rad - e.yaw_rad), 0.0, kAngleTol_rad);
        // the outputs are in their documented ranges
        EXPECT_GT(back.roll_rad, -kPi);
        EXPECT_LE(back.roll_rad, kPi);
        EXPECT_GT(back.yaw_rad, -kPi);
        EXPECT_LE(back.yaw_rad, kPi);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 25 * 17 * 25);
}

TEST(EulerTest, AnglesOutsideRangeComeBackWrapped) {
  EulerZyx e;
  e.roll_rad = 190.0 * kRadPerDeg;
  e.pitch_rad = 20.0 * kRadPerDeg;
  e.yaw_rad = -200.0 * kRadPerDeg;
  const EulerZyx back = EulerFromRotation(RotationFromEuler(e));
  EXPECT_NEAR(back.roll_rad, -170.0 * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(back.pitch_rad, 20.0 * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(back.yaw_rad, 160.0 * kRadPerDeg, kAngleTol_rad);

  // pitch past 90° is the same rotation as (roll + π, π − pitch, yaw + π)
  e.roll_rad = 0.2;
  e.pitch_rad = 100.0 * kRadPerDeg;
  e.yaw_rad = 0.5;
  const EulerZyx flipped = EulerFromRotation(RotationFromEuler(e));
  EXPECT_NEAR(flipped.pitch_rad, 80.0 * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(WrapAngle(flipped.roll_rad - (0.2 + kPi)), 0.0, kAngleTol_rad);
  EXPECT_NEAR(WrapAngle(flipped.yaw_rad - (0.5 + kPi)), 0.0, kAngleTol_rad);
  EXPECT_LE(AngleBetween(QuatFromEuler(flipped), QuatFromEuler(e)), kAngleTol_rad);
}

TEST(EulerTest, GimbalLockPutsEverythingInYaw) {
  for (const double pitch_sign : {1.0, -1.0}) {
    for (const double roll_rad : {0.0, 0.4, -1.2}) {
      for (const double yaw_rad : {0.0, 0.9, -2.5}) {
        EulerZyx e;
        e.roll_rad = roll_rad;
        e.pitch_rad = pitch_sign * 0.5 * kPi;
        e.yaw_rad = yaw_rad;
        const Eigen::Matrix3d R = RotationFromEuler(e);
        const EulerZyx back = EulerFromRotation(R);
        EXPECT_EQ(back.roll_rad, 0.0);
        EXPECT_NEAR(back.pitch_rad, e.pitch_rad, kAngleTol_rad);
        // only yaw ∓ roll is observable at pitch = ±π/2
        EXPECT_NEAR(WrapAngle(back.yaw_rad - (yaw_rad - pitch_sign * roll_rad)), 0.0,
                    kAngleTol_rad);
        // whatever the split, it is the same rotation
        EXPECT_TRUE(MatrixNear(RotationFromEuler(back), R, kMatrixTol));
      }
    }
  }
}

TEST(EulerTest, SlightlyStretchedMatrixStillDecomposes) {
  // the first-order update R + R·S(ω)·dt is not orthonormal; the angles must still be sane.
  EulerZyx e;
  e.roll_rad = 0.4;
  e.pitch_rad = -0.3;
  e.yaw_rad = 1.1;
  Eigen::Matrix3d R = RotationFromEuler(e);
  const Eigen::Vector3d w_radps(0.02, -0.01, 0.03);
  R += R * Skew(w_radps);
  constexpr double kStretchTol_rad = 1e-3;  // ~|w|²: second-order stretch of a 0.04 rad step
  const EulerZyx back = EulerFromRotation(R);
  const Eigen::Quaterniond exact = QuatFromEuler(e) * QuatFromRotationVector(w_radps);
  EXPECT_LE(AngleBetween(QuatFromEuler(back), exact), kStretchTol_rad);

  // a pitch row pushed beyond unit length is clamped, not NaN
  Eigen::Matrix3d beyond = Eigen::Matrix3d::Zero();
  beyond(2, 0) = -1.0 - 1e-6;
  beyond(0, 2) = 1.0;
  beyond(1, 1) = 1.0;
  const EulerZyx clamped = EulerFromRotation(beyond);
  EXPECT_EQ(clamped.pitch_rad, 0.5 * kPi);
  EXPECT_TRUE(std::isfinite(clamped.yaw_rad));
}

TEST(WrapAngleTest, EdgeCases) {
  EXPECT_EQ(WrapAngle(0.0), 0.0);
  EXPECT_EQ(WrapAngle(kPi), kPi);
  EXPECT_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, kAngleTol_rad);
  EXPECT_GT(WrapAngle(3.0 * kPi), 0.0);
  EXPECT_NEAR(WrapAngle(-3.0 * kPi), kPi, kAngleTol_rad);
  EXPECT_NEAR(WrapAngle(2.0 * kPi), 0.0, kAngleTol_rad);
  EXPECT_NEAR(WrapAngle(0.5 * kPi + 4.0 * kPi), 0.5 * kPi, kAngleTol_rad);
  EXPECT_NEAR(WrapAngle(-0.5 * kPi - 10.0 * kPi), -0.5 * kPi, kAngleTol_rad);
  EXPECT_EQ(WrapAngle(1.0), 1.0);
  EXPECT_EQ(WrapAngle(-1.0), -1.0);
  EXPECT_TRUE(std::isnan(WrapAngle(std::nan(""))));
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uniform(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = uniform(rng);
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2.0 * kPi), 0.0, kAngleTol_rad) << a;
  }
}

TEST(RotationVectorTest, MatchesAngleAxis) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double angle_rad = 0.05 * i;  // 0 … ~10 rad, past 2π
    const Eigen::Quaterniond q = QuatFromRotationVector(axis * angle_rad);
    EXPECT_LE(AngleBetween(q, AxisAngle(angle_rad, axis)), kAngleTol_rad) << angle_rad;
    EXPECT_NEAR(q.norm(), 1.0, kAngleTol_rad);
  }
}

TEST(RotationVectorTest, TinyAnglesKeepRelativePrecision) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  for (const double angle_rad : {0.0, 1e-300, 1e-20, 1e-12, 1e-9, 0.99e-8, 1.01e-8, 1e-6}) {
    const Eigen::Quaterniond q = QuatFromRotationVector(axis * angle_rad);
    // the vector part is axis·sin(θ/2): check it relative to θ, where AngleAxis is exact enough.
    const Eigen::Vector3d expected = axis * std::sin(0.5 * angle_rad);
    constexpr double kRelTol = 1e-15;  // a couple of ulps of the half-angle
    EXPECT_LE((q.vec() - expected).norm(), kRelTol * angle_rad + 1e-320) << angle_rad;
    EXPECT_NEAR(q.w(), std::cos(0.5 * angle_rad), kExactTol) << angle_rad;
    EXPECT_TRUE(q.coeffs().allFinite());
  }
  EXPECT_EQ(QuatFromRotationVector(Eigen::Vector3d::Zero()).w(), 1.0);
}

TEST(RotationVectorTest, FromQuatInvertsItTheShortWayRound) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
  for (const double angle_rad : {0.0, 1e-12, 1e-6, 0.3, 2.0, 3.1}) {
    const Eigen::Quaterniond q = QuatFromRotationVector(axis * angle_rad);
    EXPECT_LE((RotationVectorFromQuat(q) - axis * angle_rad).norm(), kAngleTol_rad) << angle_rad;
    Eigen::Quaterniond minus = q;
    minus.coeffs() = -minus.coeffs();  // the same rotation
    EXPECT_LE((RotationVectorFromQuat(minus) - axis * angle_rad).norm(), kAngleTol_rad);
  }
  // past π the shorter way round is the other way: 4 rad about a = 2π − 4 rad about −a
  const Eigen::Vector3d back = RotationVectorFromQuat(QuatFromRotationVector(axis * 4.0));
  EXPECT_LE((back + axis * (2.0 * kPi - 4.0)).norm(), kAngleTol_rad);
}

TEST(SkewTest, IsCrossProduct) {
  const Eigen::Vector3d w(0.3, -1.2, 2.5);
  const Eigen::Vector3d v(-0.7, 0.4, 1.9);
  EXPECT_LE((Skew(w) * v - w.cross(v)).norm(), kMatrixTol);
  EXPECT_TRUE(MatrixNear(Skew(w).transpose(), -Skew(w), 0.0));
}

TEST(ErrorBetweenTest, PureHeadingError) {
  const Eigen::Quaterniond q_true = QuatFromEuler({0.3, -0.4, 1.0});
  // a world-frame rotation about the vertical: error entirely heading
  const Eigen::Quaterniond q_est = AxisAngle(10.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()) * q_true;
  const OrientationError error = ErrorBetween(q_est, q_true);
  EXPECT_NEAR(error.total_rad, 10.0 * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(error.heading_rad, 10.0 * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(error.inclination_rad, 0.0, kAngleTol_rad);
}

TEST(ErrorBetweenTest, PureTiltError) {
  const Eigen::Quaterniond q_true = QuatFromEuler({-0.2, 0.6, -2.0});
  const Eigen::Vector3d horizontal = Eigen::Vector3d(1.0, 2.0, 0.0).normalized();
  const Eigen::Quaterniond q_est = AxisAngle(-7.0 * kRadPerDeg, horizontal) * q_true;
  const OrientationError error = ErrorBetween(q_est, q_true);
  EXPECT_NEAR(error.total_rad, 7.0 * kRadPerDeg, kAngleTol_rad);
  EXPECT_NEAR(error.heading_rad, 0.0, kAngleTol_rad);
  EXPECT_NEAR(error.inclination_rad, 7.0 * kRadPerDeg, kAngleTol_rad);
}

TEST(ErrorBetweenTest, MixedErrorSplitsLikeBroad) {
  // q_err = heading about z ⊗ tilt about a horizontal axis: w² + z² = cos²(h/2)·cos²(i/2)
  const double heading_rad = 0.3, tilt_rad = 0.2;
  const Eigen::Quaterniond q_err = AxisAngle(heading_rad, Eigen::Vector3d::UnitZ()) *
                                   AxisAngle(tilt_rad, Eigen::Vector3d::UnitX());
  const Eigen::Quaterniond q_true = QuatFromEuler({0.1, 0.2, 0.3});
  const OrientationError error = ErrorBetween(q_err * q_true, q_true);
  EXPECT_NEAR(error.inclination_rad, tilt_rad, kAngleTol_rad);
  EXPECT_NEAR(error.heading_rad, heading_rad, kAngleTol_rad);
  EXPECT_NEAR(error.total_rad, AngleBetween(q_err, Eigen::Quaterniond::Identity()), kAngleTol_rad);
}

TEST(ErrorBetweenTest, SignAndScaleDoNotMatter) {
  const Eigen::Quaterniond q = QuatFromEuler({1.0, -0.5, 2.5});
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  const OrientationError same = ErrorBetween(q, minus_q);
  EXPECT_NEAR(same.total_rad, 0.0, kAngleTol_rad);
  EXPECT_NEAR(same.heading_rad, 0.0, kAngleTol_rad);
  EXPECT_NEAR(same.inclination_rad, 0.0, kAngleTol_rad);

  const Eigen::Quaterniond q_est = AxisAngle(0.25, Eigen::Vector3d(0.3, -0.1, 0.9)) * q;
  const OrientationError a = ErrorBetween(q_est, q);
  const Eigen::Quaterniond scaled(Eigen::Vector4d(-3.0 * q_est.coeffs()));
  const OrientationError b = ErrorBetween(scaled, minus_q);
  EXPECT_NEAR(a.total_rad, 0.25, kAngleTol_rad);
  EXPECT_NEAR(a.total_rad, b.total_rad, kAngleTol_rad);
  EXPECT_NEAR(a.heading_rad, b.heading_rad, kAngleTol_rad);
  EXPECT_NEAR(a.inclination_rad, b.inclination_rad, kAngleTol_rad);
}

}  // namespace
}  // namespace armsim::tracker
