#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "calib_common.h"
#include "tracker/calib_solvers.h"
#include "tracker/param_error.h"

namespace armsim::tracker {

void CalibSearchBox::Validate() const {
  if (!(scale_halfwidth > 0.0 && scale_halfwidth < 1.0)) {
    throw ParamError("CalibSearchBox", "scale_halfwidth", "must be in (0, 1)");
  }
  if (!(cross_halfwidth > 0.0)) {
    throw ParamError("CalibSearchBox", "cross_halfwidth", "must be > 0");
  }
  if (!(bias_halfwidth_g > 0.0)) {
    throw ParamError("CalibSearchBox", "bias_halfwidth_g", "must be > 0");
  }
}

void CalibSearchBox::Bounds(CalibParameterisation p, Eigen::VectorXd* lower,
                            Eigen::VectorXd* upper) const {
  const int d = ParameterCount(p);
  lower->resize(d);
  upper->resize(d);
  // diagonal entries of the matrix part
  std::vector<int> diag;
  int matrix_end = 0;
  if (p == CalibParameterisation::kFull12) {
    diag = {0, 4, 8};
    matrix_end = 9;
  } else {
    diag = {0, 3, 5};
    matrix_end = 6;
  }
  for (int i = 0; i < d; ++i) {
    double centre = 0.0, half = bias_halfwidth_g;
    if (i < matrix_end) {
      const bool is_diag = std::find(diag.begin(), diag.end(), i) != diag.end();
      centre = is_diag ? 1.0 : 0.0;
      half = is_diag ? scale_halfwidth : cross_halfwidth;
    }
    (*lower)[i] = centre - half;
    (*upper)[i] = centre + half;
  }
}

namespace calib_internal {

int BoundaryIndex(const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double tol = 1e-6 * (upper[i] - lower[i]);
    if (x[i] <= lower[i] + tol || x[i] >= upper[i] - tol) return static_cast<int>(i);
  }
  return -1;
}

void Finish(const Eigen::VectorXd& x, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
            double f, CalibStatus status, const std::string& what,
            const std::function<double(const Eigen::VectorXd&)>& evaluate,
            CalibrationResult* result) {
  result->calibration = FromParameters(result->parameterisation, x);
  result->x = x;
  result->objective = f;
  result->status = status;
  std::ostringstream msg;
  msg << what;
  int binding = -1;
  double binding_drop = 0.0;
  for (Eigen::Index i = 0; i < x.size() && binding < 0; ++i) {
    const double width = upper[i] - lower[i];
    const double tol = 1e-6 * width;
    double outward = 0.0;
    if (x[i] <= lower[i] + tol) outward = -1.0;
    if (x[i] >= upper[i] - tol) outward = 1.0;
    if (outward == 0.0) continue;
    Eigen::VectorXd beyond = x;
    beyond[i] += outward * 1e-3 * width;
    const double drop = f - evaluate(beyond);
    if (drop > 1e-6 * std::abs(f) + 1e-15) {
      binding = static_cast<int>(i);
      binding_drop = drop;
    }
  }
  if (!std::isfinite(f)) {
    result->status = CalibStatus::kDiverged;
    msg << "; objective not finite";
  } else if (binding >= 0) {
    result->status = CalibStatus::kDiverged;
    msg << "; parameter x[" << binding << "] = " << x[binding]
        << " is on the search-box boundary and the objective still falls outward (by "
        << binding_drop << " per 0.1 % of the box): the objective pushes out of the box";
  }
  result->message = msg.str();
}

}  // namespace calib_internal

void AcorParams::Validate() const {
  if (archive_size < 2) throw ParamError("AcorParams", "archive_size", "must be >= 2");
  if (ants < 1) throw ParamError("AcorParams", "ants", "must be >= 1");
  if (!(q > 0.0)) throw ParamError("AcorParams", "q", "must be > 0");
  if (!(xi > 0.0)) throw ParamError("AcorParams", "xi", "must be > 0");
  if (max_iterations < 1) throw ParamError("AcorParams", "max_iterations", "must be >= 1");
  if (!(archive_tol >= 0.0)) throw ParamError("AcorParams", "archive_tol", "must be >= 0");
  box.Validate();
  data_check.Validate();
}

CalibrationResult FitAcor(const std::vector<Eigen::Vector3d>& pose_averages_g,
                          const AcorParams& params, std::uint64_t seed) {
  params.Validate();
  CalibrationResult result;
  Eigen::Matrix3Xd poses;
  if (!calib_internal::StartFit(pose_averages_g, params.parameterisation, params.objective,
                                params.data_check, result, poses))
    return result;
  const CalibParameterisation p = params.parameterisation;
  const int d = ParameterCount(p);
  const int k = params.archive_size;
  const int m = params.ants;
  Eigen::VectorXd lower, upper;
  params.box.Bounds(p, &lower, &upper);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto evaluate = [&](const Eigen::VectorXd& x) {
    return EvaluateObjective(params.objective, FromParameters(p, x), poses);
  };

  // archive of k + m columns: the k kept and the m new, sorted by objective after each iteration
  Eigen::MatrixXd archive(d, k + m);
  std::vector<double> f(static_cast<std::size_t>(k + m));
  long evaluations = 0;
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < d; ++i) archive(i, j) = lower[i] + uniform(rng) * (upper[i] - lower[i]);
    f[static_cast<std::size_t>(j)] = evaluate(archive.col(j));
    ++evaluations;
  }
  std::vector<int> order(static_cast<std::size_t>(k + m));
  auto sort_archive = [&](int count) {
    std::iota(order.begin(), order.begin() + count, 0);
    std::sort(order.begin(), order.begin() + count, [&](int a, int b) {
      return f[static_cast<std::size_t>(a)] < f[static_cast<std::size_t>(b)];
    });
    Eigen::MatrixXd sorted(d, k + m);
    std::vector<double> fs(f.size());
    for (int j = 0; j < count; ++j) {
      sorted.col(j) = archive.col(order[static_cast<std::size_t>(j)]);
      fs[static_cast<std::size_t>(j)] =
          f[static_cast<std::size_t>(order[static_cast<std::size_t>(j)])];
    }
    archive = sorted;
    f = fs;
  };
  sort_archive(k);

  // rank weights (Socha & Dorigo eq. 8), as a cumulative table
  std::vector<double> cumulative(static_cast<std::size_t>(k));
  const double qk = params.q * k;
  double total = 0.0;
  for (int l = 0; l < k; ++l) {
    total += std::exp(-static_cast<double>(l * l) / (2.0 * qk * qk)) / (qk * std::sqrt(2.0 * M_PI));
    cumulative[static_cast<std::size_t>(l)] = total;
  }

  CalibStatus status = CalibStatus::kIterationCap;
  std::string why = "iteration cap reached";
  int iter = 0;
  for (; iter < params.max_iterations; ++iter) {
    const double spread = f[static_cast<std::size_t>(k - 1)] - f[0];
    if (spread <= params.archive_tol * std::abs(f[0]) + 1e-300) {
      status = CalibStatus::kConverged;
      why = "archive objective spread below archive_tol";
      break;
    }
    for (int a = 0; a < m; ++a) {
      const double u = uniform(rng) * total;
      const int l = static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), u) -
                                     cumulative.begin());
      const int sel = std::min(l, k - 1);
      const int col = k + a;
      for (int i = 0; i < d; ++i) {
        const double mu = archive(i, sel);
        const double sigma =
            params.xi * (archive.row(i).head(k).array() - mu).abs().sum() / (k - 1);
        archive(i, col) = std::clamp(mu + sigma * normal(rng), lower[i], upper[i]);
      }
      f[static_cast<std::size_t>(col)] = evaluate(archive.col(col));
      ++evaluations;
    }
    sort_archive(k + m);
  }
  result.iterations = iter;
  result.evaluations = evaluations;
  std::ostringstream what;
  what << "acor (" << ToString(p) << ", " << ToString(params.objective) << "): " << why << " after "
       << iter << " iterations";
  calib_internal::Finish(archive.col(0), lower, upper, f[0], status, what.str(), evaluate, &result);
  return result;
}

}  // namespace armsim::tracker
