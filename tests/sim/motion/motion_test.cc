#include "sim/motion/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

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

// a sampled trajectory on uneven knots: through every knot (at the warped time), derivatives
// consistent with its values, at rest with zero acceleration at both ends, and continuous in
// acceleration where the ramps join the constant-speed part
TEST(SampledTrajectoryMotion, ThroughTheKnotsAndAtRestAtBothEnds) {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> knots;
  for (int i = 0; i <= 60; ++i) {
    const double ti = 0.05 * i + 0.01 * std::sin(1.3 * i);  // uneven spacing
    t.push_back(2.0 + ti);                                  // file time need not start at 0
    Eigen::VectorXd k(2);
    k << std::sin(1.7 * ti), 0.3 * std::cos(0.9 * ti);
    knots.push_back(k);
  }
  const double speed = 1.5, ramp = 0.4;
  SampledTrajectoryMotion m(t, knots, speed, ramp);
  const double length = (t.back() - t.front()) / speed;
  EXPECT_DOUBLE_EQ(m.duration_s(), length + ramp);
  // in the constant-speed part, u = u₀ + speed·(ramp/2 + (τ − ramp)): knot i is at τ_i
  double q[2], qd[2], qdd[2];
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double tau = (t[i] - t.front()) / speed - 0.5 * ramp + ramp;
    if (tau < ramp || tau > m.duration_s() - ramp) continue;
    m.Evaluate(tau, q, qd, qdd);
    EXPECT_NEAR(q[0], knots[i][0], 1e-12) << "knot " << i;
    EXPECT_NEAR(q[1], knots[i][1], 1e-12) << "knot " << i;
  }
  for (double at : {0.0, m.duration_s()}) {
    m.Evaluate(at, q, qd, qdd);
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(qd[j], 0.0);
      EXPECT_EQ(qdd[j], 0.0);
    }
  }
  m.Evaluate(0.0, q, qd, qdd);
  EXPECT_NEAR(q[0], knots.front()[0], 1e-12);
  m.Evaluate(m.duration_s(), q, qd, qdd);
  EXPECT_NEAR(q[1], knots.back()[1], 1e-12);
  for (double at : {0.1, 0.39, 0.41, 1.0, 1.234, m.duration_s() - 0.41, m.duration_s() - 0.2})
    ExpectDerivativesConsistent(m, at);
  // acceleration continuous across the ramp joins (and a knot)
  for (double join : {ramp, m.duration_s() - ramp, (t[30] - t[0]) / speed + 0.5 * ramp}) {
    double a0[2], a1[2];
    m.Evaluate(join - 1e-9, q, qd, a0);
    m.Evaluate(join + 1e-9, q, qd, a1);
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(a0[j], a1[j], 1e-5) << "join " << join;
  }
}

TEST(SampledTrajectoryMotion, RejectsBadKnotsAndRamps) {
  const Eigen::VectorXd k = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(SampledTrajectoryMotion({0.0}, {k}, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(SampledTrajectoryMotion({0.0, 0.0}, {k, k}, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(SampledTrajectoryMotion({0.0, 1.0}, {k, k}, 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(SampledTrajectoryMotion({0.0, 1.0}, {k, k}, 0.0, 0.1), std::invalid_argument);
}

TEST(SequenceMotion, PartsFollowEachOther) {
  const Eigen::VectorXd a = Eigen::VectorXd::Zero(1), b = Eigen::VectorXd::Ones(1);
  std::vector<std::unique_ptr<Motion>> parts;
  parts.push_back(std::make_unique<MinimumJerkMotion>(std::vector<Waypoint>{{0.0, a}, {1.0, b}}));
  parts.push_back(std::make_unique<MinimumJerkMotion>(std::vector<Waypoint>{{0.0, b}, {2.0, a}}));
  const SequenceMotion m(std::move(parts));
  EXPECT_DOUBLE_EQ(m.duration_s(), 3.0);
  double q, qd, qdd;
  m.Evaluate(1.0, &q, &qd, &qdd);
  EXPECT_NEAR(q, 1.0, 1e-12);
  m.Evaluate(2.0, &q, &qd, &qdd);  // half way back
  EXPECT_NEAR(q, 0.5, 1e-12);
  m.Evaluate(5.0, &q, &qd, &qdd);  // after the end: the last pose, at rest
  EXPECT_NEAR(q, 0.0, 1e-12);
  EXPECT_EQ(qd, 0.0);
}

}  // namespace
}  // namespace armsim::sim
