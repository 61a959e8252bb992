#include "tracker/calib_solvers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "calib_synthetic.h"

namespace armsim::tracker {
namespace {

using calib_synthetic::FibonacciSphere;
using calib_synthetic::MakeTrial;
using calib_synthetic::Measure;
using calib_synthetic::TiltError_rad;
using calib_synthetic::Trial;

constexpr int kSeeds = 20;              // 20 seeds (docs/calibration.md, "Acceptance")
constexpr int kPoses = 30;              // 30 poses
constexpr double kSigma_g = 0.01;       // σ = 0.01 g per pose average
constexpr double kFloorRatio = 1.05;    // held-out std ≤ 1.05 × floor
constexpr double kTiltTol_deg = 0.2;    // tilt error from the calibration
constexpr double kLmExactTol = 1e-9;    // LM on noise-free data: rounding only
constexpr double kAcorExactTol = 1e-5;  // ACOR on noise-free data: stochastic, archive_tol 1e-9

using Solver = std::function<CalibrationResult(const std::vector<Eigen::Vector3d>&, std::uint64_t)>;

template <typename Params, typename Fit>
Solver Bind(Params params, Fit fit) {
  return [params, fit](const std::vector<Eigen::Vector3d>& poses, std::uint64_t seed) {
    return fit(poses, params, seed);
  };
}

LmParams Lm(CalibParameterisation p) {
  LmParams params;
  params.parameterisation = p;
  return params;
}
AcorParams Acor(CalibParameterisation p) {
  AcorParams params;
  params.parameterisation = p;
  return params;
}

// the noise-free round trip: inject K, b → fit → the same CᵀC and b (K only up to a rotation).
void ExpectRoundTrip(const Solver& solve, double tol, const std::string& name) {
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const Trial t = MakeTrial(seed, kPoses, 0.0);
    const CalibrationResult fit = solve(t.fit_poses_g, seed);
    ASSERT_TRUE(fit.status == CalibStatus::kConverged) << name << ": " << fit.message;
    const Eigen::Matrix3d M_fit = fit.calibration.C.transpose() * fit.calibration.C;
    const Eigen::Matrix3d M_true = t.truth.C.transpose() * t.truth.C;
    EXPECT_LT((M_fit - M_true).cwiseAbs().maxCoeff(), tol) << name << " seed " << seed;
    EXPECT_LT((fit.calibration.b_g - t.truth.b_g).cwiseAbs().maxCoeff(), tol)
        << name << " seed " << seed;
    // K itself equals the truth up to a rotation: K_fit = K_true·Q
    const Eigen::Matrix3d Q = t.truth.C * fit.calibration.K;
    EXPECT_LT((Q.transpose() * Q - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 10 * tol);
    EXPECT_NEAR(Q.determinant(), 1.0, 10 * tol);
  }
}

TEST(CalibSolversTest, LmRoundTripRecoversCtCAndBias) {
  ExpectRoundTrip(Bind(Lm(CalibParameterisation::kUpper9), FitLm), kLmExactTol, "lm upper9");
  ExpectRoundTrip(Bind(Lm(CalibParameterisation::kFull12), FitLm), kLmExactTol, "lm full12");
}

TEST(CalibSolversTest, AcorRoundTripRecoversCtCAndBias) {
  ExpectRoundTrip(Bind(Acor(CalibParameterisation::kUpper9), FitAcor), kAcorExactTol,
                  "acor upper9");
}

// The acceptance targets: held-out std ≤ 1.05 × floor and tilt ≤ 0.2° on every one of 20 seeds with
// 30 poses at σ = 0.01 g. No estimator can meet them: a least-squares fit of p = 9 parameters on N
// poses leaves a held-out variance σ²(1 + p/N) on average, so std/floor ≈ √(1 + 9/30) = 1.14, and
// the parameter errors (≈ σ/√N per entry) tilt the corrected vector by ≈ 0.7° (median). What is
// tested instead (docs/calibration.md, "Acceptance"):
// 1. 30 poses, σ = 0.01 g: the median ratio sits at the least-squares expectation, and ACOR reaches
//    the same optimum as LM seed by seed;
// 2. the target bounds where statistics allow them: 200 poses (ratio), σ = 0.002 g (tilt).
struct Figures {
  std::vector<double> ratio, tilt_deg;
  std::vector<CalibrationResult> results;
};

Figures Collect(const Solver& solve, int poses, double sigma_g) {
  Figures out;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const Trial t = MakeTrial(static_cast<std::uint64_t>(seed), poses, sigma_g);
    CalibrationResult fit = solve(t.fit_poses_g, static_cast<std::uint64_t>(seed));
    EXPECT_EQ(fit.status, CalibStatus::kConverged) << "seed " << seed << ": " << fit.message;
    out.ratio.push_back(ComputeMagnitudeStats(t.held_out_g, fit.calibration).std / t.floor_std_g);
    out.tilt_deg.push_back(TiltError_rad(fit.calibration, t.truth) * 180.0 / M_PI);
    out.results.push_back(std::move(fit));
  }
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
}
double Worst(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

constexpr double kMedianBand = 0.05;          // median of 20 seeds within 5 % of √(1 + 9/N)
constexpr double kWorstRatio30 = 1.40;        // measured worst 1.32 (seeds 1–20)
constexpr double kWorstTilt30_deg = 1.2;      // measured worst 1.10° at σ = 0.01 g
constexpr double kSameOptimum = 1e-3;         // ACOR vs LM, relative ratio difference per seed
constexpr double kSameTilt_deg = 0.01;        // ACOR vs LM, tilt difference per seed
constexpr double kSmallSigma_g = 0.002;       // σ at which the 0.2° tilt bound is attainable
constexpr int kManyPoses = 200;               // N at which the 1.05 median is attainable
constexpr double kWorstRatio200 = 1.10;       // measured worst 1.069 at 200 poses
constexpr double kWorstTiltSmall_deg = 0.25;  // measured worst 0.219° at σ = 0.002 g

TEST(CalibSolversTest, LmAndAcorSitAtTheLeastSquaresExpectationOnTwentySeeds) {
  const double expected = std::sqrt(1.0 + 9.0 / kPoses);
  const Figures lm9 = Collect(Bind(Lm(CalibParameterisation::kUpper9), FitLm), kPoses, kSigma_g);
  const Figures lm12 = Collect(Bind(Lm(CalibParameterisation::kFull12), FitLm), kPoses, kSigma_g);
  const Figures acor9 =
      Collect(Bind(Acor(CalibParameterisation::kUpper9), FitAcor), kPoses, kSigma_g);
  const Figures acor12 =
      Collect(Bind(Acor(CalibParameterisation::kFull12), FitAcor), kPoses, kSigma_g);
  for (const Figures* f : {&lm9, &lm12, &acor9, &acor12}) {
    EXPECT_NEAR(Median(f->ratio), expected, kMedianBand * expected);
    EXPECT_LE(Worst(f->ratio), kWorstRatio30);
    EXPECT_LE(Worst(f->tilt_deg), kWorstTilt30_deg);
  }
  for (int i = 0; i < kSeeds; ++i) {
    for (const Figures* f : {&lm12, &acor9, &acor12}) {
      EXPECT_NEAR(f->ratio[i], lm9.ratio[i], kSameOptimum * lm9.ratio[i]) << "seed " << i + 1;
      EXPECT_NEAR(f->tilt_deg[i], lm9.tilt_deg[i], kSameTilt_deg) << "seed " << i + 1;
    }
  }
}

TEST(CalibSolversTest, TargetBoundsHoldWhereStatisticsAllow) {
  for (const Solver& solve : {Bind(Lm(CalibParameterisation::kUpper9), FitLm),
                              Bind(Acor(CalibParameterisation::kUpper9), FitAcor)}) {
    const Figures many = Collect(solve, kManyPoses, kSigma_g);
    EXPECT_LE(Median(many.ratio), kFloorRatio);
    EXPECT_LE(Worst(many.ratio), kWorstRatio200);
    const Figures quiet = Collect(solve, kPoses, kSmallSigma_g);
    EXPECT_LE(Median(quiet.tilt_deg), kTiltTol_deg);
    EXPECT_LE(Worst(quiet.tilt_deg), kWorstTiltSmall_deg);
  }
}

// aco_paper: no accuracy bound is claimed; it must report how it stopped, and be deterministic
TEST(CalibSolversTest, AcoPaperReportsTerminationAndIsDeterministic) {
  const Trial t = MakeTrial(5, kPoses, kSigma_g);
  const AcoPaperParams params;
  const CalibrationResult a = FitAcoPaper(t.fit_poses_g, params, 42);
  const CalibrationResult b = FitAcoPaper(t.fit_poses_g, params, 42);
  EXPECT_TRUE(a.status == CalibStatus::kStalled || a.status == CalibStatus::kIterationCap ||
              a.status == CalibStatus::kConverged)
      << a.message;
  EXPECT_FALSE(a.message.empty());
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_GT(a.iterations, 0);
  EXPECT_EQ(a.evaluations, static_cast<long>(params.n_ants) * (a.iterations + 1));
  // it does calibrate, if loosely: better than the raw sensor on held-out poses
  const double raw = ComputeMagnitudeStats(t.held_out_g).std;
  EXPECT_LT(ComputeMagnitudeStats(t.held_out_g, a.calibration).std, raw);
}

// with eq. (4) as printed, the ant colony runs to the edge of its search box and says so
TEST(CalibSolversTest, AcoPaperWithSignedObjectiveDiverges) {
  const Trial t = MakeTrial(6, kPoses, kSigma_g);
  AcoPaperParams params;
  params.objective = CalibObjective::kSigned;
  const CalibrationResult fit = FitAcoPaper(t.fit_poses_g, params, 7);
  EXPECT_EQ(fit.status, CalibStatus::kDiverged) << fit.message;
  EXPECT_NE(fit.message.find("boundary"), std::string::npos) << fit.message;
  EXPECT_LT(fit.objective, -0.1);  // far below the truth's ≈ 0: it is rewarded for |a| > 1
  EXPECT_GT(ComputeMagnitudeStats(t.fit_poses_g, fit.calibration).mean, 1.1);
  AcorParams acor;
  acor.objective = CalibObjective::kSigned;
  EXPECT_EQ(FitAcor(t.fit_poses_g, acor, 7).status, CalibStatus::kDiverged);
}

TEST(CalibSolversTest, DegenerateDataIsIllConditionedForEverySolver) {
  const Trial t = MakeTrial(9, kPoses, kSigma_g);
  std::vector<Eigen::Vector3d> eight(t.fit_poses_g.begin(), t.fit_poses_g.begin() + 8);
  for (int rep = 0; rep < 3; ++rep) eight.insert(eight.end(), eight.begin(), eight.begin() + 8);
  std::vector<Eigen::Vector3d> one(10, t.fit_poses_g[0]);
  std::vector<Eigen::Vector3d> ring_dirs;
  for (int i = 0; i < 30; ++i) {
    ring_dirs.emplace_back(std::cos(0.2 * i), std::sin(0.2 * i), 0.0);
  }
  std::vector<Eigen::Vector3d> ring = Measure(t.truth, ring_dirs, kSigma_g, 10);
  for (const std::vector<Eigen::Vector3d>* set : {&one, &eight, &ring}) {
    for (const CalibrationResult& r :
         std::vector<CalibrationResult>{FitLm(*set), FitAcor(*set), FitAcoPaper(*set)}) {
      EXPECT_EQ(r.status, CalibStatus::kIllConditioned) << r.message;
      EXPECT_FALSE(r.message.empty());
    }
  }
}

TEST(CalibSolversTest, SolversAreDeterministicForASeed) {
  const Trial t = MakeTrial(11, kPoses, kSigma_g);
  EXPECT_EQ(FitAcor(t.fit_poses_g, {}, 3).x, FitAcor(t.fit_poses_g, {}, 3).x);
  EXPECT_NE(FitAcor(t.fit_poses_g, {}, 3).x, FitAcor(t.fit_poses_g, {}, 4).x);
  EXPECT_EQ(FitLm(t.fit_poses_g).x, FitLm(t.fit_poses_g).x);
}

template <typename Params>
void ExpectThrowNaming(const Params& params, const std::string& field) {
  try {
    params.Validate();
    FAIL() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(CalibSolversTest, ParamsValidateNamesTheField) {
  LmParams lm;
  lm.max_iterations = 0;
  ExpectThrowNaming(lm, "max_iterations");
  AcorParams acor;
  acor.xi = -1.0;
  ExpectThrowNaming(acor, "xi");
  acor = {};
  acor.box.bias_halfwidth_g = 0.0;
  ExpectThrowNaming(acor, "bias_halfwidth_g");
  AcoPaperParams aco;
  aco.rho = 1.5;
  ExpectThrowNaming(aco, "rho");
  aco = {};
  aco.n_ants = 1;
  ExpectThrowNaming(aco, "n_ants");
  EXPECT_THROW(FitAcoPaper(MakeTrial(1).fit_poses_g, aco, 0), std::invalid_argument);
}

}  // namespace
}  // namespace armsim::tracker
