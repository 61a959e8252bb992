#include "tracker/accel_calibration.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "calib_synthetic.h"

namespace armsim::tracker {
namespace {

using calib_synthetic::DrawTruth;
using calib_synthetic::FibonacciSphere;
using calib_synthetic::Measure;

constexpr double kExactTol = 1e-12;      // closed-form algebra on O(1) numbers
constexpr double kJacobianTol = 1e-6;    // central differences, h = 1e-6
constexpr double kNullTol = 1e-10;       // singular value counted as zero, relative to the largest
constexpr double kIdentifiedTol = 1e-3;  // the 9 identifiable directions are well above this

::testing::AssertionResult MatrixNear(const Eigen::MatrixXd& actual,
                                      const Eigen::MatrixXd& expected, double tol) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure() << "shape differs";
  }
  for (Eigen::Index r = 0; r < actual.rows(); ++r) {
    for (Eigen::Index c = 0; c < actual.cols(); ++c) {
      if (!(std::abs(actual(r, c) - expected(r, c)) <= tol)) {
        return ::testing::AssertionFailure() << "entry (" << r << "," << c << "): " << actual(r, c)
                                             << " vs " << expected(r, c) << " (tol " << tol << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(AccelCalibrationTest, TruthCorrectsNoiseFreePosesToOneG) {
  const AccelCalibration truth = DrawTruth(1);
  const auto poses = Measure(truth, FibonacciSphere(30), 0.0, 2);
  const MagnitudeStats s = ComputeMagnitudeStats(poses, truth);
  EXPECT_NEAR(s.mean, 1.0, kExactTol);
  EXPECT_NEAR(s.std, 0.0, kExactTol);
  const MagnitudeStats raw = ComputeMagnitudeStats(poses);
  EXPECT_GT(raw.std, 0.01);  // the raw sensor is visibly off
}

TEST(AccelCalibrationTest, ParameterRoundTrip) {
  const AccelCalibration truth = DrawTruth(3);
  const Eigen::VectorXd x12 = ToParameters(CalibParameterisation::kFull12, truth);
  ASSERT_EQ(x12.size(), 12);
  const AccelCalibration back12 = FromParameters(CalibParameterisation::kFull12, x12);
  EXPECT_TRUE(MatrixNear(back12.K, truth.K, kExactTol));
  EXPECT_TRUE(MatrixNear(back12.b_g, truth.b_g, kExactTol));
  // upper9 keeps CᵀC and b, drops the rotation
  const Eigen::VectorXd x9 = ToParameters(CalibParameterisation::kUpper9, truth);
  ASSERT_EQ(x9.size(), 9);
  const AccelCalibration back9 = FromParameters(CalibParameterisation::kUpper9, x9);
  EXPECT_TRUE(MatrixNear(back9.C.transpose() * back9.C, truth.C.transpose() * truth.C, kExactTol));
  EXPECT_TRUE(MatrixNear(back9.b_g, truth.b_g, kExactTol));
  EXPECT_EQ(back9.C(1, 0), 0.0);
  EXPECT_EQ(back9.C(2, 0), 0.0);
  EXPECT_EQ(back9.C(2, 1), 0.0);
  EXPECT_TRUE(MatrixNear(back9.K * back9.C, Eigen::Matrix3d::Identity(), kExactTol));
  EXPECT_THROW(FromParameters(CalibParameterisation::kUpper9, x12), std::invalid_argument);
}

TEST(AccelCalibrationTest, ObjectivesAtTruthAndKnownValues) {
  const AccelCalibration truth = DrawTruth(4);
  const Eigen::Matrix3Xd poses = PackPoses(Measure(truth, FibonacciSphere(20), 0.0, 5));
  for (CalibObjective o :
       {CalibObjective::kSigned, CalibObjective::kAbs, CalibObjective::kSquared}) {
    EXPECT_NEAR(EvaluateObjective(o, truth, poses), 0.0, kExactTol) << ToString(o);
  }
  // scale the correction by 1.1: every |a| = 1.1, r = −0.1
  const AccelCalibration big = AccelCalibration::FromC(1.1 * truth.C, truth.b_g);
  EXPECT_NEAR(EvaluateObjective(CalibObjective::kSigned, big, poses), -0.1, kExactTol);
  EXPECT_NEAR(EvaluateObjective(CalibObjective::kAbs, big, poses), 0.1, kExactTol);
  EXPECT_NEAR(EvaluateObjective(CalibObjective::kSquared, big, poses), 0.01, kExactTol);
}

// eq. (4) as printed is a signed mean: blowing up the correction drives it to −∞, far below the
// value at the truth (0). A minimiser of it never stops at the right answer.
TEST(AccelCalibrationTest, SignedObjectiveDivergesToMinusInfinity) {
  const AccelCalibration truth = DrawTruth(6);
  const Eigen::Matrix3Xd poses = PackPoses(Measure(truth, FibonacciSphere(30), 0.01, 7));
  double previous = EvaluateObjective(CalibObjective::kSigned, truth, poses);
  for (double s : {2.0, 10.0, 1e3, 1e6, 1e9}) {
    const AccelCalibration scaled = AccelCalibration::FromC(s * truth.C, truth.b_g);
    const double signed_value = EvaluateObjective(CalibObjective::kSigned, scaled, poses);
    EXPECT_LT(signed_value, previous) << "scale " << s;
    EXPECT_LT(signed_value, 1.0 - 0.9 * s) << "scale " << s;  // ≈ 1 − s·mean|a|
    // the bounded objectives grow instead
    EXPECT_GT(EvaluateObjective(CalibObjective::kAbs, scaled, poses),
              EvaluateObjective(CalibObjective::kAbs, truth, poses));
    previous = signed_value;
  }
  // the same happens in the paper's 12 numbers: K → 0 makes |K⁻¹(a_m − b)| → ∞
  const AccelCalibration tiny = AccelCalibration::FromK(1e-6 * truth.K, truth.b_g);
  EXPECT_LT(EvaluateObjective(CalibObjective::kSigned, tiny, poses), -1e5);
}

TEST(AccelCalibrationTest, AnalyticJacobianMatchesFiniteDifferences) {
  const AccelCalibration truth = DrawTruth(8);
  const Eigen::Matrix3Xd poses = PackPoses(Measure(truth, FibonacciSphere(15), 0.01, 9));
  // evaluate away from the optimum so no term vanishes
  const AccelCalibration off =
      AccelCalibration::FromK(truth.K * 1.02 + 0.01 * Eigen::Matrix3d::Ones(), truth.b_g * 0.9);
  for (CalibParameterisation p : {CalibParameterisation::kFull12, CalibParameterisation::kUpper9}) {
    const Eigen::VectorXd x = ToParameters(p, off);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    MagnitudeResiduals(p, x, poses, &r, &J);
    constexpr double kH = 1e-6;
    Eigen::MatrixXd Jn(J.rows(), J.cols());
    for (int j = 0; j < x.size(); ++j) {
      Eigen::VectorXd xp = x, xm = x, rp, rm;
      xp[j] += kH;
      xm[j] -= kH;
      MagnitudeResiduals(p, xp, poses, &rp, nullptr);
      MagnitudeResiduals(p, xm, poses, &rm, nullptr);
      Jn.col(j) = (rp - rm) / (2.0 * kH);
    }
    EXPECT_TRUE(MatrixNear(J, Jn, kJacobianTol)) << ToString(p);
  }
}

// K → K·Q leaves every magnitude unchanged: the 12-parameter Jacobian has exactly 3 null
// directions (the rotations), the other 9 are identified. The 9-parameter form has none.
TEST(AccelCalibrationTest, Full12JacobianHasExactlyThreeNullDirectionsAtOptimum) {
  const AccelCalibration truth = DrawTruth(10);
  const Eigen::Matrix3Xd poses = PackPoses(Measure(truth, FibonacciSphere(30), 0.0, 11));
  for (CalibParameterisation p : {CalibParameterisation::kFull12, CalibParameterisation::kUpper9}) {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    MagnitudeResiduals(p, ToParameters(p, truth), poses, &r, &J);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), kExactTol);  // at the optimum
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
    int null = 0, identified = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) {
      if (sv[i] <= kNullTol * sv[0]) ++null;
      if (sv[i] >= kIdentifiedTol * sv[0]) ++identified;
    }
    if (p == CalibParameterisation::kFull12) {
      EXPECT_EQ(null, 3) << "singular values " << sv.transpose();
      EXPECT_EQ(identified, 9) << "singular values " << sv.transpose();
      // and the null space is K·S, S skew: check one explicitly
      Eigen::Matrix3d S;
      S << 0, -0.3, 0.2, 0.3, 0, -0.1, -0.2, 0.1, 0;
      const Eigen::Matrix3d dK = truth.K * S;
      Eigen::VectorXd dx = Eigen::VectorXd::Zero(12);
      for (int i = 0; i < 9; ++i) dx[i] = dK(i / 3, i % 3);
      EXPECT_LT((J * dx).norm(), kNullTol * dx.norm() * sv[0]);
    } else {
      EXPECT_EQ(null, 0) << "singular values " << sv.transpose();
      EXPECT_EQ(identified, 9) << "singular values " << sv.transpose();
    }
  }
}

TEST(AccelCalibrationTest, LinearEllipsoidFitIsExactOnNoiseFreeData) {
  const AccelCalibration truth = DrawTruth(12);
  const auto poses = Measure(truth, FibonacciSphere(30), 0.0, 13);
  const CalibrationResult fit = FitEllipsoidLinear(poses);
  ASSERT_EQ(fit.status, CalibStatus::kConverged) << fit.message;
  constexpr double kFitTol = 1e-9;  // least squares on an exact quadric, 30×9 QR
  EXPECT_TRUE(MatrixNear(fit.calibration.C.transpose() * fit.calibration.C,
                         truth.C.transpose() * truth.C, kFitTol));
  EXPECT_TRUE(MatrixNear(fit.calibration.b_g, truth.b_g, kFitTol));
  EXPECT_TRUE(
      MatrixNear(fit.calibration.K * fit.calibration.C, Eigen::Matrix3d::Identity(), kExactTol));
}

// degenerate pose sets: ill_conditioned with a message, never a number
TEST(AccelCalibrationTest, DegeneratePoseSetsAreIllConditioned) {
  const AccelCalibration truth = DrawTruth(14);
  const CalibDataCheckParams params;
  // one pose, repeated
  const auto one =
      Measure(truth, std::vector<Eigen::Vector3d>(30, Eigen::Vector3d::UnitZ()), 0.01, 15);
  // eight distinct poses, each held several times
  std::vector<Eigen::Vector3d> eight_dirs;
  for (int rep = 0; rep < 4; ++rep) {
    for (const auto& d : FibonacciSphere(8)) eight_dirs.push_back(d);
  }
  const auto eight = Measure(truth, eight_dirs, 0.01, 16);
  // all poses in a plane: turned about the sensor's y axis only
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 30; ++i) {
    const double t = 2.0 * M_PI * i / 30;
    ring.emplace_back(std::cos(t), 0.0, std::sin(t));
  }
  const auto planar = Measure(truth, ring, 0.01, 17);
  for (const auto* set : {&one, &eight, &planar}) {
    const CalibDataCheck check = CheckPoseSet(PackPoses(*set), params);
    EXPECT_FALSE(check.ok);
    EXPECT_FALSE(check.message.empty());
    const CalibrationResult fit = FitEllipsoidLinear(*set);
    EXPECT_EQ(fit.status, CalibStatus::kIllConditioned) << fit.message;
    EXPECT_FALSE(fit.message.empty());
  }
  EXPECT_NE(CheckPoseSet(PackPoses(one), params).message.find("distinct"), std::string::npos);
  EXPECT_NE(CheckPoseSet(PackPoses(eight), params).message.find("distinct"), std::string::npos);
  EXPECT_NE(CheckPoseSet(PackPoses(planar), params).message.find("plane"), std::string::npos);
  // and each says which orientation it misses most: opposite the one pose, off the ring's plane
  auto hint = [&](const std::vector<Eigen::Vector3d>& set) {
    const std::string m = CheckPoseSet(PackPoses(set), params).message;
    const std::size_t at = m.find("misses most: the accelerometer reading +1 g along (");
    EXPECT_NE(at, std::string::npos) << m;
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    if (at != std::string::npos)
      std::sscanf(m.c_str() + m.find('(', at) + 1, "%lf, %lf, %lf", &d.x(), &d.y(), &d.z());
    return d;
  };
  EXPECT_LT(hint(one).z(), -0.95);
  EXPECT_GT(std::abs(hint(planar).y()), 0.95);
  EXPECT_GT(hint(eight).norm(), 0.99);
  EXPECT_EQ(FitEllipsoidLinear({}).status, CalibStatus::kIllConditioned);
  // a good set passes
  const auto good = Measure(truth, FibonacciSphere(30), 0.01, 18);
  const CalibDataCheck ok = CheckPoseSet(PackPoses(good), params);
  EXPECT_TRUE(ok.ok) << ok.message;
  EXPECT_EQ(ok.distinct_poses, 30);
}

TEST(AccelCalibrationTest, DataCheckParamsValidateNamesTheField) {
  CalibDataCheckParams p;
  p.min_distinct_poses = 3;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_distinct_poses"), std::string::npos);
  }
}

TEST(AccelCalibrationTest, NamesOfEnums) {
  EXPECT_STREQ(ToString(CalibStatus::kIllConditioned), "ill_conditioned");
  EXPECT_STREQ(ToString(CalibStatus::kIterationCap), "iteration_cap");
  EXPECT_STREQ(ToString(CalibObjective::kSigned), "signed");
  EXPECT_STREQ(ToString(CalibParameterisation::kFull12), "full12");
  EXPECT_EQ(ParameterCount(CalibParameterisation::kUpper9), 9);
}

}  // namespace
}  // namespace armsim::tracker
