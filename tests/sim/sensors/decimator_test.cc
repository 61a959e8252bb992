#include "sim/sensors/decimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// A window onto the middle of a record filters exactly as the whole record does, the ends of the
// record still repeating its first and last samples; a read the window cannot serve throws.
TEST(Decimator, WindowOfTheRecordFiltersLikeTheWholeRecord) {
  const Decimator d(1000.0, 25.0);
  std::vector<Eigen::Vector3d> x(4001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = Eigen::Vector3d(std::sin(0.01 * i), i, 1.0);
  const auto half = static_cast<std::size_t>(d.half_width());
  for (std::size_t k : {0u, 1u, 40u, 99u, 100u}) {
    const std::size_t c = k * static_cast<std::size_t>(d.factor()), lo = c > half ? c - half : 0,
                      hi = std::min(c + half, x.size() - 1);
    const SeriesView window{x.data() + lo, lo, hi - lo + 1, x.size()};
    EXPECT_EQ(d.At(window, k), d.At(x, k)) << k;  // bit for bit
    const SeriesView short_by_one{x.data() + lo + 1, lo + 1, hi - lo, x.size()};
    if (lo + 1 <= hi && c > half) {
      EXPECT_THROW(d.At(short_by_one, k), std::logic_error) << k;
    }
  }
}

// SlidingSeries keeps what is still to be read and drops the rest in blocks, so a stream's memory
// does not grow with the record.
TEST(Decimator, SlidingSeriesHoldsABoundedTail) {
  SlidingSeries s(1000000);
  std::size_t most_held = 0;
  for (std::size_t i = 0; i < 1000000; ++i) {
    s.Push(Eigen::Vector3d(i, 0, 0));
    if (i >= 500) s.DropBefore(i - 500);
    most_held = std::max(most_held, s.view().count);
    const SeriesView v = s.view();
    ASSERT_EQ(v.first + v.count, i + 1);
    ASSERT_EQ(v.data[i - v.first].x(), static_cast<double>(i));  // the newest is there
    if (i >= 500) {
      ASSERT_LE(v.first, i - 500);  // and all still wanted
    }
  }
  EXPECT_EQ(s.received(), 1000000u);
  EXPECT_LE(most_held, 2u * 4096u + 1000u);
}
}  // namespace armsim::sim
