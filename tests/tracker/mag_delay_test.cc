// The magnetometer's lag behind the gyro (tracker/mag_delay.h), estimated from the field's turn:
// a sensor turning about a tilted axis with its field sampled δ late gives δ back; no lag gives
// 0; a still sensor or unusable samples leave the prior's 0; time reversed flips the sign.
#include "tracker/mag_delay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

const Eigen::Vector3d kFieldWorld_uT(16.0, 1.0, 41.0);  // NED, dip ≈ 69° (BROAD's lab)

// a sensor swinging about a tilted axis, θ(t) = 1.2·sin(2π·0.7·t) + 0.4·t (rad)
struct Swing {
  Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  Eigen::Quaterniond q0 = QuatFromRotationVector(Eigen::Vector3d(0.2, -0.4, 1.0));
  double theta(double t) const { return 1.2 * std::sin(2 * M_PI * 0.7 * t) + 0.4 * t; }
  double rate(double t) const { return 1.2 * 2 * M_PI * 0.7 * std::cos(2 * M_PI * 0.7 * t) + 0.4; }
  Eigen::Quaterniond q(double t) const { return q0 * QuatFromRotationVector(axis * theta(t)); }
  Eigen::Vector3d field(double t) const { return q(t).conjugate() * kFieldWorld_uT; }
};

// feeds `seconds` at `rate_hz` with the field sampled `delay_s` late, plus white noise
MagDelayEstimator Feed(double delay_s, double noise_uT, double seconds, double rate_hz,
                       bool usable = true, bool still = false) {
  const Swing s;
  MagDelayEstimator e;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, noise_uT);
  const double dt = 1.0 / rate_hz;
  for (int k = 0; k * dt <= seconds; ++k) {
    const double t = still ? 0.0 : k * dt;
    const Eigen::Vector3d m =
        s.field(t - (still ? 0.0 : delay_s)) + Eigen::Vector3d(n(rng), n(rng), n(rng));
    e.Add(s.q(t), m, still ? Eigen::Vector3d::Zero() : Eigen::Vector3d(s.axis * s.rate(t)), k * dt,
          dt, usable, {});
  }
  return e;
}

TEST(MagDelayEstimator, FindsTheFieldsLag) {
  for (const double rate_hz : {100.0, 285.7}) {
    for (const double delay_s : {0.004, 0.0105, 0.025}) {
      const MagDelayEstimator e = Feed(delay_s, 0.5, 60.0, rate_hz);
      // first order in δ·|ω| (this swing peaks at 5.7 rad/s): up to 10 % low at the longest lag
      EXPECT_NEAR(e.delay_s(), delay_s, 5e-4 + 0.1 * delay_s) << rate_hz << " Hz, " << delay_s;
      EXPECT_LT(e.sd_s(), 1e-3);
    }
  }
}

TEST(MagDelayEstimator, NoLagGivesZero) {
  const MagDelayEstimator e = Feed(0.0, 0.5, 60.0, 100.0);
  EXPECT_NEAR(e.delay_s(), 0.0, 5e-4);
}

TEST(MagDelayEstimator, NoEvidenceLeavesThePriorsZero) {
  EXPECT_EQ(Feed(0.01, 0.5, 30.0, 100.0, /*usable=*/false).delay_s(), 0.0);
  // still: the field does not turn, the residual is noise alone, and the prior keeps δ ≈ 0
  EXPECT_NEAR(Feed(0.01, 0.5, 30.0, 100.0, true, /*still=*/true).delay_s(), 0.0, 1e-4);
}

TEST(MagDelayEstimator, ReverseTimeFlipsTheSignAndResetForgets) {
  MagDelayEstimator e = Feed(0.01, 0.5, 30.0, 100.0);
  const double d = e.delay_s();
  e.ReverseTime();
  EXPECT_EQ(e.delay_s(), -d);
  e.Reset();
  EXPECT_EQ(e.delay_s(), 0.0);
  EXPECT_EQ(e.sd_s(), 0.0);
}

}  // namespace
}  // namespace armsim::tracker
