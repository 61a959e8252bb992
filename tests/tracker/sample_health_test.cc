#include "tracker/sample_health.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace armsim::tracker {
namespace {

// a sensor at rest with a little noise on every channel (no two samples alike)
ImuSample Noisy(std::mt19937& rng, double t_s) {
  std::normal_distribution<double> n(0.0, 1.0);
  ImuSample s;
  s.t_s = t_s;
  s.gyr_radps = 0.005 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  s.acc_mps2 = Eigen::Vector3d(0.0, 0.0, 9.81) + 0.02 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  s.mag_uT = Eigen::Vector3d(20.0, 0.0, 40.0) + 0.1 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  return s;
}

TEST(SampleHealthTest, HealthyNoisySamplesHaveNoFault) {
  std::mt19937 rng(1);
  SampleHealth h;
  for (int k = 0; k < 10000; ++k) EXPECT_EQ(h.Check(Noisy(rng, 0.01 * k)), kSampleOk) << k;
}

TEST(SampleHealthTest, SaturationAtFullScaleOnAnyChannel) {
  std::mt19937 rng(2);
  SampleHealthParams p;
  p.gyro_range_radps = 4.363;  // ±250 °/s
  p.acc_range_mps2 = 19.61;    // ±2 g
  SampleHealth h(p);
  ImuSample s = Noisy(rng, 0.0);
  EXPECT_EQ(h.Check(s), kSampleOk);
  s.gyr_radps.y() = -4.363;
  EXPECT_EQ(h.Check(s), kSaturated);
  s = Noisy(rng, 0.02);
  s.gyr_radps.x() = 4.36;  // within 1e-3 of the range: the last ADC code
  EXPECT_EQ(h.Check(s), kSaturated);
  s = Noisy(rng, 0.03);
  s.gyr_radps.x() = 4.30;  // 1.4 % under: a real reading
  EXPECT_EQ(h.Check(s), kSampleOk);
  s.acc_mps2.z() = 19.61;
  EXPECT_EQ(h.Check(s), kSaturated);
}

TEST(SampleHealthTest, NonFiniteValuesAreNotSaturation) {
  // NaN and ±Inf are what the reader flags as non-finite; they are not a reading at full scale
  std::mt19937 rng(4);
  SampleHealth h;
  for (double bad :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    ImuSample s = Noisy(rng, 0.0);
    s.gyr_radps.x() = bad;
    EXPECT_EQ(h.Check(s) & kSaturated, 0u) << bad;
    s = Noisy(rng, 0.01);
    s.acc_mps2.y() = bad;
    EXPECT_EQ(h.Check(s) & kSaturated, 0u) << bad;
  }
  // a finite full-scale value beside a NaN still is
  ImuSample s = Noisy(rng, 0.02);
  s.gyr_radps.x() = std::numeric_limits<double>::quiet_NaN();
  s.gyr_radps.y() = 40.0;
  EXPECT_NE(h.Check(s) & kSaturated, 0u);
}

TEST(SampleHealthTest, FrozenAfterFourIdenticalSamplesAndClearsWhenItMoves) {
  std::mt19937 rng(3);
  SampleHealth h;
  const ImuSample stuck = Noisy(rng, 0.0);
  ImuSample s = stuck;
  for (int k = 0; k < 6; ++k) {
    s.t_s = 0.01 * k;  // time goes on: the driver stamps a stale reading
    EXPECT_EQ(h.Check(s), k >= 3 ? kFrozen : kSampleOk) << k;
  }
  EXPECT_EQ(h.Check(Noisy(rng, 0.06)), kSampleOk);
  // three alike is still possible for a coarsely quantised part at rest: not a freeze
  s = Noisy(rng, 0.07);
  EXPECT_EQ(h.Check(s), kSampleOk);
  EXPECT_EQ(h.Check(s), kSampleOk);
  EXPECT_EQ(h.Check(s), kSampleOk);
}

TEST(SampleHealthTest, AllZeroIsFlagged) {
  SampleHealth h;
  ImuSample zero;
  for (int k = 0; k < 5; ++k) {
    zero.t_s = 0.01 * k;
    EXPECT_EQ(h.Check(zero), kAllZero) << k;
  }
  ImuSample only_gyro_zero;  // a gyro at rest may read exactly 0; the accelerometer cannot
  only_gyro_zero.acc_mps2 = Eigen::Vector3d(0.0, 0.0, 9.81);
  EXPECT_EQ(SampleHealth().Check(only_gyro_zero), kSampleOk);
}

// armsim's ideal parts at rest repeat the same reading exactly, with the gyro at exactly 0: that
// is a noise-free source, not a stale one
TEST(SampleHealthTest, NoiseFreeRestIsNotFrozen) {
  SampleHealth h;
  ImuSample rest;
  rest.acc_mps2 = Eigen::Vector3d(0.1, -0.2, 9.8);
  rest.mag_uT = Eigen::Vector3d(20.0, 1.0, 40.0);
  for (int k = 0; k < 50; ++k) {
    rest.t_s = 0.04 * k;
    EXPECT_EQ(h.Check(rest), kSampleOk) << k;
  }
}

TEST(SampleHealthTest, ValidateNamesTheField) {
  SampleHealthParams p;
  p.acc_range_mps2 = 0.0;
  try {
    SampleHealth h(p);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("acc_range_mps2"), std::string::npos) << e.what();
  }
  p = {};
  p.frozen_samples = 1;
  EXPECT_THROW(SampleHealth{p}, std::invalid_argument);
}

}  // namespace
}  // namespace armsim::tracker
