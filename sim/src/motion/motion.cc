#include "sim/motion/motion.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "tracker/rotation.h"

namespace armsim::sim {
namespace {
using tracker::kPi;
}  // namespace

MinimumJerkMotion::MinimumJerkMotion(std::vector<Waypoint> waypoints)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("motion needs at least one waypoint");
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    if (waypoints_[i].q_rad.size() != waypoints_[0].q_rad.size())
      throw std::invalid_argument("waypoints differ in size");
    if (!(waypoints_[i].t_s > waypoints_[i - 1].t_s))
      throw std::invalid_argument("waypoint times must increase");
  }
}

int MinimumJerkMotion::dof() const { return static_cast<int>(waypoints_[0].q_rad.size()); }
double MinimumJerkMotion::duration_s() const { return waypoints_.back().t_s; }

void MinimumJerkMotion::Evaluate(double t_s, double* q, double* qd, double* qdd) const {
  const int n = dof();
  // the segment [i−1, i] that holds t (binary search: motions may have many waypoints)
  auto it = std::upper_bound(waypoints_.begin(), waypoints_.end(), t_s,
                             [](double t, const Waypoint& w) { return t < w.t_s; });
  if (it == waypoints_.begin() || it == waypoints_.end()) {
    const Waypoint& w = (it == waypoints_.begin()) ? waypoints_.front() : waypoints_.back();
    for (int j = 0; j < n; ++j) q[j] = w.q_rad[j], qd[j] = 0.0, qdd[j] = 0.0;
    return;
  }
  const Waypoint& a = *(it - 1);
  const Waypoint& b = *it;
  const double T = b.t_s - a.t_s;
  const Blend bl = MinimumJerkBlend((t_s - a.t_s) / T);
  for (int j = 0; j < n; ++j) {
    const double dq = b.q_rad[j] - a.q_rad[j];
    q[j] = a.q_rad[j] + dq * bl.s;
    qd[j] = dq * bl.ds / T;
    qdd[j] = dq * bl.dds / (T * T);
  }
}

SplineMotion::SplineMotion(std::vector<Eigen::VectorXd> knots, double knot_dt_s,
                           double hold_start_s, double hold_end_s)
    : dt_s_(knot_dt_s), hold_start_s_(hold_start_s), hold_end_s_(hold_end_s) {
  const std::size_t n = knots.size();
  if (n < 2) throw std::invalid_argument("spline needs at least two knots");
  if (!(knot_dt_s > 0.0)) throw std::invalid_argument("knot spacing must be > 0");
  const Eigen::Index dof = knots[0].size();
  // one column a knot: an hour of 100 Hz knots is 25 MB here, not 36 MB of small heap blocks
  knots_.resize(dof, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) knots_.col(static_cast<Eigen::Index>(i)) = knots[i];
  knots = {};
  auto y = [&](std::size_t i) { return knots_.col(static_cast<Eigen::Index>(i)); };
  // clamped spline (zero end slopes), uniform spacing h: tridiagonal system for the second
  // derivatives M_i, solved by the Thomas algorithm for all joints at once.
  const double h = dt_s_;
  second_.resize(dof, static_cast<Eigen::Index>(n));  // holds the right-hand side, then M
  auto m = [&](std::size_t i) { return second_.col(static_cast<Eigen::Index>(i)); };
  std::vector<double> diag(n, 4.0 * h), upper(n, h);
  diag[0] = diag[n - 1] = 2.0 * h;
  m(0) = 6.0 * ((y(1) - y(0)) / h);
  m(n - 1) = -6.0 * ((y(n - 1) - y(n - 2)) / h);
  for (std::size_t i = 1; i + 1 < n; ++i)
    m(i) = 6.0 * ((y(i + 1) - y(i)) / h - (y(i) - y(i - 1)) / h);
  // forward sweep (sub-diagonal = h everywhere)
  for (std::size_t i = 1; i < n; ++i) {
    const double w = h / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    m(i) -= w * m(i - 1);
  }
  m(n - 1) = m(n - 1) / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) m(i) = (m(i) - upper[i] * m(i + 1)) / diag[i];
}

int SplineMotion::dof() const { return static_cast<int>(knots_.rows()); }

double SplineMotion::duration_s() const {
  return hold_start_s_ + dt_s_ * static_cast<double>(knots_.cols() - 1) + hold_end_s_;
}

void SplineMotion::Evaluate(double t_s, double* q, double* qd, double* qdd) const {
  const int n = dof();
  const double u = (t_s - hold_start_s_) / dt_s_;
  const double last = static_cast<double>(knots_.cols() - 1);
  if (u <= 0.0 || u >= last) {
    const Eigen::Index k = (u <= 0.0) ? 0 : knots_.cols() - 1;
    for (int j = 0; j < n; ++j) q[j] = knots_(j, k), qd[j] = 0.0, qdd[j] = 0.0;
    return;
  }
  const auto i = static_cast<Eigen::Index>(std::floor(u));
  const double h = dt_s_;
  const double b = (u - static_cast<double>(i));  // fraction into [i, i+1]
  const double a = 1.0 - b;
  for (int j = 0; j < n; ++j) {
    const double y0 = knots_(j, i), y1 = knots_(j, i + 1);
    const double m0 = second_(j, i), m1 = second_(j, i + 1);
    q[j] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    qd[j] = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
    qdd[j] = a * m0 + b * m1;
  }
}

SampledTrajectoryMotion::SampledTrajectoryMotion(std::vector<double> knot_t,
                                                 std::vector<Eigen::VectorXd> knots, double speed,
                                                 double ramp_s)
    : speed_(speed), ramp_s_(ramp_s) {
  auto d = std::make_shared<Spline>();
  d->t = std::move(knot_t);
  std::vector<double>& t_ = d->t;
  Eigen::MatrixXd &q_ = d->q, &m_ = d->m;
  const std::size_t n = t_.size();
  if (n < 2 || knots.size() != n) throw std::invalid_argument("trajectory needs ≥ 2 knots");
  if (!(speed > 0.0) || !(ramp_s >= 0.0)) throw std::invalid_argument("speed/ramp out of range");
  for (std::size_t i = 1; i < n; ++i)
    if (!(t_[i] > t_[i - 1])) throw std::invalid_argument("knot times must increase");
  const double length_s = (t_.back() - t_.front()) / speed;
  if (ramp_s > length_s) throw std::invalid_argument("ramp longer than the trajectory");
  play_s_ = length_s + ramp_s;
  const Eigen::Index dof = knots[0].size();
  q_.resize(dof, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) q_.col(static_cast<Eigen::Index>(i)) = knots[i];
  knots = {};
  // natural spline (M = 0 at both ends; the warp brings the ends to rest): the tridiagonal
  // system h_{i−1}·M_{i−1} + 2(h_{i−1} + h_i)·M_i + h_i·M_{i+1} = 6·(Δ_i − Δ_{i−1}), Δ_i the
  // slope of interval i, solved by the Thomas algorithm for all joints at once
  m_.setZero(dof, static_cast<Eigen::Index>(n));
  if (n > 2) {
    auto col = [](Eigen::MatrixXd& a, std::size_t i) {
      return a.col(static_cast<Eigen::Index>(i));
    };
    std::vector<double> diag(n, 0.0), upper(n, 0.0);
    Eigen::MatrixXd rhs(dof, static_cast<Eigen::Index>(n));
    rhs.setZero();
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
      diag[i] = 2.0 * (h0 + h1);
      upper[i] = h1;
      col(rhs, i) = 6.0 * ((col(q_, i + 1) - col(q_, i)) / h1 - (col(q_, i) - col(q_, i - 1)) / h0);
    }
    for (std::size_t i = 2; i + 1 < n; ++i) {  // forward sweep; sub-diagonal of row i = h_{i−1}
      const double w = (t_[i] - t_[i - 1]) / diag[i - 1];
      diag[i] -= w * upper[i - 1];
      col(rhs, i) -= w * col(rhs, i - 1);
    }
    col(m_, n - 2) = col(rhs, n - 2) / diag[n - 2];
    for (std::size_t i = n - 2; i-- > 1;)
      col(m_, i) = (col(rhs, i) - upper[i] * col(m_, i + 1)) / diag[i];
  }
  d_ = std::move(d);
}

void SampledTrajectoryMotion::Evaluate(double t_s, double* q, double* qd, double* qdd) const {
  // the warp: S, Ṡ, S̈ (S in played seconds at full speed)
  const double length_s = play_s_ - ramp_s_;
  double s = 0.0, sd = 0.0, sdd = 0.0;
  auto ramp_integral = [](double tau) {  // ∫₀^τ of the blend: 2.5τ⁴ − 3τ⁵ + τ⁶
    const double t4 = tau * tau * tau * tau;
    return t4 * (2.5 - 3.0 * tau + tau * tau);
  };
  if (t_s <= 0.0) {
    s = 0.0;
  } else if (t_s >= play_s_) {
    s = length_s;
  } else if (t_s < ramp_s_) {
    const double tau = t_s / ramp_s_;
    const Blend b = MinimumJerkBlend(tau);
    s = ramp_s_ * ramp_integral(tau), sd = b.s, sdd = b.ds / ramp_s_;
  } else if (t_s > play_s_ - ramp_s_) {
    const double tau = (play_s_ - t_s) / ramp_s_;
    const Blend b = MinimumJerkBlend(tau);
    s = length_s - ramp_s_ * ramp_integral(tau), sd = b.s, sdd = -b.ds / ramp_s_;
  } else {
    s = 0.5 * ramp_s_ + (t_s - ramp_s_), sd = 1.0;
  }
  const std::vector<double>& t_ = d_->t;
  const Eigen::MatrixXd &q_ = d_->q, &m_ = d_->m;
  const double u = std::clamp(t_.front() + speed_ * s, t_.front(), t_.back());
  const double ud = speed_ * sd, udd = speed_ * sdd;
  auto it = std::upper_bound(t_.begin(), t_.end(), u);
  std::size_t i = static_cast<std::size_t>(it - t_.begin());
  i = std::clamp<std::size_t>(i, 1, t_.size() - 1) - 1;  // interval [i, i + 1]
  const double h = t_[i + 1] - t_[i], a = (t_[i + 1] - u) / h, b = 1.0 - a;
  const auto ci = static_cast<Eigen::Index>(i);
  for (Eigen::Index j = 0; j < q_.rows(); ++j) {
    const double y0 = q_(j, ci), y1 = q_(j, ci + 1), m0 = m_(j, ci), m1 = m_(j, ci + 1);
    const double val =
        a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    const double d1 =
        (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
    const double d2 = a * m0 + b * m1;
    q[j] = val;
    qd[j] = d1 * ud;
    qdd[j] = d2 * ud * ud + d1 * udd;
  }
}

SequenceMotion::SequenceMotion(std::vector<std::unique_ptr<Motion>> parts)
    : parts_(std::move(parts)) {
  if (parts_.empty()) throw std::invalid_argument("a sequence needs at least one motion");
  double t = 0.0;
  for (const auto& p : parts_) {
    if (!p || p->dof() != parts_.front()->dof())
      throw std::invalid_argument("sequence parts differ in dof");
    start_.push_back(t);
    t += p->duration_s();
  }
}

void SequenceMotion::Evaluate(double t_s, double* q, double* qd, double* qdd) const {
  auto it = std::upper_bound(start_.begin(), start_.end(), t_s);
  const std::size_t k =
      it == start_.begin() ? 0 : static_cast<std::size_t>(it - start_.begin()) - 1;
  parts_[k]->Evaluate(t_s - start_[k], q, qd, qdd);
}

LaxityMotion::LaxityMotion(std::unique_ptr<Motion> inner, int joint, double rms_rad,
                           double band_lo_hz, double band_hi_hz, int components, std::uint64_t seed)
    : inner_(std::move(inner)), joint_(joint) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  // equal amplitudes A with N·A²/2 = rms²
  const double a = rms_rad * std::sqrt(2.0 / components);
  for (int i = 0; i < components; ++i) {
    const double f = (components == 1)
                         ? band_lo_hz
                         : band_lo_hz + (band_hi_hz - band_lo_hz) * i / (components - 1);
    amp_.push_back(a);
    omega_.push_back(2.0 * kPi * f);
    phase_.push_back(phase(rng));
  }
}

void LaxityMotion::Evaluate(double t_s, double* q, double* qd, double* qdd) const {
  inner_->Evaluate(t_s, q, qd, qdd);
  const double t = std::clamp(t_s, 0.0, duration_s());
  for (std::size_t i = 0; i < amp_.size(); ++i) {
    const double arg = omega_[i] * t + phase_[i];
    q[joint_] += amp_[i] * std::sin(arg);
    if (t_s >= 0.0 && t_s <= duration_s()) {
      qd[joint_] += amp_[i] * omega_[i] * std::cos(arg);
      qdd[joint_] -= amp_[i] * omega_[i] * omega_[i] * std::sin(arg);
    }
  }
}

PrefixedMotion::PrefixedMotion(std::unique_ptr<Motion> prefix, std::unique_ptr<Motion> inner)
    : prefix_(std::move(prefix)), inner_(std::move(inner)) {
  if (!prefix_ || !inner_) throw std::invalid_argument("prefixed motion needs two motions");
  if (prefix_->dof() != inner_->dof()) throw std::invalid_argument("motions differ in dof");
  prefix_s_ = prefix_->duration_s();
}

void PrefixedMotion::Evaluate(double t_s, double* q, double* qd, double* qdd) const {
  if (t_s < prefix_s_)
    prefix_->Evaluate(t_s, q, qd, qdd);
  else
    inner_->Evaluate(t_s - prefix_s_, q, qd, qdd);
}

}  // namespace armsim::sim
