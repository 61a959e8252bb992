#include "sim/analysis/allan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace armsim::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// fit rules (documented in allan.h)
constexpr double kMinClusters = 10.0;          // n/m below this: too few independent averages
constexpr double kSlopeHalfWindow_dec = 0.25;  // local slope from ±¼ decade of neighbours
constexpr double kWhiteSlopeLo = -0.7, kWhiteSlopeHi = -0.3;
constexpr double kWalkSlopeLo = 0.3, kWalkSlopeHi = 0.7;
constexpr std::size_t kWhiteFallbackPoints = 3;  // no −½ region: fit the shortest τ
constexpr std::size_t kMinWalkPoints = 3;        // ≥ 0.2 decade of +½ slope before trusting K
constexpr double kMinOwnVarianceShare = 0.25;    // see fit_line

void CheckRate(double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0)
    throw std::invalid_argument("rate_hz must be finite and > 0, got " + std::to_string(rate_hz));
}

std::string Fmt(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

void Append(std::string& msg, const std::string& s) {
  if (!msg.empty()) msg += "; ";
  msg += s;
}

}  // namespace

double GaussMarkovAllanVariance(double tau_s, double sigma_gm, double T_s) {
  const double x = tau_s / T_s;
  // g(x) = 2x − 3 + 4e^{−x} − e^{−2x} cancels to O(x³) for small x: use its series there,
  // Σ_{k≥3} (−1)^k (4 − 2^k) x^k / k!
  double g = 0.0;
  if (x < 0.1) {
    double term = x * x / 2.0;  // x^k/k! for k = 2
    for (int k = 3; k <= 10; ++k) {
      term *= x / k;
      const double c = ((k % 2 == 0) ? 1.0 : -1.0) * (4.0 - std::ldexp(1.0, k));
      g += c * term;
    }
  } else {
    g = 2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x);
  }
  return sigma_gm * sigma_gm * g / (x * x);
}

std::vector<double> AllanTaus(std::size_t n_samples, double rate_hz, int points_per_decade) {
  CheckRate(rate_hz);
  if (points_per_decade < 1)
    throw std::invalid_argument("points_per_decade must be >= 1, got " +
                                std::to_string(points_per_decade));
  std::vector<double> taus;
  if (n_samples < 3) return taus;
  const std::size_t m_max = (n_samples - 1) / 2;
  std::size_t last = 0;
  for (int k = 0;; ++k) {
    const double m_real = std::round(std::pow(10.0, static_cast<double>(k) / points_per_decade));
    if (m_real > static_cast<double>(m_max)) break;
    const auto m = static_cast<std::size_t>(m_real);
    if (m == last) continue;
    last = m;
    taus.push_back(static_cast<double>(m) / rate_hz);
  }
  return taus;
}

AllanCurve OverlappingAllan(const std::vector<double>& x, double rate_hz,
                            const std::vector<double>& taus) {
  CheckRate(rate_hz);
  const std::size_t n = x.size();
  AllanCurve curve;
  curve.n_samples = n;
  curve.rate_hz = rate_hz;
  if (n < 3) return curve;

  long double sum = 0.0L;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]))
      throw std::invalid_argument("OverlappingAllan: x[" + std::to_string(i) + "] is not finite");
    sum += x[i];
  }
  const long double mean = sum / static_cast<long double>(n);
  // y_i = x_i − mean: σ is unchanged by a constant, and the sums below stay small
  const auto y = [&x, mean](std::size_t i) { return static_cast<long double>(x[i]) - mean; };

  const std::size_t m_max = (n - 1) / 2;
  std::vector<std::size_t> ms;
  for (double tau : taus) {
    if (!std::isfinite(tau)) continue;
    const double m_real = std::round(tau * rate_hz);
    if (m_real < 1.0 || m_real > static_cast<double>(m_max)) continue;
    ms.push_back(static_cast<std::size_t>(m_real));
  }
  std::sort(ms.begin(), ms.end());
  ms.erase(std::unique(ms.begin(), ms.end()), ms.end());

  for (std::size_t m : ms) {
    // IEEE 952 overlapping AVAR with θ = s/rate and τ = m/rate: σ² = Σ d² / (2 m² (n + 1 − 2m)),
    // d_k = s_{k+2m} − 2 s_{k+m} + s_k = b_k − a_k with the window sums a_k = Σ_{k ≤ i < k+m} y_i
    // and b_k = Σ_{k+m ≤ i < k+2m} y_i, slid by one sample per k (no array of prefix sums: the
    // record is the only O(n) memory)
    const std::size_t terms = n + 1 - 2 * m;
    long double a = 0.0L, b = 0.0L;
    for (std::size_t i = 0; i < m; ++i) a += y(i), b += y(i + m);
    long double acc = 0.0L;
    for (std::size_t k = 0;; ++k) {
      const long double d = b - a;
      acc += d * d;
      if (k + 1 == terms) break;
      const long double mid = y(k + m);
      a += mid - y(k);
      b += y(k + 2 * m) - mid;
    }
    const long double md = static_cast<long double>(m);
    const long double avar = acc / (2.0L * md * md * static_cast<long double>(terms));
    curve.m.push_back(m);
    curve.tau_s.push_back(static_cast<double>(m) / rate_hz);
    curve.adev.push_back(static_cast<double>(std::sqrt(avar)));
  }
  return curve;
}

AllanFit FitAllan(const AllanCurve& curve) {
  const std::size_t size = curve.tau_s.size();
  if (curve.adev.size() != size || curve.m.size() != size)
    throw std::invalid_argument("FitAllan: tau_s, adev and m differ in length");
  AllanFit fit;

  // usable points, in ascending τ
  struct Point {
    double lt, ls, w, tau, adev;  // log10 τ, log10 σ, weight (cluster count), τ, σ
  };
  std::vector<Point> all, pts;
  for (std::size_t i = 0; i < size; ++i) {
    const double tau = curve.tau_s[i], a = curve.adev[i];
    if (!(tau > 0.0) || !(a > 0.0) || !std::isfinite(tau) || !std::isfinite(a)) continue;
    const double clusters =
        curve.n_samples > 0 && curve.m[i] > 0
            ? static_cast<double>(curve.n_samples) / static_cast<double>(curve.m[i])
            : 1.0;
    all.push_back({std::log10(tau), std::log10(a), clusters, tau, a});
  }
  std::sort(all.begin(), all.end(), [](const Point& a, const Point& b) { return a.lt < b.lt; });
  for (const Point& p : all)
    if (curve.n_samples == 0 || p.w >= kMinClusters) pts.push_back(p);
  if (pts.size() < 3 && pts.size() < all.size()) {
    pts = all;
    Append(fit.message, "short record: tau with fewer than 10 clusters used too");
  }
  if (pts.empty()) {
    fit.white_density = fit.bias_instability = fit.bias_instability_tau_s = kNaN;
    fit.random_walk = 0.0;
    fit.message = "no usable tau (empty curve or all sigma = 0): nothing fitted";
    return fit;
  }
  const std::size_t np = pts.size();

  // local log-log slope: weighted LS over ±¼ decade, and at least the nearest neighbours
  std::vector<double> slope(np, 0.0);
  for (std::size_t i = 0; i < np && np >= 2; ++i) {
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t j = 0; j < np; ++j) {
      const bool neighbour = j + 1 == i || j == i + 1 || j == i;
      if (!neighbour && std::abs(pts[j].lt - pts[i].lt) > kSlopeHalfWindow_dec) continue;
      const double w = pts[j].w, dx = pts[j].lt - pts[i].lt;
      sw += w, sx += w * dx, sy += w * pts[j].ls, sxx += w * dx * dx, sxy += w * dx * pts[j].ls;
    }
    const double den = sw * sxx - sx * sx;
    slope[i] = den > 0.0 ? (sw * sxy - sx * sy) / den : 0.0;
  }
  auto in = [&](std::size_t i, double lo, double hi) { return slope[i] >= lo && slope[i] <= hi; };

  // fixed-slope line σ = c·(τ/τ_ref)^slope through [begin, end), offset fitted in log space;
  // returns c, the line's value at τ_ref.
  // `other(τ)` is the variance of the other line, removed first so that the region's edge, where
  // the other term still adds, does not bias the offset; points it would cut below a quarter of
  // their variance are left out (all kept if that leaves none).
  auto fit_line = [&](std::size_t begin, std::size_t end, double slope_fixed, double tau_ref,
                      auto other) {
    for (int pass = 0; pass < 2; ++pass) {
      double sw = 0, swy = 0;
      for (std::size_t i = begin; i < end; ++i) {
        const double var = pts[i].adev * pts[i].adev;
        const double own = pass == 0 ? var - other(pts[i].tau) : var;
        if (pass == 0 && own < kMinOwnVarianceShare * var) continue;
        sw += pts[i].w;
        swy += pts[i].w * (0.5 * std::log10(own) - slope_fixed * (pts[i].lt - std::log10(tau_ref)));
      }
      if (sw > 0) return std::pow(10.0, swy / sw);
    }
    return kNaN;  // unreachable: pass 1 keeps every point of a non-empty range
  };

  // N: first run with slope ≈ −½ (white noise dominates the short τ); K: longest later run with
  // slope ≈ +½. Each is fitted with the other's current estimate removed, twice.
  std::size_t w_begin = 0, w_end = 0;  // [begin, end)
  while (w_begin < np && !in(w_begin, kWhiteSlopeLo, kWhiteSlopeHi)) ++w_begin;
  const bool white_found = w_begin < np;
  if (white_found) {
    w_end = w_begin;
    while (w_end < np && in(w_end, kWhiteSlopeLo, kWhiteSlopeHi)) ++w_end;
  } else {
    w_begin = 0;
    w_end = std::min(np, kWhiteFallbackPoints);
  }
  std::size_t k_begin = 0, k_len = 0;
  for (std::size_t i = w_end; i < np;) {
    if (!in(i, kWalkSlopeLo, kWalkSlopeHi)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < np && in(j, kWalkSlopeLo, kWalkSlopeHi)) ++j;
    if (j - i >= k_len) k_begin = i, k_len = j - i;
    i = j;
  }
  const bool walk_found = k_len >= kMinWalkPoints;

  double n_coef = 0.0, k_coef = 0.0;
  for (int iter = 0; iter < 3; ++iter) {
    n_coef = fit_line(w_begin, w_end, -0.5, 1.0,
                      [&](double tau) { return k_coef * k_coef * tau / 3.0; });
    if (!walk_found) break;
    k_coef = fit_line(k_begin, k_begin + k_len, 0.5, 3.0,
                      [&](double tau) { return n_coef * n_coef / tau; });
  }
  fit.white_density = n_coef;
  fit.white_points = w_end - w_begin;
  fit.random_walk = walk_found ? k_coef : 0.0;
  fit.random_walk_points = walk_found ? k_len : 0;

  fit.white_density_is_bound = !white_found;
  if (!white_found) {
    Append(fit.message, Fmt("no -1/2 slope region: N from the %.0f shortest tau (%g s..%g s), an "
                            "upper bound",
                            static_cast<double>(w_end), pts[0].tau, pts[w_end - 1].tau));
  } else {
    Append(fit.message, Fmt("N from %.0f tau in %g s..%g s", static_cast<double>(w_end - w_begin),
                            pts[w_begin].tau, pts[w_end - 1].tau));
  }

  // B: the minimum of σ
  std::size_t i_min = 0;
  for (std::size_t i = 1; i < np; ++i)
    if (pts[i].adev < pts[i_min].adev) i_min = i;
  fit.bias_instability = pts[i_min].adev / kBiasInstabilityFactor;
  fit.bias_instability_tau_s = pts[i_min].tau;
  fit.bias_instability_is_bound = np > 1 && (i_min == 0 || i_min + 1 == np);
  if (i_min + 1 == np && np > 1) {
    Append(fit.message, Fmt("sigma still falling at the longest usable tau (%g s): B is an upper "
                            "bound",
                            pts[i_min].tau));
  } else if (i_min == 0 && np > 1) {
    Append(fit.message,
           Fmt("sigma rises from the shortest tau (%g s): B is an upper bound", pts[i_min].tau));
  } else {
    Append(fit.message, Fmt("B from the minimum at tau = %g s", pts[i_min].tau));
  }

  if (walk_found) {
    Append(fit.message, Fmt("K from %.0f tau in %g s..%g s", static_cast<double>(k_len),
                            pts[k_begin].tau, pts[k_begin + k_len - 1].tau));
  } else {
    Append(fit.message, "no +1/2 slope region: K = 0 (random walk not resolved by this record)");
  }
  return fit;
}

}  // namespace armsim::sim
