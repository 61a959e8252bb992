#include "tracker/quat_smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "quat_synthetic.h"
#include "tracker/quat_filter.h"
#include "tracker/rotation.h"

namespace armsim::tracker {
namespace {

using quat_synthetic::Quat;
using quat_synthetic::Recording;
using quat_synthetic::SimOptions;
using quat_synthetic::Simulate;

// ideal signals: the forward pass is exact up to the trapezoidal step's error on this rate
// (≈ 1e-5 rad at 100 Hz, held there by the acc/mag updates); the backward corrections, driven by
// those same rounding-sized innovations, may not enlarge it by more than this fraction.
constexpr double kIdealGrowth = 0.05;

double Angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

std::vector<Eigen::Quaterniond> Forward(const QuatFilterParams& params,
                                        const std::vector<ImuSample>& samples) {
  QuatFilter f(params);
  std::vector<Eigen::Quaterniond> out;
  for (const ImuSample& s : samples) {
    f.Update(s);
    out.push_back(f.q_world_sensor());
  }
  return out;
}

// RMS angle over [from, to) samples.
double Rms(const std::vector<Eigen::Quaterniond>& est, const std::vector<Eigen::Quaterniond>& truth,
           std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t k = from; k < to; ++k) sum += std::pow(Angle(est[k], truth[k]), 2);
  return std::sqrt(sum / static_cast<double>(to - from));
}

// a gyro bias and noisy sensors: the forward filter needs time to learn the bias, and the first
// seconds' heading and tilt pay for it.
SimOptions BiasedNoisy() {
  SimOptions o;
  o.duration_s = 60.0;
  o.gyr_bias_radps = Eigen::Vector3d(0.02, -0.015, 0.025);
  o.gyr_noise_radps = 0.005;
  o.acc_noise_mps2 = 0.1;
  o.mag_noise_uT = 0.5;
  o.lin_acc_mps2 = 0.5;
  o.seed = 7;
  return o;
}

TEST(QuatSmootherTest, IdealSignalsStayExact) {
  SimOptions o;
  o.duration_s = 20.0;
  const Recording rec = Simulate(o);
  QuatFilterParams params;
  params.gyro_samples = GyroSamples::kInstantaneous;
  const std::vector<Eigen::Quaterniond> forward = Forward(params, rec.samples);
  const std::vector<Eigen::Quaterniond> smoothed = SmoothOrientation(params, rec.samples);
  ASSERT_EQ(smoothed.size(), rec.samples.size());
  double worst_forward = 0.0, worst_smoothed = 0.0;
  for (std::size_t k = 0; k < smoothed.size(); ++k) {
    worst_forward = std::max(worst_forward, Angle(forward[k], rec.truth[k]));
    worst_smoothed = std::max(worst_smoothed, Angle(smoothed[k], rec.truth[k]));
  }
  EXPECT_LE(worst_forward, 2e-5);
  EXPECT_LE(worst_smoothed, (1.0 + kIdealGrowth) * worst_forward);
}

TEST(QuatSmootherTest, LastSampleIsTheForwardEstimate) {
  const Recording rec = Simulate(BiasedNoisy());
  const QuatFilterParams params;
  const auto forward = Forward(params, rec.samples);
  const auto smoothed = SmoothOrientation(params, rec.samples);
  EXPECT_EQ(smoothed.back().coeffs(), forward.back().coeffs());
  EXPECT_GT(Angle(smoothed.front(), forward.front()), 0.0);  // the first one did move
}

TEST(QuatSmootherTest, LaterSamplesCorrectTheStart) {
  // the forward filter's first 10 s carry the unlearned bias; the smoother's do not. Over the
  // whole recording it is better too (it uses twice the information). The field here is
  // homogeneous, the case the whole smoothed orientation is for.
  constexpr double kStartGain = 0.5;  // the smoothed first 10 s: at most half the forward error
  constexpr double kWholeGain = 0.9;  // the whole recording: at least 10 % better
  const SimOptions o = BiasedNoisy();
  const Recording rec = Simulate(o);
  const QuatFilterParams params;
  const auto forward = Forward(params, rec.samples);
  const auto smoothed = SmoothOrientation(params, rec.samples, OfflineHeading::kSmoothed);
  const std::size_t ten_s = static_cast<std::size_t>(10.0 * o.rate_hz);
  const std::size_t n = rec.samples.size();
  const double fwd_start = Rms(forward, rec.truth, 0, ten_s);
  EXPECT_LE(Rms(smoothed, rec.truth, 0, ten_s), kStartGain * fwd_start)
      << fwd_start * kDegPerRad << "°";
  EXPECT_LE(Rms(smoothed, rec.truth, 0, n), kWholeGain * Rms(forward, rec.truth, 0, n));
  // over the seeds too (a statistical claim, not one lucky draw): better on the whole each time
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SimOptions os = o;
    os.seed = seed;
    const Recording r = Simulate(os);
    EXPECT_LT(Rms(SmoothOrientation(params, r.samples, OfflineHeading::kSmoothed), r.truth, 0, n),
              Rms(Forward(params, r.samples), r.truth, 0, n))
        << "seed " << seed;
  }
}

TEST(QuatSmootherTest, ForwardHeadingSmoothsTheInclinationOnly) {
  // the default output: each correction's twist about the world vertical removed, so the
  // heading (BROAD's split of q_out ⊗ q_forward⁻¹) is the forward one, and the inclination is
  // the smoothed one, better than the forward's.
  constexpr double kNoTwist_rad = 1e-12;
  constexpr double kInclinationGain = 0.8;  // the smoothed inclination: at least 20 % better
  const SimOptions o = BiasedNoisy();
  const Recording rec = Simulate(o);
  const QuatFilterParams params;
  const auto forward = Forward(params, rec.samples);
  const auto out = SmoothOrientation(params, rec.samples);  // kForward
  double sum_fwd = 0.0, sum_out = 0.0, worst_twist = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    worst_twist = std::max(worst_twist, ErrorBetween(out[k], forward[k]).heading_rad);
    sum_fwd += std::pow(ErrorBetween(forward[k], rec.truth[k]).inclination_rad, 2);
    sum_out += std::pow(ErrorBetween(out[k], rec.truth[k]).inclination_rad, 2);
  }
  EXPECT_LE(worst_twist, kNoTwist_rad);
  EXPECT_LE(std::sqrt(sum_out), kInclinationGain * std::sqrt(sum_fwd));
}

TEST(QuatSmootherTest, OfflineHeadingNamesRoundTrip) {
  for (const OfflineHeading h : {OfflineHeading::kForward, OfflineHeading::kSmoothed}) {
    OfflineHeading back =
        h == OfflineHeading::kForward ? OfflineHeading::kSmoothed : OfflineHeading::kForward;
    ASSERT_TRUE(OfflineHeadingFromString(OfflineHeadingName(h), back));
    EXPECT_EQ(back, h);
  }
  OfflineHeading unchanged = OfflineHeading::kSmoothed;
  EXPECT_FALSE(OfflineHeadingFromString("Forward", unchanged));
  EXPECT_EQ(unchanged, OfflineHeading::kSmoothed);
}

TEST(QuatSmootherTest, WithoutBiasEstimationStillSmooths) {
  const Recording rec = Simulate(BiasedNoisy());
  QuatFilterParams params;
  params.estimate_gyro_bias = false;
  const auto forward = Forward(params, rec.samples);
  const auto smoothed = SmoothOrientation(params, rec.samples);
  const std::size_t n = rec.samples.size();
  EXPECT_LT(Rms(smoothed, rec.truth, 0, n), Rms(forward, rec.truth, 0, n));
}

TEST(QuatSmootherTest, AGapSeparatesTheStretches) {
  // a gap longer than max_gap_s re-initialises the filter: nothing after it may reach back.
  const Recording rec = Simulate(BiasedNoisy());
  const std::size_t half = rec.samples.size() / 2;
  const std::vector<ImuSample> first(rec.samples.begin(), rec.samples.begin() + half);
  std::vector<ImuSample> both = first;
  for (std::size_t k = half; k < rec.samples.size(); ++k) {
    ImuSample s = rec.samples[k];
    s.t_s += 5.0;  // a 5 s gap
    both.push_back(s);
  }
  const QuatFilterParams params;
  const auto alone = SmoothOrientation(params, first);
  const auto joined = SmoothOrientation(params, both);
  for (std::size_t k = 0; k < half; ++k) ASSERT_EQ(alone[k].coeffs(), joined[k].coeffs()) << k;
}

TEST(QuatSmootherTest, IgnoredSamplesHoldThePreviousEstimate) {
  Recording rec = Simulate(BiasedNoisy());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rec.samples[0].acc_mps2.x() = nan;     // before the first accepted: no estimate
  rec.samples[500].gyr_radps.y() = nan;  // ignored: the estimate of sample 499
  const auto smoothed = SmoothOrientation(QuatFilterParams{}, rec.samples);
  EXPECT_TRUE(std::isnan(smoothed[0].w()));
  EXPECT_EQ(smoothed[500].coeffs(), smoothed[499].coeffs());
  EXPECT_TRUE(std::isfinite(smoothed[501].w()));
}

TEST(QuatSmootherTest, SmoothStepsOnNoStepsOrOne) {
  std::vector<QuatFilterStep> none;
  SmoothSteps(none, true);
  EXPECT_TRUE(none.empty());
  QuatFilter f;
  QuatFilterStep step;
  ASSERT_TRUE(f.Update(quat_synthetic::IdealSample(Quat(5, 10, 20), 0.0), step));
  std::vector<QuatFilterStep> one{step};
  SmoothSteps(one, true);
  EXPECT_EQ(one[0].q.coeffs(), f.q_world_sensor().coeffs());
  EXPECT_FALSE(one[0].linked);
}

}  // namespace
}  // namespace armsim::tracker
