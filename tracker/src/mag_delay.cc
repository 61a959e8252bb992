#include "tracker/mag_delay.h"

#include <algorithm>
#include <cmath>

namespace armsim::tracker {

void MagDelayEstimator::Reset() { *this = MagDelayEstimator(); }

void MagDelayEstimator::ReverseTime() {
  s_jr_ = -s_jr_;
  delay_s_ = -delay_s_;
  newest_ = -1;
  count_ = 0;
}

void MagDelayEstimator::Add(const Eigen::Quaterniond& q_world_sensor, const Eigen::Vector3d& mag_uT,
                            const Eigen::Vector3d& rate_radps, double t_s, double dt_s, bool usable,
                            const Settings& s) {
  const Entry now{q_world_sensor, mag_uT, rate_radps.cross(mag_uT), t_s, usable};
  if (count_ > 0 && usable && dt_s > 0.0) {
    // the newest remembered sample at least a window back
    const int lag = std::clamp(static_cast<int>(std::lround(s.window_s / dt_s)), 1, count_);
    const Entry& old = ring_[(newest_ - lag + 1 + kCapacity) % kCapacity];
    if (old.usable && t_s - old.t_s < 2.0 * s.window_s + dt_s) {  // no gap in between
      // R_iᵀ·R_j: the sensor frame at t_j seen from the one at t_i
      const Eigen::Quaterniond rel = q_world_sensor.conjugate() * old.q;
      const Eigen::Vector3d r = now.m - rel * old.m;
      const Eigen::Vector3d j = now.u - rel * old.u;
      const double keep = std::exp(-dt_s / s.memory_s);
      s_jj_ = keep * s_jj_ + j.squaredNorm();
      s_jr_ = keep * s_jr_ + j.dot(r);
      s_rr_ = keep * s_rr_ + r.squaredNorm();
      n_ = keep * n_ + 3.0;  // components
      // residual variance per component about the fitted delay (at least a tiny floor)
      const double fit = s_jj_ > 0.0 ? s_jr_ * s_jr_ / s_jj_ : 0.0;
      const double var = std::max((s_rr_ - fit) / std::max(n_ - 1.0, 1.0), 1e-12);
      const double prior_info = var / (s.prior_sd_s * s.prior_sd_s);
      delay_s_ = std::clamp(s_jr_ / (s_jj_ + prior_info), -s.max_abs_s, s.max_abs_s);
      sd_s_ = std::sqrt(var / (s_jj_ + prior_info));
    }
  }
  newest_ = (newest_ + 1) % kCapacity;
  ring_[newest_] = now;
  count_ = std::min(count_ + 1, kCapacity - 1);
}

}  // namespace armsim::tracker
