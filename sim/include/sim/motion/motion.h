#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/model/min_jerk.h"

/// Joint-space motions played back exactly: each motion gives q(t) and its analytic first and
/// second derivatives, so the accelerations MuJoCo computes are those of the very trajectory the
/// arm follows (kinematic playback; see docs/scenarios.md for the motion kinds).
namespace armsim::sim {

/// q, q̇, q̈ in the model's joint order (one hinge = one entry), rad, rad/s, rad/s².
class Motion {
 public:
  virtual ~Motion() = default;
  virtual int dof() const = 0;
  virtual double duration_s() const = 0;
  /// Fills q, qd, qdd (each of length dof()) at time t_s; t outside [0, duration] holds the end
  /// pose at rest. Does not allocate.
  virtual void Evaluate(double t_s, double* q, double* qd, double* qdd) const = 0;
};

/// A waypoint: the arm is at `q_rad` at time `t_s`, at rest.
struct Waypoint {
  double t_s = 0.0;
  Eigen::VectorXd q_rad;
};

/// Rest-to-rest minimum-jerk segments between consecutive waypoints (Flash & Hogan 1985):
/// q = q0 + (q1 − q0)·(10τ³ − 15τ⁴ + 6τ⁵), τ = (t − t0)/(t1 − t0). Two waypoints with equal q are a
/// hold. Velocity and acceleration are zero at every waypoint, so segments join smoothly.
class MinimumJerkMotion final : public Motion {
 public:
  /// Waypoints must be non-empty, of equal size and strictly increasing in time (from 0).
  explicit MinimumJerkMotion(std::vector<Waypoint> waypoints);
  int dof() const override;
  double duration_s() const override;
  void Evaluate(double t_s, double* q, double* qd, double* qdd) const override;

 private:
  std::vector<Waypoint> waypoints_;
};

/// A clamped cubic spline per joint through knots at uniform spacing (zero velocity at both ends),
/// preceded and followed by holds. C² continuous inside; used for inverse-kinematics paths.
class SplineMotion final : public Motion {
 public:
  /// knots: q at t = hold_start_s + i·knot_dt_s, i = 0 … n−1 (n ≥ 2).
  SplineMotion(std::vector<Eigen::VectorXd> knots, double knot_dt_s, double hold_start_s,
               double hold_end_s);
  int dof() const override;
  double duration_s() const override;
  void Evaluate(double t_s, double* q, double* qd, double* qdd) const override;

 private:
  Eigen::MatrixXd knots_;   // dof × n: knot i in column i
  Eigen::MatrixXd second_;  // dof × n: the spline's second derivatives at the knots
  double dt_s_;
  double hold_start_s_;
  double hold_end_s_;
};

/// A sampled trajectory through a natural cubic spline per joint over non-uniform knots (C²), its
/// time warped so that it starts and ends at rest: with u the trajectory's own time,
/// u(t) = u₀ + speed·S(t), Ṡ rising from 0 to 1 over ramp_s by the minimum-jerk blend, 1 in
/// between, and falling back to 0 over the last ramp_s (Ṡ and S̈ are 0 at both ends, so q̇ = Q′·u̇
/// and q̈ = Q″·u̇² + Q′·ü are continuous and 0 there). The play lasts (u_end − u₀)/speed + ramp_s.
class SampledTrajectoryMotion final : public Motion {
 public:
  /// knot_t: strictly increasing, ≥ 2; knots: q at each knot (kArmDof-long vectors, rad).
  /// ramp_s ≤ (u_end − u₀)/speed; speed > 0.
  SampledTrajectoryMotion(std::vector<double> knot_t, std::vector<Eigen::VectorXd> knots,
                          double speed, double ramp_s);
  /// A copy shares the spline (a repeated play holds it once).
  SampledTrajectoryMotion(const SampledTrajectoryMotion&) = default;
  int dof() const override { return static_cast<int>(d_->q.rows()); }
  double duration_s() const override { return play_s_; }
  void Evaluate(double t_s, double* q, double* qd, double* qdd) const override;

 private:
  struct Spline {
    std::vector<double> t;
    Eigen::MatrixXd q, m;  // dof × n: knots and the spline's second derivatives there
  };
  std::shared_ptr<const Spline> d_;
  double speed_, ramp_s_, play_s_;
};

/// Motions one after the other: the second starts where the first ends in time (each should end
/// at rest on the pose the next starts from; nothing is checked).
class SequenceMotion final : public Motion {
 public:
  /// Non-empty, equal dof().
  explicit SequenceMotion(std::vector<std::unique_ptr<Motion>> parts);
  int dof() const override { return parts_.front()->dof(); }
  double duration_s() const override { return start_.back() + parts_.back()->duration_s(); }
  void Evaluate(double t_s, double* q, double* qd, double* qdd) const override;

 private:
  std::vector<std::unique_ptr<Motion>> parts_;
  std::vector<double> start_;  // each part's start time
};

/// Arm laxity (the paper's α moving): adds to one joint a band-limited random signal, the sum of
/// `components` sinusoids of equal amplitude at frequencies evenly spaced over [band_lo, band_hi]
/// with random phases — a flat spectrum of the given RMS in that band. Derivatives are analytic.
class LaxityMotion final : public Motion {
 public:
  LaxityMotion(std::unique_ptr<Motion> inner, int joint, double rms_rad, double band_lo_hz,
               double band_hi_hz, int components, std::uint64_t seed);
  int dof() const override { return inner_->dof(); }
  double duration_s() const override { return inner_->duration_s(); }
  void Evaluate(double t_s, double* q, double* qd, double* qdd) const override;

 private:
  std::unique_ptr<Motion> inner_;
  int joint_;
  std::vector<double> amp_, omega_, phase_;
};

/// `prefix`, then `inner` shifted in time by prefix's duration: q(t) = prefix(t) for t < T_p and
/// inner(t − T_p) after (T_p = prefix->duration_s()). Continuous at the join as far as the prefix
/// ends where, and as, the inner motion starts (e.g. a minimum-jerk move onto its start pose, at
/// rest, joins a motion starting at rest with zero acceleration seamlessly).
class PrefixedMotion final : public Motion {
 public:
  /// Both non-null, with equal dof().
  PrefixedMotion(std::unique_ptr<Motion> prefix, std::unique_ptr<Motion> inner);
  int dof() const override { return inner_->dof(); }
  double duration_s() const override { return prefix_s_ + inner_->duration_s(); }
  void Evaluate(double t_s, double* q, double* qd, double* qdd) const override;
  double prefix_s() const { return prefix_s_; }
  const Motion& inner() const { return *inner_; }

 private:
  std::unique_ptr<Motion> prefix_, inner_;
  double prefix_s_;
};

}  // namespace armsim::sim
