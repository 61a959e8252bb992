#include "sim/motion/motion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armsim::sim {
namespace {

// central differences of a C² trajectory: error O(h²) ≈ 1e-8 at h = 1e-4 for these amplitudes
constexpr double kFdStep_s = 1e-4;
constexpr double kFdTol = 1e-6;

void ExpectDerivativesConsistent(const Motion& m, double t) {
  const int n = m.dof();
  std::vector<double> q(n), qd(n), qdd(n), qa(n), qda(n), qdda(n), qb(n), qdb(n), qddb(n);
  m.Evaluate(t, q.data(), qd.data(), qdd.data());
  m.Evaluate(t - kFdStep_s, qa.data(), qda.data(), qdda.data());
  m.Evaluate(t + kFdStep_s, qb.data(), qdb.data(), qddb.data());
  for (int j = 0; j < n; ++j) {
    EXPECT_NEAR((qb[j] - qa[j]) / (2 * kFdStep_s), qd[j], kFdTol) << "joint " << j << " t " << t;
    EXPECT_NEAR((qdb[j] - qda[j]) / (2 * kFdStep_s), qdd[j], 1e-4) << "joint " << j << " t " << t;
  }
}

TEST(MinimumJerkBlend, ClosedForm) {
  EXPECT_DOUBLE_EQ(MinimumJerkBlend(0.0).s, 0.0);
  EXPECT_DOUBLE_EQ(MinimumJerkBlend(1.0).s, 1.0);
  EXPECT_DOUBLE_EQ(MinimumJerkBlend(0.5).s, 0.5);
  EXPECT_DOUBLE_EQ(MinimumJerkBlend(0.5).ds, 1.875);  // peak speed 15/8 of the mean
  EXPECT_DOUBLE_EQ(MinimumJerkBlend(0.0).ds, 0.0);
  EXPECT_DOUBLE_EQ(MinimumJerkBlend(1.0).dds, 0.0);
}

TEST(MinimumJerkMotion, RestToRestThroughWaypoints) {
  Eigen::VectorXd a(2), b(2);
  a << 0.0, 1.0;
  b << 1.5, -0.5;
  MinimumJerkMotion m({{0.0, a}, {1.0, a}, {3.0, b}});
  EXPECT_DOUBLE_EQ(m.duration_s(), 3.0);
  double q[2], qd[2], qdd[2];
  m.Evaluate(3.0, q, qd, qdd);
  EXPECT_DOUBLE_EQ(q[0], 1.5);
  EXPECT_DOUBLE_EQ(qd[0], 0.0);
  m.Evaluate(2.0, q, qd, qdd);  // midpoint of the move
  EXPECT_NEAR(q[0], 0.75, 1e-15);
  EXPECT_NEAR(qd[1], -1.5 * 1.875 / 2.0, 1e-15);
  m.Evaluate(10.0, q, qd, qdd);  // after the end: held at rest
  EXPECT_DOUBLE_EQ(q[1], -0.5);
  EXPECT_DOUBLE_EQ(qdd[1], 0.0);
  for (double t : {1.2, 1.7, 2.3, 2.9}) ExpectDerivativesConsistent(m, t);
}

TEST(MinimumJerkMotion, RejectsBadWaypoints) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(MinimumJerkMotion({}), std::invalid_argument);
  EXPECT_THROW(MinimumJerkMotion({{0.0, a}, {0.0, a}}), std::invalid_argument);
}

TEST(SplineMotion, InterpolatesKnotsWithConsistentDerivatives) {
  std::vector<Eigen::VectorXd> knots;
  const double dt = 0.05;
  for (int i = 0; i <= 40; ++i) {
    Eigen::VectorXd k(1);
    k << std::sin(0.5 * i * dt) * (1.0 - std::cos(2.0 * 3.14159265 * i / 40.0));
    knots.push_back(k);
  }
  SplineMotion m(knots, dt, 0.5, 0.25);
  EXPECT_DOUBLE_EQ(m.duration_s(), 0.5 + 2.0 + 0.25);
  double q, qd, qdd;
  for (int i = 0; i <= 40; i += 7) {
    m.Evaluate(0.5 + i * dt, &q, &qd, &qdd);
    EXPECT_NEAR(q, knots[i][0], 1e-12) << "knot " << i;
  }
  m.Evaluate(0.5 + 1e-12, &q, &qd, &qdd);  // clamped: at rest where the holds join
  EXPECT_NEAR(qd, 0.0, 1e-9);
  for (double t : {0.61, 1.0, 1.333, 2.2}) ExpectDerivativesConsistent(m, t);
}

}  // namespace
}  // namespace armsim::sim
