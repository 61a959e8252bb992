#include "tracker/elbow_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>

#include "count_allocations.h"  // g_allocations
#include "tracker/arm_kinematics.h"
#include "tracker/quat_filter.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

constexpr double kAngleTol_rad = 1e-10;       // Euler split through one or two quaternion products
constexpr double kTargetTol_rad = 1e-9;       // a projected pair against its target angles
constexpr double kClosedFormTol_rad = 1e-12;  // a Kalman step whose geometry is exactly linear
constexpr double kJacobianTol = 1e-8;         // central differences, step 1e-6 rad
constexpr double kNumericStep_rad = 1e-6;
constexpr double kDeg = kRadPerDeg;

Eigen::Quaterniond AxisAngle(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

// angle of the rotation taking a to b (q and −q alike).
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

ElbowAngles Angles(double flexion_deg, double carrying_deg, double pronation_deg) {
  ElbowAngles a;
  a.flexion_rad = flexion_deg * kDeg;
  a.carrying_rad = carrying_deg * kDeg;
  a.pronation_rad = pronation_deg * kDeg;
  return a;
}

// the reference pose of docs/frames.md, turned a little so that no axis is special.
Eigen::Quaterniond SomeUpper() {
  return (AxisAngle(0.3, Eigen::Vector3d(1.0, -2.0, 0.5)) *
          Eigen::Quaterniond(0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)))
      .normalized();
}

SegmentPair PairFrom(const ElbowAngles& angles,
                     const Eigen::Quaterniond& q_world_upper = SomeUpper()) {
  SegmentPair pair;
  pair.q_world_upper = q_world_upper;
  pair.q_world_fore = (q_world_upper * QuatUpperFore(angles)).normalized();
  return pair;
}

::testing::AssertionResult AnglesNear(const ElbowAngles& actual, const ElbowAngles& expected,
                                      double tol) {
  const double df = WrapAngle(actual.flexion_rad - expected.flexion_rad);
  const double dc = actual.carrying_rad - expected.carrying_rad;
  const double dp = WrapAngle(actual.pronation_rad - expected.pronation_rad);
  if (std::abs(df) <= tol && std::abs(dc) <= tol && std::abs(dp) <= tol) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "(flexion, carrying, pronation) = (" << actual.flexion_rad / kDeg << ", "
         << actual.carrying_rad / kDeg << ", " << actual.pronation_rad / kDeg << ") deg vs ("
         << expected.flexion_rad / kDeg << ", " << expected.carrying_rad / kDeg << ", "
         << expected.pronation_rad / kDeg << ") deg, tol " << tol << " rad";
}

ElbowAngles AnglesOf(const SegmentPair& pair) {
  return ElbowAnglesFrom(pair.q_world_upper, pair.q_world_fore);
}

double ViolationOf(const ElbowAngles& angles, const ElbowRanges& ranges = {}) {
  const SegmentPair pair = PairFrom(angles);
  return CheckElbow(pair.q_world_upper, pair.q_world_fore, ranges).violation_rad;
}

template <typename F>
void ExpectThrowsNaming(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Parameters and names

TEST(ElbowRangesTest, DefaultsAreValidAndAnatomical) {
  const ElbowRanges r;
  EXPECT_NO_THROW(r.Validate());
  EXPECT_DOUBLE_EQ(r.flexion_max_rad, 145.0 * kDeg);
  EXPECT_DOUBLE_EQ(r.pronation_min_rad, -80.0 * kDeg);
  EXPECT_DOUBLE_EQ(r.pronation_max_rad, 85.0 * kDeg);
  EXPECT_DOUBLE_EQ(r.carrying_tol_rad, 5.0 * kDeg);
  EXPECT_NO_THROW(PseudoMeasurementParams{}.Validate());
}

TEST(ElbowRangesTest, ValidateNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ElbowRanges r;
  r.flexion_max_rad = -0.1;
  ExpectThrowsNaming([&] { r.Validate(); }, "flexion_max_rad");
  r = {};
  r.flexion_min_rad = nan;
  ExpectThrowsNaming([&] { r.Validate(); }, "flexion_min_rad");
  r = {};
  r.pronation_min_rad = -4.0;
  r.pronation_max_rad = 3.0;  // wider than a full turn
  ExpectThrowsNaming([&] { r.Validate(); }, "pronation_max_rad");
  r = {};
  r.pronation_max_rad = std::numeric_limits<double>::infinity();
  ExpectThrowsNaming([&] { r.Validate(); }, "pronation_max_rad");
  r = {};
  r.carrying_tol_rad = -1e-3;
  ExpectThrowsNaming([&] { r.Validate(); }, "carrying_tol_rad");
  r = {};
  r.carrying_nominal_rad = 1.5;  // 1.5 + 5° ≥ π/2
  ExpectThrowsNaming([&] { r.Validate(); }, "carrying_nominal_rad");
  r = {};
  r.carrying_tol_rad = 0.0;  // eq. (16) exactly
  EXPECT_NO_THROW(r.Validate());

  PseudoMeasurementParams p;
  p.noise_rad = 0.0;
  ExpectThrowsNaming([&] { p.Validate(); }, "noise_rad");
  p.noise_rad = nan;
  ExpectThrowsNaming([&] { p.Validate(); }, "noise_rad");
}

TEST(ConstraintModeTest, NamesRoundTrip) {
  for (const ConstraintMode mode : {ConstraintMode::kNone, ConstraintMode::kReject,
                                    ConstraintMode::kProject, ConstraintMode::kPseudoMeasurement}) {
    ConstraintMode parsed = ConstraintMode::kNone;
    ASSERT_TRUE(ConstraintModeFromString(ToString(mode), parsed)) << ToString(mode);
    EXPECT_EQ(parsed, mode);
  }
  EXPECT_STREQ(ToString(ConstraintMode::kNone), "none");
  EXPECT_STREQ(ToString(ConstraintMode::kReject), "reject");
  EXPECT_STREQ(ToString(ConstraintMode::kProject), "project");
  EXPECT_STREQ(ToString(ConstraintMode::kPseudoMeasurement), "pseudo_measurement");
}

TEST(ConstraintModeTest, RejectsUnknownNamesAndLeavesOutAlone) {
  for (const char* name : {"", "Project", "pseudo-measurement", "pseudo", " none", "none ",
                           "projection", "reject\n"}) {
    ConstraintMode out = ConstraintMode::kReject;
    EXPECT_FALSE(ConstraintModeFromString(name, out)) << '"' << name << '"';
    EXPECT_EQ(out, ConstraintMode::kReject);
  }
}

// ---------------------------------------------------------------------------------------------
// CheckElbow

TEST(CheckElbowTest, InsideTheRangesIsFeasible) {
  for (const ElbowAngles& a :
       {Angles(0.0, 0.0, 0.0), Angles(90.0, 0.0, 0.0), Angles(144.9, 4.9, 84.9),
        Angles(0.1, -4.9, -79.9), Angles(30.0, 2.0, -40.0)}) {
    const SegmentPair pair = PairFrom(a);
    const ConstraintCheck check = CheckElbow(pair.q_world_upper, pair.q_world_fore, {});
    EXPECT_TRUE(check.feasible()) << a.flexion_rad << " " << a.carrying_rad;
    EXPECT_EQ(check.violation_rad, 0.0);
    EXPECT_TRUE(AnglesNear(check.angles, a, kAngleTol_rad));
  }
}

TEST(CheckElbowTest, EachRangeEdge) {
  // just past each edge the violation is the distance past it; on the edge it is 0.
  constexpr double kPast_deg = 0.5;
  struct Edge {
    const char* name;
    ElbowAngles on_edge;
    ElbowAngles past;
  };
  const Edge edges[] = {
      {"flexion min", Angles(0.0, 1.0, 10.0), Angles(-kPast_deg, 1.0, 10.0)},
      {"flexion max", Angles(145.0, 1.0, 10.0), Angles(145.0 + kPast_deg, 1.0, 10.0)},
      {"pronation min", Angles(60.0, 1.0, -80.0), Angles(60.0, 1.0, -80.0 - kPast_deg)},
      {"pronation max", Angles(60.0, 1.0, 85.0), Angles(60.0, 1.0, 85.0 + kPast_deg)},
      {"carrying +", Angles(60.0, 5.0, 10.0), Angles(60.0, 5.0 + kPast_deg, 10.0)},
      {"carrying -", Angles(60.0, -5.0, 10.0), Angles(60.0, -5.0 - kPast_deg, 10.0)},
  };
  for (const Edge& e : edges) {
    EXPECT_EQ(ViolationOf(e.on_edge), 0.0) << e.name;
    EXPECT_NEAR(ViolationOf(e.past), kPast_deg * kDeg, kAngleTol_rad) << e.name;
  }
}

TEST(CheckElbowTest, CarryingBandIsAroundTheNominal) {
  ElbowRanges r;
  r.carrying_nominal_rad = 10.0 * kDeg;
  r.carrying_tol_rad = 2.0 * kDeg;
  EXPECT_EQ(ViolationOf(Angles(40.0, 11.9, 0.0), r), 0.0);
  EXPECT_EQ(ViolationOf(Angles(40.0, 8.1, 0.0), r), 0.0);
  EXPECT_NEAR(ViolationOf(Angles(40.0, 13.0, 0.0), r), 1.0 * kDeg, kAngleTol_rad);
  EXPECT_NEAR(ViolationOf(Angles(40.0, 0.0, 0.0), r), 8.0 * kDeg, kAngleTol_rad);
  // tol 0: eq. (16) itself, any carrying off the nominal is a violation.
  r.carrying_nominal_rad = 0.0;
  r.carrying_tol_rad = 0.0;
  EXPECT_NEAR(ViolationOf(Angles(40.0, 0.3, 0.0), r), 0.3 * kDeg, kAngleTol_rad);
}

TEST(CheckElbowTest, WrapAroundMeasuresToTheNearerEdge) {
  // ElbowAnglesFrom wraps into (−180°, 180°]: flexion −170° is 190°, 45° past 145°.
  EXPECT_NEAR(ViolationOf(Angles(-170.0, 0.0, 0.0)), 45.0 * kDeg, kAngleTol_rad);
  EXPECT_NEAR(ViolationOf(Angles(180.0, 0.0, 0.0)), 35.0 * kDeg, kAngleTol_rad);
  EXPECT_NEAR(ViolationOf(Angles(-100.0, 0.0, 0.0)), 100.0 * kDeg, kAngleTol_rad);
  // pronation 170°: 85° past 85°, 110° short of −80° going the other way.
  EXPECT_NEAR(ViolationOf(Angles(30.0, 0.0, 170.0)), 85.0 * kDeg, kAngleTol_rad);
  EXPECT_NEAR(ViolationOf(Angles(30.0, 0.0, -150.0)), 70.0 * kDeg, kAngleTol_rad);
  // a range across ±180°: 100°…200° holds −170° (= 190°); −150° (= 210°) is 10° past it.
  ElbowRanges across;
  across.flexion_min_rad = 100.0 * kDeg;
  across.flexion_max_rad = 200.0 * kDeg;
  ASSERT_NO_THROW(across.Validate());
  EXPECT_EQ(ViolationOf(Angles(-170.0, 0.0, 0.0), across), 0.0);
  EXPECT_NEAR(ViolationOf(Angles(-150.0, 0.0, 0.0), across), 10.0 * kDeg, kAngleTol_rad);
  const SegmentPair out = ProjectElbow(PairFrom(Angles(-150.0, 0.0, 0.0)), across, 0.5);
  EXPECT_TRUE(AnglesNear(AnglesOf(out), Angles(200.0, 0.0, 0.0), kTargetTol_rad));
}

TEST(CheckElbowTest, LargestViolationWinsAndTheWorldDoesNotMatter) {
  const ElbowAngles a = Angles(150.0, 8.0, 86.0);  // 5°, 3°, 1° out
  EXPECT_NEAR(ViolationOf(a), 5.0 * kDeg, kAngleTol_rad);
  const SegmentPair other = PairFrom(a, AxisAngle(2.0, Eigen::Vector3d(-0.3, 0.7, 0.2)));
  EXPECT_NEAR(CheckElbow(other.q_world_upper, other.q_world_fore, {}).violation_rad, 5.0 * kDeg,
              kAngleTol_rad);
  // unnormalised input is read as its rotation
  Eigen::Quaterniond scaled = other.q_world_fore;
  scaled.coeffs() *= 3.0;
  EXPECT_NEAR(CheckElbow(other.q_world_upper, scaled, {}).violation_rad, 5.0 * kDeg, kAngleTol_rad);
}

TEST(CheckElbowTest, NonFiniteIsInfeasible) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ConstraintCheck check =
      CheckElbow(Eigen::Quaterniond(nan, 0.0, 0.0, 0.0), Eigen::Quaterniond::Identity(), {});
  EXPECT_FALSE(check.feasible());
  EXPECT_TRUE(std::isinf(check.violation_rad));
}

// ---------------------------------------------------------------------------------------------
// ProjectElbow

TEST(ProjectElbowTest, FeasiblePairIsReturnedUnchanged) {
  const SegmentPair pair = PairFrom(Angles(100.0, -3.0, 50.0));
  for (const double share : {0.0, 0.3, 1.0}) {
    const SegmentPair out = ProjectElbow(pair, {}, share);
    EXPECT_EQ(out.q_world_upper.coeffs(), pair.q_world_upper.coeffs());
    EXPECT_EQ(out.q_world_fore.coeffs(), pair.q_world_fore.coeffs());
  }
}

TEST(ProjectElbowTest, CarryingOnlyViolationMovesCarryingOnly) {
  struct Case {
    ElbowAngles in;
    ElbowAngles target;
  };
  const Case cases[] = {{Angles(60.0, 9.0, 30.0), Angles(60.0, 5.0, 30.0)},
                        {Angles(120.0, -12.0, -70.0), Angles(120.0, -5.0, -70.0)},
                        {Angles(0.0, 30.0, 0.0), Angles(0.0, 5.0, 0.0)}};
  for (const Case& c : cases) {
    for (const double share : {0.0, 0.5, 1.0}) {
      const SegmentPair out = ProjectElbow(PairFrom(c.in), {}, share);
      EXPECT_TRUE(AnglesNear(AnglesOf(out), c.target, kTargetTol_rad)) << "share " << share;
    }
  }
  // tol 0 is eq. (16): carrying → exactly 0.
  ElbowRanges exact;
  exact.carrying_tol_rad = 0.0;
  const SegmentPair out = ProjectElbow(PairFrom(Angles(70.0, 3.0, 20.0)), exact, 0.5);
  EXPECT_TRUE(AnglesNear(AnglesOf(out), Angles(70.0, 0.0, 20.0), kTargetTol_rad));
}

TEST(ProjectElbowTest, FlexionAndPronationAreClampedToTheNearerEdge) {
  struct Case {
    ElbowAngles in;
    ElbowAngles target;
  };
  const Case cases[] = {
      {Angles(160.0, 1.0, 20.0), Angles(145.0, 1.0, 20.0)},
      {Angles(-10.0, 1.0, 20.0), Angles(0.0, 1.0, 20.0)},
      {Angles(-170.0, 1.0, 20.0), Angles(145.0, 1.0, 20.0)},  // 190°: past 145°, not below 0°
      {Angles(40.0, 1.0, 100.0), Angles(40.0, 1.0, 85.0)},
      {Angles(40.0, 1.0, -95.0), Angles(40.0, 1.0, -80.0)},
      {Angles(150.0, -9.0, -90.0), Angles(145.0, -5.0, -80.0)},  // all three at once
  };
  for (const Case& c : cases) {
    const SegmentPair out = ProjectElbow(PairFrom(c.in), {}, 0.4);
    EXPECT_TRUE(AnglesNear(AnglesOf(out), c.target, kTargetTol_rad));
    EXPECT_TRUE(CheckElbow(out.q_world_upper, out.q_world_fore, {}).feasible());
  }
}

TEST(ProjectElbowTest, ShareZeroMovesOnlyTheForearmShareOneOnlyTheUpperArm) {
  const SegmentPair pair = PairFrom(Angles(155.0, 8.0, 90.0));
  const Eigen::Quaterniond q_uf_target = QuatUpperFore(Angles(145.0, 5.0, 85.0));

  const SegmentPair s0 = ProjectElbow(pair, {}, 0.0);
  EXPECT_LT(AngleBetween(s0.q_world_upper, pair.q_world_upper), kClosedFormTol_rad);
  EXPECT_LT(AngleBetween(s0.q_world_fore, pair.q_world_upper * q_uf_target), kClosedFormTol_rad);

  const SegmentPair s1 = ProjectElbow(pair, {}, 1.0);
  EXPECT_LT(AngleBetween(s1.q_world_fore, pair.q_world_fore), kClosedFormTol_rad);
  EXPECT_LT(AngleBetween(s1.q_world_upper, pair.q_world_fore * q_uf_target.conjugate()),
            kClosedFormTol_rad);
  // either way the one segment turns by the same, least, angle.
  EXPECT_NEAR(AngleBetween(s0.q_world_fore, pair.q_world_fore),
              AngleBetween(s1.q_world_upper, pair.q_world_upper), kClosedFormTol_rad);
}

TEST(ProjectElbowTest, ShareSplitsOneWorldRotation) {
  const SegmentPair pair = PairFrom(Angles(155.0, 8.0, 90.0));
  const double total = AngleBetween(ProjectElbow(pair, {}, 0.0).q_world_fore, pair.q_world_fore);
  for (const double share : {0.25, 0.5, 0.9}) {
    const SegmentPair out = ProjectElbow(pair, {}, share);
    const double upper_turn = AngleBetween(out.q_world_upper, pair.q_world_upper);
    const double fore_turn = AngleBetween(out.q_world_fore, pair.q_world_fore);
    EXPECT_NEAR(upper_turn, share * total, kClosedFormTol_rad) << share;
    EXPECT_NEAR(fore_turn, (1.0 - share) * total, kClosedFormTol_rad) << share;
    // opposite senses about one world axis: A = Exp(−s·c), B = Exp((1 − s)·c).
    const Eigen::Quaterniond a = out.q_world_upper * pair.q_world_upper.conjugate();
    const Eigen::Quaterniond b = out.q_world_fore * pair.q_world_fore.conjugate();
    const Eigen::Vector3d axis_a = (std::copysign(1.0, a.w()) * a.vec()).normalized();
    const Eigen::Vector3d axis_b = (std::copysign(1.0, b.w()) * b.vec()).normalized();
    EXPECT_NEAR(axis_a.dot(axis_b), -1.0, 1e-9) << share;
    EXPECT_TRUE(AnglesNear(AnglesOf(out), Angles(145.0, 5.0, 85.0), kTargetTol_rad));
  }
}

TEST(ProjectElbowTest, RandomPairsLandExactlyOnTheirTargetAndStayThere) {
  std::mt19937 rng(20240517);
  std::uniform_real_distribution<double> flexion(-180.0, 180.0), carrying(-40.0, 40.0),
      pronation(-180.0, 180.0), unit(-1.0, 1.0), share(0.0, 1.0);
  const ElbowRanges ranges;
  for (int i = 0; i < 200; ++i) {
    const ElbowAngles in = Angles(flexion(rng), carrying(rng), pronation(rng));
    const Eigen::Quaterniond q_wu =
        Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    const SegmentPair pair = PairFrom(in, q_wu);
    const ConstraintCheck before = CheckElbow(pair.q_world_upper, pair.q_world_fore, ranges);
    const SegmentPair out = ProjectElbow(pair, ranges, share(rng));
    const ConstraintCheck after = CheckElbow(out.q_world_upper, out.q_world_fore, ranges);
    ASSERT_TRUE(after.feasible()) << i << ": violation " << after.violation_rad;
    // every angle is in range, and an angle that was in range is untouched.
    const ElbowAngles& a = after.angles;
    const ElbowAngles& b = before.angles;
    if (b.flexion_rad >= 0.0 && b.flexion_rad <= ranges.flexion_max_rad) {
      EXPECT_NEAR(a.flexion_rad, b.flexion_rad, kTargetTol_rad) << i;
    }
    if (std::abs(b.carrying_rad) <= ranges.carrying_tol_rad) {
      EXPECT_NEAR(a.carrying_rad, b.carrying_rad, kTargetTol_rad) << i;
    }
    if (b.pronation_rad >= ranges.pronation_min_rad &&
        b.pronation_rad <= ranges.pronation_max_rad) {
      EXPECT_NEAR(a.pronation_rad, b.pronation_rad, kTargetTol_rad) << i;
    }
    // projecting a projected pair changes nothing.
    const SegmentPair again = ProjectElbow(out, ranges, 0.5);
    EXPECT_EQ(again.q_world_upper.coeffs(), out.q_world_upper.coeffs()) << i;
    EXPECT_EQ(again.q_world_fore.coeffs(), out.q_world_fore.coeffs()) << i;
  }
}

TEST(ProjectElbowTest, ShareOutsideUnitIntervalThrows) {
  const SegmentPair pair = PairFrom(Angles(150.0, 0.0, 0.0));
  for (const double bad : {-0.1, 1.1, std::numeric_limits<double>::quiet_NaN()}) {
    ExpectThrowsNaming([&] { ProjectElbow(pair, {}, bad); }, "upper_share");
  }
}

// ---------------------------------------------------------------------------------------------
// CarryingWithJacobian

TEST(CarryingJacobianTest, MatchesElbowAnglesAndNumericalDerivatives) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> flexion(-170.0, 170.0), carrying(-80.0, 80.0),
      pronation(-170.0, 170.0), unit(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const ElbowAngles in = Angles(flexion(rng), carrying(rng), pronation(rng));
    const Eigen::Quaterniond q_wu =
        Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    const SegmentPair pair = PairFrom(in, q_wu);
    const CarryingMeasurement m = CarryingWithJacobian(pair.q_world_upper, pair.q_world_fore);
    ASSERT_TRUE(m.valid) << i;
    EXPECT_NEAR(m.carrying_rad, AnglesOf(pair).carrying_rad, kAngleTol_rad) << i;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d step = kNumericStep_rad * Eigen::Vector3d::Unit(k);
      const auto carrying_at = [&](const Eigen::Vector3d& du, const Eigen::Vector3d& df) {
        return CarryingWithJacobian(QuatFromRotationVector(du) * pair.q_world_upper,
                                    QuatFromRotationVector(df) * pair.q_world_fore)
            .carrying_rad;
      };
      const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
      const double du =
          (carrying_at(step, zero) - carrying_at(-step, zero)) / (2.0 * kNumericStep_rad);
      const double df =
          (carrying_at(zero, step) - carrying_at(zero, -step)) / (2.0 * kNumericStep_rad);
      EXPECT_NEAR(m.d_upper[k], du, kJacobianTol) << i << " axis " << k;
      EXPECT_NEAR(m.d_fore[k], df, kJacobianTol) << i << " axis " << k;
    }
    // a common rotation of both segments does not change the elbow; the axis is a unit vector.
    EXPECT_LT((m.d_upper + m.d_fore).norm(), kClosedFormTol_rad);
    EXPECT_NEAR(m.d_fore.norm(), 1.0, kClosedFormTol_rad);
  }
}

TEST(CarryingJacobianTest, InvalidWhenTheForearmLiesAlongTheFlexionAxis) {
  const SegmentPair pair = PairFrom(Angles(30.0, 90.0, 0.0));
  const CarryingMeasurement m = CarryingWithJacobian(pair.q_world_upper, pair.q_world_fore);
  EXPECT_FALSE(m.valid);
  EXPECT_NEAR(m.carrying_rad, 0.5 * kPi, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// PseudoMeasurementUpdate

// a filter state whose sensor, mounted with q_segment_sensor, puts its segment at q_world_segment.
QuatFilterState StateFor(const Eigen::Quaterniond& q_world_segment,
                         const Eigen::Quaterniond& q_segment_sensor, double attitude_var,
                         double bias_var = 1e-4) {
  QuatFilterState s;
  s.initialised = true;
  s.q_world_sensor = (q_world_segment * q_segment_sensor).normalized();
  s.P.setZero();
  s.P.topLeftCorner<3, 3>() = attitude_var * Eigen::Matrix3d::Identity();
  s.P.bottomRightCorner<3, 3>() = bias_var * Eigen::Matrix3d::Identity();
  return s;
}

SegmentPair SegmentsOf(const QuatFilterState& upper, const QuatFilterState& fore,
                       const Eigen::Quaterniond& q_upper_sensor,
                       const Eigen::Quaterniond& q_fore_sensor) {
  SegmentPair pair;
  pair.q_world_upper = upper.q_world_sensor * q_upper_sensor.conjugate();
  pair.q_world_fore = fore.q_world_sensor * q_fore_sensor.conjugate();
  return pair;
}

PseudoMeasurementParams Noise(double sigma_rad, bool clamp = true) {
  PseudoMeasurementParams p;
  p.noise_rad = sigma_rad;
  p.clamp_ranges = clamp;
  return p;
}

const Eigen::Quaterniond kIdentity = Eigen::Quaterniond::Identity();

TEST(PseudoMeasurementTest, EqualCovariancesRemoveTheKalmanFraction) {
  // isotropic P: both corrections turn about n̂, which changes carrying and nothing else, exactly
  // (the axis is the forearm's carrying axis), so the linear Kalman fraction is exact.
  constexpr double kP = 0.01;  // rad²
  const double sigma = 2.0 * kDeg;
  const ElbowAngles in = Angles(70.0, 4.0, 20.0);
  const SegmentPair pair = PairFrom(in);
  QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, kP);
  QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, kP);
  const double y = PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(sigma));
  EXPECT_NEAR(y, -in.carrying_rad, kClosedFormTol_rad);
  const double r = sigma * sigma;
  const double expected = in.carrying_rad * r / (2.0 * kP + r);
  const ElbowAngles out = ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor);
  EXPECT_TRUE(AnglesNear(out, Angles(70.0, expected / kDeg, 20.0), kClosedFormTol_rad));
  // equal shares: each segment turned by half the correction.
  EXPECT_NEAR(AngleBetween(upper.q_world_sensor, pair.q_world_upper),
              0.5 * (in.carrying_rad - expected), kClosedFormTol_rad);
  EXPECT_NEAR(AngleBetween(fore.q_world_sensor, pair.q_world_fore),
              0.5 * (in.carrying_rad - expected), kClosedFormTol_rad);
}

TEST(PseudoMeasurementTest, UnequalCovariancesShareByVariance) {
  constexpr double kPu = 0.002, kPf = 0.03;
  const double sigma = 3.0 * kDeg;
  const ElbowAngles in = Angles(100.0, -6.0, -30.0);
  const SegmentPair pair = PairFrom(in);
  QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, kPu);
  QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, kPf);
  PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(sigma));
  const double r = sigma * sigma;
  const double removed = -in.carrying_rad * (kPu + kPf) / (kPu + kPf + r);
  const ElbowAngles out = ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor);
  EXPECT_NEAR(out.carrying_rad, in.carrying_rad + removed, kClosedFormTol_rad);
  EXPECT_NEAR(AngleBetween(upper.q_world_sensor, pair.q_world_upper),
              std::abs(removed) * kPu / (kPu + kPf), kClosedFormTol_rad);
  EXPECT_NEAR(AngleBetween(fore.q_world_sensor, pair.q_world_fore),
              std::abs(removed) * kPf / (kPu + kPf), kClosedFormTol_rad);
}

TEST(PseudoMeasurementTest, HugeNoiseChangesAlmostNothingTinyNoiseEnforcesEq16) {
  const ElbowAngles in = Angles(50.0, 8.0, 10.0);  // outside the 5° band: soft constraint anyway
  const SegmentPair pair = PairFrom(in);
  {
    QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 0.01);
    QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 0.01);
    PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(1e3));
    // fraction removed 2p/(2p + R) = 2e-8
    EXPECT_LT(AngleBetween(upper.q_world_sensor, pair.q_world_upper), 1e-8);
    EXPECT_LT(AngleBetween(fore.q_world_sensor, pair.q_world_fore), 1e-8);
    EXPECT_LT((upper.P.topLeftCorner<3, 3>() - 0.01 * Eigen::Matrix3d::Identity()).norm(), 1e-9);
  }
  {
    QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 0.01);
    QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 0.01);
    constexpr double kSigma_rad = 1e-6;
    PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(kSigma_rad));
    const ElbowAngles out = ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor);
    // what is left is R/(2p + R) = 5e-11 of it
    const double r = kSigma_rad * kSigma_rad;
    EXPECT_NEAR(out.carrying_rad, in.carrying_rad * r / (0.02 + r), kClosedFormTol_rad);
    EXPECT_LT(std::abs(out.carrying_rad), 1e-10);
    EXPECT_TRUE(AnglesNear(out, Angles(50.0, 0.0, 10.0), kAngleTol_rad));
  }
}

TEST(PseudoMeasurementTest, CovarianceShrinksAlongTheAxisAndStaysSymmetricPsd) {
  // a full prior: random SPD 6×6 blocks with attitude-bias correlation.
  std::mt19937 rng(99);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto random_spd = [&](double scale) {
    Eigen::Matrix<double, 6, 6> A;
    for (int i = 0; i < 36; ++i) A.data()[i] = g(rng);
    return Eigen::Matrix<double, 6, 6>(
        scale * (A * A.transpose() / 6.0 + 0.1 * Eigen::Matrix<double, 6, 6>::Identity()));
  };
  const SegmentPair pair = PairFrom(Angles(80.0, 6.0, 40.0));
  QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 0.0);
  QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 0.0);
  upper.P = random_spd(0.01);
  fore.P = random_spd(0.02);
  const QuatFilterState upper0 = upper, fore0 = fore;
  const CarryingMeasurement m = CarryingWithJacobian(pair.q_world_upper, pair.q_world_fore);
  ASSERT_TRUE(m.valid);
  const double sigma = 2.0 * kDeg;
  const double y =
      PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(sigma, false));

  // closed form of the marginal: P_u − P_u Hᵤᵀ Hᵤ P_u / S, with Hᵤ = (d_upper, 0).
  Eigen::Matrix<double, 1, 6> Hu = Eigen::Matrix<double, 1, 6>::Zero(), Hf = Hu;
  Hu.head<3>() = m.d_upper;
  Hf.head<3>() = m.d_fore;
  const double s =
      Hu.dot(upper0.P * Hu.transpose()) + Hf.dot(fore0.P * Hf.transpose()) + sigma * sigma;
  const Eigen::Matrix<double, 6, 1> ku = upper0.P * Hu.transpose() / s;
  const Eigen::Matrix<double, 6, 1> kf = fore0.P * Hf.transpose() / s;
  EXPECT_LT((upper.P - (upper0.P - s * ku * ku.transpose())).norm(), 1e-15);
  EXPECT_LT((fore.P - (fore0.P - s * kf * kf.transpose())).norm(), 1e-15);
  // the bias is corrected through its correlation with the attitude: δb = K_b·y.
  EXPECT_LT((upper.gyr_bias_radps - ku.tail<3>() * y).norm(), 1e-15);
  EXPECT_LT((fore.gyr_bias_radps - kf.tail<3>() * y).norm(), 1e-15);

  for (const QuatFilterState* st : {&upper, &fore}) {
    EXPECT_EQ((st->P - st->P.transpose()).norm(), 0.0);
    EXPECT_EQ(st->P.llt().info(), Eigen::Success);  // positive definite
  }
  EXPECT_LT(upper.P.trace(), upper0.P.trace());
  EXPECT_LT(fore.P.trace(), fore0.P.trace());
  // along the constrained direction the variance drops; perpendicular to it (isotropic part) no
  // gain at all: checked through the closed form above.
}

TEST(PseudoMeasurementTest, MountingRotationsAreHonoured) {
  const Eigen::Quaterniond q_upper_sensor = AxisAngle(25.0 * kDeg, Eigen::Vector3d(1, 2, 3));
  const Eigen::Quaterniond q_fore_sensor = AxisAngle(-30.0 * kDeg, Eigen::Vector3d(-2, 1, 1));
  {
    // eq. (16) holds for the segments, not for the sensors: nothing to do.
    const SegmentPair pair = PairFrom(Angles(60.0, 0.0, 20.0));
    QuatFilterState upper = StateFor(pair.q_world_upper, q_upper_sensor, 0.01);
    QuatFilterState fore = StateFor(pair.q_world_fore, q_fore_sensor, 0.01);
    ASSERT_GT(std::abs(ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor).carrying_rad),
              5.0 * kDeg);  // the sensor pair is far from eq. (16)
    const QuatFilterState upper0 = upper, fore0 = fore;
    const double y =
        PseudoMeasurementUpdate(upper, fore, q_upper_sensor, q_fore_sensor, {}, Noise(2.0 * kDeg));
    EXPECT_LT(std::abs(y), kClosedFormTol_rad);
    EXPECT_LT(AngleBetween(upper.q_world_sensor, upper0.q_world_sensor), kClosedFormTol_rad);
    EXPECT_LT(AngleBetween(fore.q_world_sensor, fore0.q_world_sensor), kClosedFormTol_rad);
  }
  {
    // the segments violate it: corrected by the same fraction as without mounting rotations.
    constexpr double kP = 0.01;
    const double sigma = 2.0 * kDeg;
    const ElbowAngles in = Angles(60.0, 4.0, 20.0);
    const SegmentPair pair = PairFrom(in);
    QuatFilterState upper = StateFor(pair.q_world_upper, q_upper_sensor, kP);
    QuatFilterState fore = StateFor(pair.q_world_fore, q_fore_sensor, kP);
    PseudoMeasurementUpdate(upper, fore, q_upper_sensor, q_fore_sensor, {}, Noise(sigma));
    const double r = sigma * sigma;
    const ElbowAngles out = AnglesOf(SegmentsOf(upper, fore, q_upper_sensor, q_fore_sensor));
    EXPECT_TRUE(AnglesNear(out, Angles(60.0, 4.0 * r / (2.0 * kP + r), 20.0), kClosedFormTol_rad));
  }
}

TEST(PseudoMeasurementTest, RepeatedUpdatesConvergeToTheNominal) {
  ElbowRanges ranges;
  ranges.carrying_nominal_rad = 3.0 * kDeg;
  const SegmentPair pair = PairFrom(Angles(90.0, 12.0, -20.0));
  QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 1e-3);
  QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 1e-3);
  const Eigen::Matrix<double, 6, 6> Q = 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
  double last_error = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 200; ++k) {
    PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, ranges, Noise(2.0 * kDeg));
    const double error =
        std::abs(ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor).carrying_rad -
                 ranges.carrying_nominal_rad);
    EXPECT_LE(error, last_error) << k;
    last_error = error;
    upper.P += Q;  // as the filters' predictions would between samples
    fore.P += Q;
  }
  EXPECT_LT(last_error, 1e-6);
  const ElbowAngles out = ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor);
  EXPECT_NEAR(out.flexion_rad, 90.0 * kDeg, kAngleTol_rad);
  EXPECT_NEAR(out.pronation_rad, -20.0 * kDeg, kAngleTol_rad);
}

TEST(PseudoMeasurementTest, ClampRangesProjectsFlexionAndPronationByVarianceShare) {
  const ElbowAngles in = Angles(150.0, 2.0, 90.0);  // flexion 5°, pronation 5° past their edges
  const SegmentPair pair = PairFrom(in);
  constexpr double kPu = 1e-6, kPf = 1e-2;
  const double sigma = 2.0 * kDeg;
  {
    QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, kPu);
    QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, kPf);
    PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(sigma, true));
    const double r = sigma * sigma;
    const double carrying = in.carrying_rad * r / (kPu + kPf + r);
    const ElbowAngles out = ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor);
    EXPECT_TRUE(AnglesNear(out, Angles(145.0, carrying / kDeg, 85.0), kTargetTol_rad));
    // the upper arm is 10⁴ times surer: it takes about 1e-4 of the turns, the forearm the rest.
    const double upper_turn = AngleBetween(upper.q_world_sensor, pair.q_world_upper);
    const double fore_turn = AngleBetween(fore.q_world_sensor, pair.q_world_fore);
    EXPECT_GT(fore_turn, 5.0 * kDeg);
    EXPECT_LT(upper_turn, 2.0 * (kPu / kPf) * fore_turn);
  }
  {
    QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, kPu);
    QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, kPf);
    PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(sigma, false));
    const ElbowAngles out = ElbowAnglesFrom(upper.q_world_sensor, fore.q_world_sensor);
    EXPECT_NEAR(out.flexion_rad, in.flexion_rad, kAngleTol_rad);
    EXPECT_NEAR(out.pronation_rad, in.pronation_rad, kAngleTol_rad);
  }
}

TEST(PseudoMeasurementTest, SkipsWhatItCannotUse) {
  const SegmentPair pair = PairFrom(Angles(60.0, 4.0, 20.0));
  const auto expect_untouched = [](const QuatFilterState& a, const QuatFilterState& b) {
    EXPECT_EQ(a.q_world_sensor.coeffs(), b.q_world_sensor.coeffs());
    EXPECT_EQ(a.gyr_bias_radps, b.gyr_bias_radps);
    EXPECT_TRUE((a.P.array() == b.P.array() || (a.P.array().isNaN() && b.P.array().isNaN())).all());
  };
  {
    QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 0.01);
    QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 0.01);
    fore.initialised = false;
    const QuatFilterState upper0 = upper, fore0 = fore;
    EXPECT_EQ(PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(0.03)), 0.0);
    expect_untouched(upper, upper0);
    expect_untouched(fore, fore0);
  }
  {
    QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 0.01);
    QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 0.01);
    upper.P(4, 4) = std::numeric_limits<double>::quiet_NaN();
    const QuatFilterState upper0 = upper, fore0 = fore;
    EXPECT_EQ(PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(0.03)), 0.0);
    expect_untouched(upper, upper0);
    expect_untouched(fore, fore0);
  }
  {
    // the forearm along the flexion axis: no axis for carrying to turn about.
    const SegmentPair singular = PairFrom(Angles(30.0, 90.0, 0.0));
    QuatFilterState upper = StateFor(singular.q_world_upper, kIdentity, 0.01);
    QuatFilterState fore = StateFor(singular.q_world_fore, kIdentity, 0.01);
    const QuatFilterState upper0 = upper, fore0 = fore;
    EXPECT_EQ(PseudoMeasurementUpdate(upper, fore, kIdentity, kIdentity, {}, Noise(0.03)), 0.0);
    expect_untouched(upper, upper0);
    expect_untouched(fore, fore0);
  }
}

TEST(PseudoMeasurementTest, PerSampleCallsDoNotAllocate) {
  const SegmentPair pair = PairFrom(Angles(150.0, 7.0, 90.0));  // infeasible in every angle
  QuatFilterState upper = StateFor(pair.q_world_upper, kIdentity, 0.01);
  QuatFilterState fore = StateFor(pair.q_world_fore, kIdentity, 0.02);
  const Eigen::Quaterniond mount = AxisAngle(0.2, Eigen::Vector3d(1, 1, 0));
  const ElbowRanges ranges;
  const PseudoMeasurementParams params;
  const long before = g_allocations;
  const ConstraintCheck check = CheckElbow(pair.q_world_upper, pair.q_world_fore, ranges);
  const SegmentPair projected = ProjectElbow(pair, ranges, 0.3);
  const double y = PseudoMeasurementUpdate(upper, fore, mount, mount, ranges, params);
  EXPECT_EQ(g_allocations - before, 0);
  EXPECT_FALSE(check.feasible());
  EXPECT_TRUE(CheckElbow(projected.q_world_upper, projected.q_world_fore, ranges).feasible());
  EXPECT_NE(y, 0.0);
}

}  // namespace
}  // namespace armsim::tracker
