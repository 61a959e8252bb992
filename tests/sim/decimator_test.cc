#include "sim/decimator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPassbandTol = 2e-4;   // Blackman-windowed sinc ripple below 0.2·f_out
constexpr double kStopbandGain = 2e-4;  // ≥ 0.6·f_out: aliases fall into the output band

TEST(Decimator, PassbandAndStopband) {
  for (double f_out : {25.0, 100.0, 200.0}) {
    const Decimator d(1000.0, f_out);
    EXPECT_EQ(d.factor(), static_cast<int>(1000.0 / f_out));
    EXPECT_NEAR(d.GainAt(0.0), 1.0, 1e-12);
    for (double f = 0.0; f <= 0.2 * f_out; f += 0.01 * f_out)
      EXPECT_NEAR(d.GainAt(f), 1.0, kPassbandTol) << f;
    for (double f = 0.6 * f_out; f <= 500.0; f += 0.05 * f_out)
      EXPECT_LT(d.GainAt(f), kStopbandGain) << f;
  }
}

TEST(Decimator, NoDelayOnASlowSine) {
  const Decimator d(1000.0, 25.0);
  std::vector<Eigen::Vector3d> x(5000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = i / 1000.0;
    x[i] = Eigen::Vector3d(std::sin(2 * kPi * 0.7 * t), 1.0, std::cos(2 * kPi * 1.3 * t));
  }
  ASSERT_EQ(d.OutputCount(x.size()), 125u);  // 0 … 4.96 s at 25 Hz
  for (std::size_t k = 20; k < 105; ++k) {   // away from the ends, where samples are repeated
    const double t = k / 25.0;
    const Eigen::Vector3d y = d.At(x, k);
    EXPECT_NEAR(y.x(), std::sin(2 * kPi * 0.7 * t), kPassbandTol);
    EXPECT_NEAR(y.y(), 1.0, 1e-12);
    EXPECT_NEAR(y.z(), std::cos(2 * kPi * 1.3 * t), kPassbandTol);
  }
}

TEST(Decimator, RejectsNonIntegerRatio) {
  EXPECT_THROW(Decimator(1000.0, 30.0), std::invalid_argument);
}

}  // namespace
}  // namespace armsim::sim
