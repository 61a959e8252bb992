#pragma once

#include <cstddef>
#include <string>
#include <vector>

/// Allan-deviation analysis of an inertial sensor's rate signal (IEEE Std 952-1997 Annex C,
/// IEEE Std 1554-2005): the overlapping Allan deviation of a uniformly sampled record and the
/// read-out of its white-noise, bias-instability and random-walk coefficients.
///
/// The signal `x` is a rate: a gyro axis in rad/s or an accelerometer axis in m/s². Every
/// coefficient below is given for a gyro; an accelerometer uses the same formulas with m/s² in
/// place of rad/s. Pure functions: no I/O, no global state, deterministic.
namespace armsim::sim {

/// √(2 ln 2 / π) ≈ 0.6643: the ratio of the flat Allan-deviation floor to the bias instability
/// coefficient B of flicker (1/f) bias noise (IEEE 952 Annex C): σ_min = 0.664·B.
inline constexpr double kBiasInstabilityFactor = 0.6642824702679601;

/// Peak of the Allan deviation of a first-order Gauss–Markov bias of standard deviation σ_GM and
/// correlation time T: σ_max = kGaussMarkovPeakRatio·σ_GM at τ = kGaussMarkovPeakTauOverT·T
/// (the literature's "0.437" is the same peak per √(q_c·T) = √2·σ_GM). The curve has a peak, not
/// a floor: it falls again as σ_GM·√(2T/τ) for τ ≫ T. Maximum of GaussMarkovAllanVariance,
/// checked against simulation in tests/sim/analysis/allan_test.cc. A datasheet bias instability B
/// becomes the height of that peak, 0.664·B, with σ_GM =
/// B·kBiasInstabilityFactor/kGaussMarkovPeakRatio ≈ 1.076·B and T = τ_B/1.893.
inline constexpr double kGaussMarkovPeakRatio = 0.61736;
inline constexpr double kGaussMarkovPeakTauOverT = 1.8926;

/// Allan variance σ²(τ) of a continuous first-order Gauss–Markov process (autocorrelation
/// σ_GM²·e^{−|t|/T}), in (unit of σ_GM)²:
///   σ²(τ) = (σ_GM² T²/τ²)·(2τ/T − 3 + 4e^{−τ/T} − e^{−2τ/T}).
/// Limits: 2σ_GM²τ/(3T) for τ ≪ T (a rate random walk with K² = 2σ_GM²/T) and 2σ_GM²T/τ for
/// τ ≫ T (white noise with N² = 2σ_GM²T). Requires tau_s > 0 and T_s > 0.
double GaussMarkovAllanVariance(double tau_s, double sigma_gm, double T_s);

/// Log-spaced averaging times for a record of `n_samples` taken at `rate_hz`: cluster sizes
/// m = round(10^(k/points_per_decade)), k = 0, 1, …, kept when new (the integers are unique and
/// ascending) and within 1 ≤ m ≤ (n_samples − 1)/2, returned as τ = m/rate_hz in s.
/// Empty when n_samples < 3. Throws std::invalid_argument for rate_hz not finite and positive or
/// points_per_decade < 1.
std::vector<double> AllanTaus(std::size_t n_samples, double rate_hz, int points_per_decade = 10);

/// An Allan-deviation curve: three parallel arrays, ascending in τ, plus the record it came from.
struct AllanCurve {
  std::vector<double> tau_s;  ///< averaging time τ = m/rate, s
  std::vector<double> adev;   ///< overlapping Allan deviation σ(τ), unit of the signal (rad/s…)
  std::vector<std::size_t> m;  ///< cluster size (samples per average)
  std::size_t n_samples = 0;   ///< samples in the record; 0 = unknown (FitAllan then trusts all τ)
  double rate_hz = 0.0;        ///< sample rate of the record, Hz
};

/// Overlapping Allan deviation of the rate signal `x` sampled at `rate_hz` (IEEE 952
/// Annex C, IEEE 1554): with the angle θ_j = Σ_{i<j} x_i / rate (θ_0 = 0, j = 0…n, n = x.size()),
///   σ²(τ) = Σ_{k=0}^{n−2m} (θ_{k+2m} − 2θ_{k+m} + θ_k)² / (2 τ² (n + 1 − 2m)),   τ = m/rate.
/// (IEEE writes the same sum with N = n + 1 angle samples.) Each τ in `taus` is rounded to the
/// nearest cluster size m; τ that give m < 1 or m > (n − 1)/2, or an m already used, are skipped,
/// and the result is sorted by m, so `tau_s` holds the τ actually used. O(n) per τ and no memory
/// beyond `x`: the two window sums of x minus its mean (σ is unchanged by a constant) are slid
/// along in long double, so a record of 10⁶ samples on a large offset with a drift keeps σ to
/// ~1e-14 relative (tested).
/// Throws std::invalid_argument for rate_hz not finite and positive, or a non-finite x[i]
/// (naming i).
AllanCurve OverlappingAllan(const std::vector<double>& x, double rate_hz,
                            const std::vector<double>& taus);

/// Noise coefficients read off an Allan-deviation curve, IEEE 952 Annex C conventions.
/// Units for a gyro signal in rad/s (for an accelerometer in m/s², read m/s² for rad/s).
struct AllanFit {
  /// N, angle random walk (accelerometer: velocity random walk), rad/s/√Hz (= rad/√s):
  /// white rate noise σ(τ) = N/√τ, i.e. the −½-slope line read at τ = 1 s. A white noise of
  /// discrete standard deviation σ_d sampled at f_s has N = σ_d/√f_s. NaN if the curve is empty.
  double white_density = 0.0;
  /// B, bias instability, rad/s: min σ(τ) / kBiasInstabilityFactor (σ_min = 0.664·B).
  /// An upper bound when the minimum lies at either end of the usable τ range (see message).
  double bias_instability = 0.0;
  /// τ at which that minimum occurs, s.
  double bias_instability_tau_s = 0.0;
  /// K, rate random walk (accelerometer: acceleration random walk), rad/s/√s: σ(τ) = K·√(τ/3),
  /// i.e. the +½-slope line read at τ = 3 s. 0 when the curve never rises with slope ≈ +½.
  double random_walk = 0.0;
  /// What was fitted and where, and every caveat ("no +1/2 slope region: K = 0", …).
  std::string message;
  std::size_t white_points = 0;        ///< τ points the N line was fitted to
  std::size_t random_walk_points = 0;  ///< τ points the K line was fitted to (0: K not found)
  /// No τ region of slope ≈ −½: N comes from the shortest τ and is only an upper bound.
  bool white_density_is_bound = false;
  /// The minimum lies at the shortest or longest usable τ: B is only an upper bound.
  bool bias_instability_is_bound = false;
};

/// Reads N, B and K off `curve`. τ with fewer than 10 independent clusters (n_samples/m < 10)
/// are left out (all τ are used when n_samples is 0 or fewer than 3 τ would remain); the others
/// are weighted by their cluster count. The local log-log slope at each τ is the weighted
/// least-squares slope over ±¼ decade. N: fixed −½-slope line, its offset fitted in log space
/// over the first run of τ whose slope lies in [−0.7, −0.3] (else over the 3 shortest τ, said in
/// message). K: fixed +½-slope line over the longest later run (≥ 3 τ) with slope in
/// [0.3, 0.7]; none → K = 0, said in message. Each line is fitted to σ² minus the other line's
/// variance (N²/τ, K²τ/3; iterated), so the other term at the edge of a region does not bias it.
/// B: from the minimum of σ over the usable τ (a flicker floor, or the white/random-walk
/// crossover; for a single Gauss–Markov bias see kGaussMarkovPeakRatio). Never throws for a curve
/// whose arrays have equal lengths (else std::invalid_argument).
AllanFit FitAllan(const AllanCurve& curve);

}  // namespace armsim::sim
