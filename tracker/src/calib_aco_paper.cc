#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "calib_common.h"
#include "tracker/calib_solvers.h"
#include "tracker/param_error.h"

namespace armsim::tracker {

void AcoPaperParams::Validate() const {
  if (n_ants < 2) throw ParamError("AcoPaperParams", "n_ants", "must be >= 2");
  if (!(rho > 0.0 && rho <= 1.0)) throw ParamError("AcoPaperParams", "rho", "must be in (0, 1]");
  if (!(local_step > 0.0)) throw ParamError("AcoPaperParams", "local_step", "must be > 0");
  if (!(local_step_decay > 0.0 && local_step_decay <= 1.0)) {
    throw ParamError("AcoPaperParams", "local_step_decay", "must be in (0, 1]");
  }
  if (unchanged_iterations < 1) {
    throw ParamError("AcoPaperParams", "unchanged_iterations", "must be >= 1");
  }
  if (!(unchanged_rel_tol >= 0.0)) {
    throw ParamError("AcoPaperParams", "unchanged_rel_tol", "must be >= 0");
  }
  if (max_iterations < 1) throw ParamError("AcoPaperParams", "max_iterations", "must be >= 1");
  box.Validate();
  data_check.Validate();
}

namespace {

// pheromone fitness: the transition rule divides by τ_best, so τ must be positive.
double Pheromone(CalibObjective objective, double f) {
  if (objective == CalibObjective::kSigned) return std::exp(f);
  return f + 1e-12;
}

}  // namespace

CalibrationResult FitAcoPaper(const std::vector<Eigen::Vector3d>& pose_averages_g,
                              const AcoPaperParams& params, std::uint64_t seed) {
  params.Validate();
  CalibrationResult result;
  Eigen::Matrix3Xd poses;
  if (!calib_internal::StartFit(pose_averages_g, params.parameterisation, params.objective,
                                params.data_check, result, poses))
    return result;
  const CalibParameterisation p = params.parameterisation;
  const int d = ParameterCount(p);
  const int n = params.n_ants;
  Eigen::VectorXd lower, upper;
  params.box.Bounds(p, &lower, &upper);
  const Eigen::VectorXd width = upper - lower;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto evaluate = [&](const Eigen::VectorXd& x) {
    return EvaluateObjective(params.objective, FromParameters(p, x), poses);
  };
  auto random_position = [&]() {
    Eigen::VectorXd x(d);
    for (int i = 0; i < d; ++i) x[i] = lower[i] + uniform(rng) * width[i];
    return x;
  };

  // step 1: random ants, pheromone = fitness of their objective
  Eigen::MatrixXd X(d, n);
  Eigen::VectorXd f(n), tau(n);
  long evaluations = 0;
  for (int a = 0; a < n; ++a) {
    X.col(a) = random_position();
    f[a] = evaluate(X.col(a));
    tau[a] = Pheromone(params.objective, f[a]);
    ++evaluations;
  }
  Eigen::Index best = 0;
  f.minCoeff(&best);
  double best_f = f[best];
  double step = params.local_step;
  int unchanged = 0;
  CalibStatus status = CalibStatus::kIterationCap;
  std::string why = "iteration cap reached";
  int iter = 0;
  Eigen::VectorXd candidate(d);
  for (; iter < params.max_iterations; ++iter) {
    const double tau_best = tau[best];
    for (int a = 0; a < n; ++a) {
      if (a == best) {
        for (int i = 0; i < d; ++i) candidate[i] = X(i, a) + step * width[i] * normal(rng);
      } else {
        const double P = (tau[a] - tau_best) / tau_best;  // transition probability (paper, step 2)
        if (P > uniform(rng)) {
          candidate = random_position();  // global search
        } else {
          // local search: toward the best, plus a small step
          const double pull = uniform(rng);
          for (int i = 0; i < d; ++i) {
            candidate[i] = X(i, a) + pull * (X(i, best) - X(i, a)) + step * width[i] * normal(rng);
          }
        }
      }
      candidate = candidate.cwiseMax(lower).cwiseMin(upper);
      const double fc = evaluate(candidate);
      ++evaluations;
      if (fc < f[a]) {
        X.col(a) = candidate;
        f[a] = fc;
      }
    }
    // step 3: τ ← (1 − ρ)τ + f
    for (int a = 0; a < n; ++a) {
      tau[a] = (1.0 - params.rho) * tau[a] + Pheromone(params.objective, f[a]);
    }
    f.minCoeff(&best);
    step *= params.local_step_decay;
    // step 4: stop after unchanged_iterations iterations without change of the best
    const double improvement = best_f - f[best];
    if (improvement <= params.unchanged_rel_tol * std::abs(best_f)) {
      ++unchanged;
    } else {
      unchanged = 0;
    }
    best_f = f[best];
    if (unchanged >= params.unchanged_iterations) {
      ++iter;
      status = CalibStatus::kStalled;
      std::ostringstream s;
      s << "best objective unchanged for " << params.unchanged_iterations
        << " iterations (the paper's stop rule)";
      why = s.str();
      break;
    }
  }
  result.iterations = iter;
  result.evaluations = evaluations;
  std::ostringstream what;
  what << "aco_paper (" << ToString(p) << ", " << ToString(params.objective) << "): " << why
       << " after " << iter << " iterations";
  calib_internal::Finish(X.col(best), lower, upper, f[best], status, what.str(), evaluate, &result);
  return result;
}

}  // namespace armsim::tracker
