#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tracker/calib_solvers.h"
#include "tracker/param_error.h"

namespace armsim::tracker {

void LmParams::Validate() const {
  if (max_iterations < 1) throw ParamError("LmParams", "max_iterations", "must be >= 1");
  if (!(initial_lambda > 0.0)) throw ParamError("LmParams", "initial_lambda", "must be > 0");
  if (!(step_tol >= 0.0)) throw ParamError("LmParams", "step_tol", "must be >= 0");
  if (!(gradient_tol >= 0.0)) throw ParamError("LmParams", "gradient_tol", "must be >= 0");
  if (!(cost_rel_tol >= 0.0)) throw ParamError("LmParams", "cost_rel_tol", "must be >= 0");
  data_check.Validate();
}

CalibrationResult FitLm(const std::vector<Eigen::Vector3d>& pose_averages_g, const LmParams& params,
                        std::uint64_t /*seed*/) {
  params.Validate();
  const CalibParameterisation p = params.parameterisation;
  CalibrationResult result = FitEllipsoidLinear(pose_averages_g, params.data_check);
  result.parameterisation = p;
  result.objective_kind = CalibObjective::kSquared;
  if (result.status == CalibStatus::kIllConditioned) return result;

  const Eigen::Matrix3Xd poses = PackPoses(pose_averages_g);
  const double n = static_cast<double>(poses.cols());
  Eigen::VectorXd x = ToParameters(p, result.calibration);
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd J;
  MagnitudeResiduals(p, x, poses, &r, &J);
  long evaluations = 1;
  double cost = 0.5 * r.squaredNorm();
  double lambda = params.initial_lambda;
  CalibStatus status = CalibStatus::kIterationCap;
  std::string why = "iteration cap reached";
  int iter = 0;
  for (; iter < params.max_iterations; ++iter) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    if (g.cwiseAbs().maxCoeff() <= params.gradient_tol) {
      status = CalibStatus::kConverged;
      why = "gradient below gradient_tol";
      break;
    }
    const Eigen::VectorXd diag = A.diagonal().cwiseMax(1e-12 * A.diagonal().maxCoeff());
    bool accepted = false;
    while (lambda < 1e16) {
      Eigen::MatrixXd damped = A;
      damped.diagonal() += lambda * diag;
      const Eigen::VectorXd dx = damped.ldlt().solve(-g);
      const Eigen::VectorXd x_new = x + dx;
      MagnitudeResiduals(p, x_new, poses, &r_new, nullptr);
      ++evaluations;
      const double cost_new = 0.5 * r_new.squaredNorm();
      if (std::isfinite(cost_new) && cost_new < cost) {
        const double drop = (cost - cost_new) / cost;
        x = x_new;
        cost = cost_new;
        lambda = std::max(lambda / 10.0, 1e-12);
        MagnitudeResiduals(p, x, poses, &r, &J);
        accepted = true;
        if (dx.norm() <= params.step_tol * (x.norm() + params.step_tol)) {
          status = CalibStatus::kConverged;
          why = "step below step_tol";
        } else if (drop <= params.cost_rel_tol) {
          status = CalibStatus::kConverged;
          why = "relative cost decrease below cost_rel_tol";
        }
        break;
      }
      lambda *= 10.0;
    }
    if (!accepted) {
      // no step lowers the cost at any damping: x is a minimum to rounding
      status = CalibStatus::kConverged;
      why = "a minimum to rounding (no step at any damping lowers the cost)";
      break;
    }
    if (status == CalibStatus::kConverged) {
      ++iter;
      break;
    }
  }
  result.calibration = FromParameters(p, x);
  result.x = x;
  result.iterations = iter;
  result.evaluations = evaluations;
  result.objective = 2.0 * cost / n;
  result.status = std::isfinite(cost) ? status : CalibStatus::kDiverged;
  std::ostringstream msg;
  // a converged fit says so first: its reason must not read like a failure
  const char* iterations = iter == 1 ? " iteration" : " iterations";
  if (result.status == CalibStatus::kConverged)
    msg << "lm (" << ToString(p) << "): converged after " << iter << iterations << ": " << why;
  else
    msg << "lm (" << ToString(p) << "): " << why << " after " << iter << iterations;
  result.message = msg.str();
  return result;
}

}  // namespace armsim::tracker
