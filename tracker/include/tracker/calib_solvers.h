#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tracker/accel_calibration.h"

/// Accelerometer calibration solvers (the paper, §1; docs/calibration.md). All take pose averages
/// in g (one static pose each, sensor frame), return a CalibrationResult (status + message, never
/// a silent number: degenerate pose sets give kIllConditioned) and are deterministic for a seed.
/// Invalid params throw std::invalid_argument naming the field (before any work).
namespace armsim::tracker {

/// The search box of the two ant-colony solvers, around the ideal sensor (C = K = I, b = 0).
/// kFull12 boxes K, kUpper9 boxes C; candidates are clamped into it.
struct CalibSearchBox {
  double scale_halfwidth = 0.2;   ///< diagonal of K (or C) in [1 − w, 1 + w]; default 0.2
  double cross_halfwidth = 0.1;   ///< off-diagonal entries in [−w, w]; default 0.1
  double bias_halfwidth_g = 0.3;  ///< bias entries in [−w, w] g; default 0.3 g (ADXL345 ±0.25)
  void Validate() const;          ///< throws ParamError naming the field
  /// Lower and upper bounds of the parameter vector of p.
  void Bounds(CalibParameterisation p, Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;
};

// ---------------------------------------------------------------------------------------------
/// Levenberg–Marquardt on the magnitude residuals r_i = 1 − |C(a_m,i − b)| (objective kSquared),
/// analytic Jacobian, seeded by FitEllipsoidLinear. Own implementation (Eigen only; see
/// docs/calibration.md): damping λ multiplied by 10 on a rejected step and divided by 10 on an
/// accepted one, normal equations (JᵀJ + λ·diag(JᵀJ)) solved by LDLT. kFull12 works too: its 3
/// null directions (rotations of K) are held by the damping.
struct LmParams {
  CalibParameterisation parameterisation = CalibParameterisation::kUpper9;  ///< default upper9
  int max_iterations = 100;                                                 ///< default 100
  double initial_lambda = 1e-3;  ///< default 1e-3, relative to diag(JᵀJ)
  double step_tol = 1e-12;       ///< converged when |Δx| ≤ step_tol·(|x| + step_tol)
  double gradient_tol = 1e-14;   ///< converged when max |Jᵀr| ≤ gradient_tol
  double cost_rel_tol = 1e-15;   ///< converged when the cost falls by less than this fraction
  CalibDataCheckParams data_check;
  void Validate() const;
};
/// seed is unused (LM is deterministic); kept so all solvers share one signature.
CalibrationResult FitLm(const std::vector<Eigen::Vector3d>& pose_averages_g,
                        const LmParams& params = {}, std::uint64_t seed = 0);

// ---------------------------------------------------------------------------------------------
/// ACOR, ant colony optimisation for continuous domains (Socha & Dorigo 2008): an archive of k
/// solutions sorted by objective, rank weights w_l ∝ exp(−(l−1)²/(2q²k²)); each of m ants picks
/// a solution l by weight and samples every coordinate from N(s_l, σ), σ = ξ·mean |s_e − s_l|
/// over the archive; the archive keeps the k best. Initial archive uniform in the search box.
/// Converged when (f_worst − f_best) of the archive ≤ archive_tol·|f_best| + 1e-300 (the
/// parameter spread is not tested: in kFull12 the archive may spread along the 3 null directions).
/// A result with a parameter on the box boundary is kDiverged, as for AcoPaperParams.
struct AcorParams {
  CalibParameterisation parameterisation = CalibParameterisation::kUpper9;  ///< default upper9
  CalibObjective objective = CalibObjective::kSquared;  ///< default squared (see docs)
  int archive_size = 50;                                ///< k, default 50 (Socha & Dorigo)
  int ants = 2;                ///< m, new solutions per iteration, default 2
  double q = 1e-4;             ///< locality of the rank weights, default 1e-4
  double xi = 0.85;            ///< ξ, spread factor of the kernels, default 0.85
  int max_iterations = 20000;  ///< default 20000 (40000 evaluations)
  double archive_tol = 1e-9;   ///< relative objective spread of the archive, default 1e-9
  CalibSearchBox box;
  CalibDataCheckParams data_check;
  void Validate() const;
};
CalibrationResult FitAcor(const std::vector<Eigen::Vector3d>& pose_averages_g,
                          const AcorParams& params = {}, std::uint64_t seed = 0);

// ---------------------------------------------------------------------------------------------
/// The paper's ACO as described (§1, after Huang et al. 2013):
/// 1. n_ants ants at uniform random positions in the search box; pheromone τ_i = φ(f_i).
/// 2. Each iteration, for each ant that is not the best: P_i = (τ_i − τ_best)/τ_best against
///    u ~ U(0,1): P_i > u → global search (a uniform jump in the box), else local search: a move
///    toward the best, x + U(0,1)·(x_best − x), plus a Gaussian step of local_step·(box width),
///    the step shrinking by local_step_decay each iteration. The best ant searches locally.
///    A move is kept only if it lowers the ant's objective (greedy).
/// 3. τ_i ← (1 − ρ)τ_i + φ(f_i).
/// 4. Stop when the best objective has not changed (by more than unchanged_rel_tol, relative)
///    for unchanged_iterations consecutive iterations (status kStalled: the paper's rule does not
///    test optimality) or at max_iterations (kIterationCap).
/// Pheromone fitness φ: the rule needs τ > 0. φ(f) = f + 1e-12 for kAbs and kSquared (≥ 0 already);
/// φ(f) = exp(f) for kSigned, whose values go negative (monotone, so "best" is unchanged).
/// A result with a parameter on the search-box boundary is reported kDiverged: the objective
/// pushed out of the box (kSigned does this: it is unbounded below).
struct AcoPaperParams {
  CalibParameterisation parameterisation = CalibParameterisation::kFull12;  ///< default: paper's
  CalibObjective objective = CalibObjective::kAbs;  ///< default abs (see docs/calibration.md)
  int n_ants = 100;                                 ///< default 100 (paper)
  double rho = 0.5;                 ///< pheromone evaporation ρ, default 0.5 (not given)
  double local_step = 0.05;         ///< σ of the local step as a fraction of the box, default 0.05
  double local_step_decay = 0.97;   ///< per-iteration shrink of the local step, default 0.97
  int unchanged_iterations = 10;    ///< default 10 (paper)
  double unchanged_rel_tol = 1e-9;  ///< "unchanged": relative improvement below this
  int max_iterations = 300;         ///< default 300
  CalibSearchBox box;
  CalibDataCheckParams data_check;
  void Validate() const;
};
CalibrationResult FitAcoPaper(const std::vector<Eigen::Vector3d>& pose_averages_g,
                              const AcoPaperParams& params = {}, std::uint64_t seed = 0);

}  // namespace armsim::tracker
