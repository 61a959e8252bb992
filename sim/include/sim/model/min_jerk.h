#pragma once

#include <algorithm>

namespace armsim::sim {

/// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1] (τ clamped) and its derivatives with
/// respect to τ: the shape of every scripted move, field disturbance ramp and bench turn.
struct Blend {
  double s, ds, dds;
};

inline Blend MinimumJerkBlend(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  return {t3 * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - 2.0 * tau + t2),
          60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2)};
}

}  // namespace armsim::sim
