#include "sim/analysis/allan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace armsim::sim {
namespace {

// Statistical tolerances (fixed seeds; each is several standard errors of the estimate).
constexpr double kWhiteTol = 0.05;    // relative, N of white noise (IEEE 952 fit)
constexpr double kWalkTol = 0.20;     // relative, K of a rate random walk
constexpr double kChiSquareZ = 4.0;   // per-τ band: ±4σ of the χ² distribution of σ̂²
constexpr double kGmCurveTol = 0.05;  // relative, GM ADEV vs closed form (≤ 3.5 % over 5 seeds)
constexpr double kGmPeakTol = 0.03;   // relative, GM peak height vs closed form (≤ 1.2 % seen)
constexpr double kExactTol = 1e-12;   // relative, closed-form and brute-force cases (rounding)
constexpr double kLongRecordTol = 1e-10;  // relative, ramp over 10⁶ samples (see the test)

std::vector<double> WhiteNoise(std::size_t n, double sigma_d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> w;
  std::vector<double> x(n);
  for (double& v : x) v = sigma_d * w(rng);
  return x;
}

// b_{k+1} = b_k + K·√Δt·w: a rate random walk of coefficient K (σ(τ) = K·√(τ/3) for m ≫ 1)
std::vector<double> RandomWalk(std::size_t n, double k_coef, double rate_hz, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> w;
  std::vector<double> x(n);
  double b = 0.0;
  const double step = k_coef * std::sqrt(1.0 / rate_hz);
  for (double& v : x) {
    v = b;
    b += step * w(rng);
  }
  return x;
}

// exact discretisation of a first-order Gauss–Markov bias, started in its stationary state
std::vector<double> GaussMarkov(std::size_t n, double sigma_gm, double T_s, double rate_hz,
                                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> w;
  const double a = std::exp(-1.0 / (rate_hz * T_s));
  const double q = sigma_gm * std::sqrt(1.0 - a * a);
  std::vector<double> x(n);
  double b = sigma_gm * w(rng);
  for (double& v : x) {
    v = b;
    b = a * b + q * w(rng);
  }
  return x;
}

// χ² quantile by Wilson–Hilferty, good to a few % of the band for ν ≥ 1
double ChiSquareQuantile(double nu, double z) {
  const double c = 2.0 / (9.0 * nu);
  const double r = 1.0 - c + z * std::sqrt(c);
  return r > 0.0 ? nu * r * r * r : 0.0;
}

// equivalent degrees of freedom of the overlapping AVAR of white rate noise (white FM):
// Howe, Allan & Barnes (1981), NIST SP 1065 Table 5; n_phase = number of angle samples
double WhiteNoiseEdf(double n_phase, double m) {
  return (3.0 * (n_phase - 1.0) / (2.0 * m) - 2.0 * (n_phase - 2.0) / n_phase) * 4.0 * m * m /
         (4.0 * m * m + 5.0);
}

// σ(τ) from the definition: cluster averages ȳ_k over x[k, k+m), σ² = ½⟨(ȳ_{k+m} − ȳ_k)²⟩
double BruteForceAdev(const std::vector<double>& x, std::size_t m) {
  const std::size_t n = x.size();
  double acc = 0.0;
  for (std::size_t k = 0; k + 2 * m <= n; ++k) {
    double a = 0.0, b = 0.0;
    for (std::size_t i = 0; i < m; ++i) a += x[k + i], b += x[k + m + i];
    const double d = (b - a) / static_cast<double>(m);
    acc += d * d;
  }
  return std::sqrt(0.5 * acc / static_cast<double>(n - 2 * m + 1));
}

TEST(AllanTaus, UniqueLogSpacedIntegerClusters) {
  const std::vector<double> taus = AllanTaus(1000, 100.0);
  const std::vector<std::size_t> expected = {1,  2,  3,  4,  5,  6,   8,   10,  13,  16,  20,  25,
                                             32, 40, 50, 63, 79, 100, 126, 158, 200, 251, 316, 398};
  ASSERT_EQ(taus.size(), expected.size());
  for (std::size_t i = 0; i < taus.size(); ++i)
    EXPECT_NEAR(taus[i] * 100.0, static_cast<double>(expected[i]), 1e-9) << i;
  // the largest m allowed is (n−1)/2
  const std::vector<double> t2 = AllanTaus(9, 1.0, 100);
  EXPECT_EQ(t2.back(), 4.0);
  EXPECT_EQ(t2.size(), 4u);
  EXPECT_TRUE(AllanTaus(2, 1.0).empty());
  EXPECT_THROW(AllanTaus(100, 0.0), std::invalid_argument);
  EXPECT_THROW(AllanTaus(100, NAN), std::invalid_argument);
  EXPECT_THROW(AllanTaus(100, 1.0, 0), std::invalid_argument);
}

TEST(OverlappingAllan, MatchesTheClusterDefinition) {
  const std::vector<double> x = WhiteNoise(101, 1.0, 11);
  std::vector<double> taus;
  for (int m = 0; m <= 60; ++m) taus.push_back(m / 4.0);  // rate 4 Hz; m = 0 and m > 50 skipped
  const AllanCurve c = OverlappingAllan(x, 4.0, taus);
  ASSERT_EQ(c.m.size(), 50u);
  EXPECT_EQ(c.n_samples, 101u);
  for (std::size_t i = 0; i < c.m.size(); ++i) {
    EXPECT_EQ(c.m[i], i + 1);
    EXPECT_DOUBLE_EQ(c.tau_s[i], (i + 1) / 4.0);
    EXPECT_NEAR(c.adev[i], BruteForceAdev(x, c.m[i]), kExactTol * c.adev[i]) << c.m[i];
  }
}

TEST(OverlappingAllan, SortsDeduplicatesAndSkipsOutOfRange) {
  const std::vector<double> x = WhiteNoise(50, 1.0, 2);
  const AllanCurve c = OverlappingAllan(x, 10.0, {0.5, 0.02, 0.1, 0.12, 1e9, NAN, -1.0});
  ASSERT_EQ(c.m.size(), 2u);
  EXPECT_EQ(c.m[0], 1u);
  EXPECT_EQ(c.m[1], 5u);
  EXPECT_TRUE(OverlappingAllan({1.0, 2.0}, 1.0, {1.0}).m.empty());
  EXPECT_THROW(OverlappingAllan(x, -1.0, {1.0}), std::invalid_argument);
  std::vector<double> bad = x;
  bad[7] = NAN;
  EXPECT_THROW(OverlappingAllan(bad, 10.0, {0.1}), std::invalid_argument);
}

// ±a alternating: odd clusters average to ±a/m, so σ = √2·a/m; even clusters average to 0
TEST(OverlappingAllan, AlternatingSignalClosedForm) {
  constexpr double a = 0.3;
  std::vector<double> x(1001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (i % 2 == 0) ? a : -a;
  const AllanCurve c = OverlappingAllan(x, 1.0, AllanTaus(x.size(), 1.0));
  for (std::size_t i = 0; i < c.m.size(); ++i) {
    const double expected = c.m[i] % 2 == 0 ? 0.0 : std::sqrt(2.0) * a / c.m[i];
    EXPECT_NEAR(c.adev[i], expected, kExactTol * std::sqrt(2.0) * a) << c.m[i];
  }
}

// (5) a constant signal (an accelerometer reading gravity with no noise) has σ = 0
TEST(OverlappingAllan, ConstantSignalHasZeroDeviation) {
  for (double level : {9.80665, -1234.5, 1e-9}) {
    const std::vector<double> x(100000, level);
    const AllanCurve c = OverlappingAllan(x, 100.0, AllanTaus(x.size(), 100.0));
    ASSERT_FALSE(c.adev.empty());
    for (double s : c.adev) EXPECT_LE(s, 1e-15 * std::abs(level));
    const AllanFit f = FitAllan(c);
    EXPECT_TRUE(std::isnan(f.white_density));
    EXPECT_EQ(f.random_walk, 0.0);
    EXPECT_NE(f.message.find("nothing fitted"), std::string::npos) << f.message;
  }
}

// A rate ramp R (units/s) has σ(τ) = R·τ/√2 (IEEE 952's rate ramp). Over 10⁶ samples on a large
// offset the prefix sum reaches 10⁵ while the second differences are 10⁻⁶: measured relative
// error 1e-14 with the long-double prefix sum, 1e-11 with a double one after removing the mean,
// 7e-8 with a raw double prefix sum.
TEST(OverlappingAllan, LongRecordWithOffsetAndDriftStaysAccurate) {
  constexpr double rate_hz = 100.0, slope_per_sample = 1e-6;
  std::vector<double> x(1000000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 9.81 + slope_per_sample * i;
  const AllanCurve c = OverlappingAllan(x, rate_hz, AllanTaus(x.size(), rate_hz));
  for (std::size_t i = 0; i < c.m.size(); ++i) {
    const double expected = slope_per_sample * rate_hz * c.tau_s[i] / std::sqrt(2.0);
    EXPECT_NEAR(c.adev[i], expected, kLongRecordTol * expected) << c.m[i];
  }
}

// (4) σ̂²(τ) of white noise lies inside the ±4σ χ² band for its equivalent degrees of freedom, at
// every τ; the band is ±1.4 % at m = 1 and opens to a factor of a few at m = (n−1)/2.
TEST(OverlappingAllan, WhiteNoiseWithinChiSquareBandAtEveryTau) {
  constexpr double rate_hz = 100.0, n_coef = 0.01;  // N in unit/√Hz
  const std::vector<double> x = WhiteNoise(262144, n_coef * std::sqrt(rate_hz), 4);
  const AllanCurve c = OverlappingAllan(x, rate_hz, AllanTaus(x.size(), rate_hz, 20));
  ASSERT_GT(c.m.size(), 90u);
  for (std::size_t i = 0; i < c.m.size(); ++i) {
    const double truth = n_coef / std::sqrt(c.tau_s[i]);  // exact for discrete white noise
    const double edf = WhiteNoiseEdf(x.size() + 1.0, static_cast<double>(c.m[i]));
    const double ratio = c.adev[i] * c.adev[i] / (truth * truth);
    EXPECT_GE(ratio, ChiSquareQuantile(edf, -kChiSquareZ) / edf) << "m=" << c.m[i];
    EXPECT_LE(ratio, ChiSquareQuantile(edf, kChiSquareZ) / edf) << "m=" << c.m[i];
  }
}

// (1) white noise of discrete σ_d = N·√f_s: the −½ line recovers N, no random walk is invented
TEST(FitAllan, RecoversWhiteNoiseDensity) {
  constexpr double rate_hz = 100.0, n_coef = 0.01;
  for (std::uint64_t seed : {1, 2, 3}) {
    const std::vector<double> x = WhiteNoise(200000, n_coef * std::sqrt(rate_hz), seed);
    const AllanFit f = FitAllan(OverlappingAllan(x, rate_hz, AllanTaus(x.size(), rate_hz)));
    EXPECT_NEAR(f.white_density, n_coef, kWhiteTol * n_coef) << f.message;
    EXPECT_GT(f.white_points, 20u) << f.message;
    EXPECT_EQ(f.random_walk, 0.0) << f.message;
    EXPECT_NE(f.message.find("K = 0"), std::string::npos) << f.message;
    // σ keeps falling: B is only an upper bound, at the longest usable τ (n/m ≥ 10 → 200 s)
    EXPECT_NE(f.message.find("upper bound"), std::string::npos) << f.message;
    EXPECT_TRUE(f.bias_instability_is_bound);
    EXPECT_FALSE(f.white_density_is_bound);
    EXPECT_NEAR(f.bias_instability_tau_s, 200.0, 1.0);
  }
}

// (2) rate random walk b_{k+1} = b_k + K·√Δt·w: the +½ line read at τ = 3 s recovers K
TEST(FitAllan, RecoversRateRandomWalk) {
  constexpr double rate_hz = 100.0, k_coef = 1e-4;  // unit/√s
  for (std::uint64_t seed : {5, 6}) {
    const std::vector<double> x = RandomWalk(200000, k_coef, rate_hz, seed);
    const AllanFit f = FitAllan(OverlappingAllan(x, rate_hz, AllanTaus(x.size(), rate_hz)));
    EXPECT_NEAR(f.random_walk, k_coef, kWalkTol * k_coef) << f.message;
    EXPECT_GE(f.random_walk_points, 10u) << f.message;
    EXPECT_NE(f.message.find("no -1/2 slope region"), std::string::npos) << f.message;
    EXPECT_TRUE(f.white_density_is_bound);
  }
}

// (3) white noise and random walk together, crossing over at τ = √3·N/K ≈ 17 s
TEST(FitAllan, RecoversWhiteNoiseAndRandomWalkTogether) {
  constexpr double rate_hz = 10.0, n_coef = 0.01, k_coef = 0.001;
  for (std::uint64_t seed : {7, 8}) {
    std::vector<double> x = RandomWalk(400000, k_coef, rate_hz, seed);
    const std::vector<double> w = WhiteNoise(x.size(), n_coef * std::sqrt(rate_hz), seed + 100);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += w[i];
    const AllanFit f = FitAllan(OverlappingAllan(x, rate_hz, AllanTaus(x.size(), rate_hz)));
    EXPECT_NEAR(f.white_density, n_coef, kWhiteTol * n_coef) << f.message;
    EXPECT_NEAR(f.random_walk, k_coef, kWalkTol * k_coef) << f.message;
    // the minimum sits at the crossover; σ_min = √(2/√3·N·K) there
    EXPECT_GT(f.bias_instability_tau_s, 8.0) << f.message;
    EXPECT_LT(f.bias_instability_tau_s, 40.0) << f.message;
    EXPECT_NE(f.message.find("B from the minimum"), std::string::npos) << f.message;
    EXPECT_FALSE(f.bias_instability_is_bound);
  }
}

TEST(FitAllan, ShortOrEmptyCurves) {
  const AllanFit empty = FitAllan(AllanCurve{});
  EXPECT_TRUE(std::isnan(empty.white_density));
  EXPECT_EQ(empty.random_walk, 0.0);
  AllanCurve bad;
  bad.tau_s = {1.0};
  EXPECT_THROW(FitAllan(bad), std::invalid_argument);
  // 20 samples: every τ has fewer than 10 clusters; the fit still answers and says so
  const std::vector<double> x = WhiteNoise(20, 1.0, 9);
  const AllanFit f = FitAllan(OverlappingAllan(x, 1.0, AllanTaus(x.size(), 1.0)));
  EXPECT_TRUE(std::isfinite(f.white_density));
  EXPECT_NE(f.message.find("short record"), std::string::npos) << f.message;
}

// The closed form in allan.h, (σ²T²/τ²)(2τ/T − 3 + 4e^{−τ/T} − e^{−2τ/T}), against the exact AVAR
// of the sampled process (AR(1), ρ = e^{−Δt/T}): with S_m the sum of m samples,
//   σ²(m) = (Var S_m − Cov(S_m, S'_m)) / m²,
//   Var S_m = σ²[m(1+ρ)/(1−ρ) − 2ρ(1−ρ^m)/(1−ρ)²],  Cov = σ²ρ(1−ρ^m)²/(1−ρ)²,
// which tends to the continuous one as Δt/T → 0. The form checked as `brief` below,
// (2σ²T²/τ²)(τ/T − 3 + 4e^{−τ/T} − e^{−2τ/T}), doubles the constant and exponential terms: it is
// negative for τ < 2.7·T (−2σ²T/τ as τ → 0) — wrong.
TEST(GaussMarkov, ClosedFormAllanVariance) {
  constexpr double sigma = 1.0, T = 10.0, dt = T / 2000.0;
  const double rho = std::exp(-dt / T), one_m_rho = -std::expm1(-dt / T);
  for (double x : {0.05, 0.1, 0.3, 1.0, 1.9, 3.0, 10.0, 30.0}) {
    const double m = std::round(x * T / dt);
    const double rho_m = std::pow(rho, m);
    const double var_s =
        m * (1 + rho) / one_m_rho - 2 * rho * (1 - rho_m) / (one_m_rho * one_m_rho);
    const double cov = rho * (1 - rho_m) * (1 - rho_m) / (one_m_rho * one_m_rho);
    const double discrete = sigma * sigma * (var_s - cov) / (m * m);
    EXPECT_NEAR(GaussMarkovAllanVariance(m * dt, sigma, T), discrete, 2e-3 * discrete) << x;
    const double brief =
        2 * T * T / (x * x * T * T) * (x - 3 + 4 * std::exp(-x) - std::exp(-2 * x));
    if (x < 2.7) {
      EXPECT_LT(brief, 0.0) << x;
    }
  }
  // limits: a random walk with K² = 2σ²/T at τ ≪ T, white noise with N² = 2σ²T at τ ≫ T
  EXPECT_NEAR(GaussMarkovAllanVariance(1e-4 * T, sigma, T), 2.0 * 1e-4 / 3.0, 1e-4 * 2e-4 / 3);
  EXPECT_NEAR(GaussMarkovAllanVariance(1e4 * T, sigma, T), 2.0 / 1e4, 1e-3 * 2e-4);
  // its peak: √max = kGaussMarkovPeakRatio·σ at τ = kGaussMarkovPeakTauOverT·T
  double best = 0.0, best_x = 0.0;
  for (double x = 1.0; x < 3.0; x += 1e-5) {
    const double v = GaussMarkovAllanVariance(x * T, sigma, T);
    if (v > best) best = v, best_x = x;
  }
  EXPECT_NEAR(std::sqrt(best), kGaussMarkovPeakRatio, 5e-5);
  EXPECT_NEAR(best_x, kGaussMarkovPeakTauOverT, 1e-3);
}

// (6) Gauss–Markov bias, T = 10 s, σ_GM = 1, sampled at 10 Hz for 10⁵ s (10⁴·T). Measured:
// the ADEV has no floor but a PEAK, 0.6179·σ_GM at τ/T = 1.94 on this 5 % τ grid with seed 42
// (0.613…0.625 at τ/T = 1.85…1.94 over seeds 1–4); closed form: 0.61736·σ_GM at τ/T = 1.8926.
// The simulated curve follows the closed form within 0.9 % (seed 42; ≤ 3.5 % over 5 seeds) from
// 0.05·T to 6·T. (The literature's "0.437" is the same peak per √(q_c·T) = √2·σ_GM.)
// So a datasheet B is the height of the peak, 0.664·B, when σ_GM = 0.664·B/0.6174 = 1.076·B and
// T = τ_B/1.893. But FitAllan reads B from the MINIMUM of σ, which for a record much longer
// than T lies past the peak, where σ falls again as σ_GM·√(2T/τ): it then reports an upper-bound
// B at the longest usable τ, here below half the peak.
TEST(GaussMarkov, SimulatedAllanDeviationPeak) {
  constexpr double sigma_gm = 1.0, T = 10.0, rate_hz = 10.0;
  const std::vector<double> x = GaussMarkov(1000000, sigma_gm, T, rate_hz, 42);
  std::vector<double> taus;
  for (double r = 0.05; r <= 6.0; r *= 1.05) taus.push_back(r * T);
  const AllanCurve c = OverlappingAllan(x, rate_hz, taus);
  std::size_t i_peak = 0;
  for (std::size_t i = 0; i < c.adev.size(); ++i) {
    const double closed = std::sqrt(GaussMarkovAllanVariance(c.tau_s[i], sigma_gm, T));
    EXPECT_NEAR(c.adev[i], closed, kGmCurveTol * closed) << "tau/T = " << c.tau_s[i] / T;
    if (c.adev[i] > c.adev[i_peak]) i_peak = i;
  }
  EXPECT_NEAR(c.adev[i_peak] / sigma_gm, kGaussMarkovPeakRatio, kGmPeakTol * kGaussMarkovPeakRatio);
  EXPECT_GT(c.tau_s[i_peak] / T, 1.5);
  EXPECT_LT(c.tau_s[i_peak] / T, 2.4);

  const std::vector<double> first(x.begin(), x.begin() + 200000);  // 2·10⁴ s = 2000·T
  const AllanFit f = FitAllan(OverlappingAllan(first, rate_hz, AllanTaus(first.size(), rate_hz)));
  EXPECT_NE(f.message.find("still falling"), std::string::npos) << f.message;
  EXPECT_LT(f.bias_instability * kBiasInstabilityFactor, 0.5 * kGaussMarkovPeakRatio * sigma_gm);
}

}  // namespace
}  // namespace armsim::sim
