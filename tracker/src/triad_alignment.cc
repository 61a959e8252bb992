#include "tracker/triad_alignment.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::tracker {

namespace {

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string Num(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

/// (JᵀJ + λ·diag(JᵀJ)) Δ = −Jᵀr, the diagonal floored so that a zero column still damps.
Eigen::VectorXd DampedStep(const Eigen::MatrixXd& A, const Eigen::VectorXd& g, double lambda) {
  const Eigen::VectorXd diag =
      A.diagonal().cwiseMax(1e-12 * std::max(A.diagonal().maxCoeff(), 1e-300));
  Eigen::MatrixXd damped = A;
  damped.diagonal() += lambda * diag;
  return damped.ldlt().solve(-g);
}

/// What the damped Gauss–Newton loop shared by both fits ended with.
struct LoopEnd {
  CalibStatus status = CalibStatus::kIterationCap;
  std::string why = "iteration cap reached";
  int iterations = 0;
  double cost = 0.0;  ///< ½‖r‖² at the accepted point
};

/// Levenberg–Marquardt iterations on the caller's residuals r and Jacobian J (read through the
/// references at every iteration). try_step(Δ) evaluates the candidate Δ from the current point
/// and returns its cost ½‖r‖²; accept() makes the last tried candidate the current point and
/// refreshes r and J. A candidate is taken when its cost is finite and not higher; λ then drops
/// tenfold (floor 1e-12), else it rises tenfold until 1e16. Ends on a step below step_tol, a
/// relative cost decrease below cost_rel_tol, no descent at any damping, max_iterations, or
/// (after the first iteration) a candidate whose linearised decrease −gᵀΔ − ½ΔᵀJᵀJΔ is below
/// cost_rounding_rel of the cost: the cost's rounding would hide it, so it is not evaluated.
template <class Params, class TryStep, class Accept>
LoopEnd DampedGaussNewton(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Params& params,
                          TryStep&& try_step, Accept&& accept, double cost_rounding_rel = 0.0) {
  LoopEnd end;
  end.cost = 0.5 * r.squaredNorm();
  double lambda = params.initial_lambda;
  int iter = 0;
  for (; iter < params.max_iterations; ++iter) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false;
    while (lambda < 1e16) {
      const Eigen::VectorXd dx = DampedStep(A, g, lambda);
      // the decrease the linearised model promises: below the cost's own rounding no step can
      // show a decrease the test would count, so trying it (a pass over the data, rejected on
      // rounding and retried at more damping) is not needed
      const double promised = -g.dot(dx) - 0.5 * dx.dot(A * dx);
      if (iter > 0 && promised <= cost_rounding_rel * end.cost) {
        end.status = CalibStatus::kConverged;
        end.why = "a step would lower the cost by less than its rounding";
        accepted = true;
        break;
      }
      const double cost_new = try_step(dx);
      if (std::isfinite(cost_new) && cost_new <= end.cost) {
        const double drop = end.cost > 0.0 ? (end.cost - cost_new) / end.cost : 0.0;
        end.cost = cost_new;
        lambda = std::max(lambda / 10.0, 1e-12);
        accept();
        accepted = true;
        if (dx.norm() <= params.step_tol) {
          end.status = CalibStatus::kConverged;
          end.why = "step below step_tol";
        } else if (drop <= params.cost_rel_tol) {
          end.status = CalibStatus::kConverged;
          end.why = "relative cost decrease below cost_rel_tol";
        }
        break;
      }
      lambda *= 10.0;
    }
    if (!accepted) {
      end.status = CalibStatus::kConverged;
      end.why = "no descent step at any damping (minimum to rounding)";
      break;
    }
    if (end.status == CalibStatus::kConverged) {
      ++iter;
      break;
    }
  }
  end.iterations = iter;
  return end;
}

// --- magnetometer → accelerometer -------------------------------------------------------------

/// r_i = â_i·R m̂_i − c and, if J, ∂r/∂(δ, c) with R ← Exp(δ)·R: ∂r_i/∂δ = (R m̂_i × â_i)ᵀ.
void MagResiduals(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& m, const Eigen::Matrix3d& R,
                  double c, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const Eigen::Index n = a.cols();
  r->resize(n);
  if (J) J->resize(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d v = R * m.col(i);
    (*r)[i] = a.col(i).dot(v) - c;
    if (J) {
      J->block<1, 3>(i, 0) = v.cross(a.col(i)).transpose();
      (*J)(i, 3) = -1.0;
    }
  }
}

/// The rotation block's information with c eliminated: Σ (e_i − ē)(e_i − ē)ᵀ, e_i = ∂r_i/∂δ.
Observability MagObservability(const Eigen::MatrixXd& J, double sigma) {
  Observability o;
  const Eigen::MatrixXd e = J.leftCols(3);
  const Eigen::RowVector3d mean = e.colwise().mean();
  const Eigen::MatrixXd centred = e.rowwise() - mean;
  const Eigen::Matrix3d F = centred.transpose() * centred;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(F);
  o.eigenvalues = es.eigenvalues().cwiseMax(0.0);
  o.weakest_axis = es.eigenvectors().col(0);
  o.ratio = o.eigenvalues[2] > 0.0 ? std::sqrt(o.eigenvalues[0] / o.eigenvalues[2]) : 0.0;
  o.weakest_sigma_rad = o.eigenvalues[0] > 0.0 ? sigma / std::sqrt(o.eigenvalues[0]) : INFINITY;
  o.strongest_sigma_rad = o.eigenvalues[2] > 0.0 ? sigma / std::sqrt(o.eigenvalues[2]) : INFINITY;
  return o;
}

// --- gyroscope → accelerometer ------------------------------------------------------------------

/// q̇ = ½ q ⊗ (0, ω) as a 4-vector (w, x, y, z).
Eigen::Vector4d QuatRate(const Eigen::Vector4d& q, const Eigen::Vector3d& w) {
  // q ⊗ (0, w): scalar −q_v·w, vector q_w·w + q_v × w
  const Eigen::Vector3d qv = q.tail<3>();
  Eigen::Vector4d out;
  out[0] = -qv.dot(w);
  out.tail<3>() = q[0] * w + qv.cross(w);
  return 0.5 * out;
}

struct PreparedMove {
  const GyroMove* move = nullptr;
  Eigen::Vector3d up_begin, up_end;  // unit
};

/// r (3 per move) = q_begin_end(T)·â_end − â_begin.
void GyroResiduals(const std::vector<PreparedMove>& moves, const Eigen::Matrix3d& T,
                   const Eigen::Vector3d& b, Eigen::VectorXd* r) {
  r->resize(3 * static_cast<Eigen::Index>(moves.size()));
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const PreparedMove& p = moves[k];
    const Eigen::Quaterniond q = IntegrateRates(p.move->t_s, p.move->gyr_radps, T, b);
    r->segment<3>(3 * static_cast<Eigen::Index>(k)) = q * p.up_end - p.up_begin;
  }
}

Eigen::Matrix3d FromVec(const Eigen::VectorXd& x) {
  Eigen::Matrix3d T;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T(i, j) = x[3 * i + j];
  return T;
}

Eigen::VectorXd ToVec(const Eigen::Matrix3d& T) {
  Eigen::VectorXd x(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) x[3 * i + j] = T(i, j);
  return x;
}

/// The residuals and their Jacobian in one pass: r = q·â_end − â_begin, so
/// δr = δθ_begin × (q·â_end) = −[q·â_end]× M·vec(δT).
void GyroJacobian(const std::vector<PreparedMove>& moves, const Eigen::VectorXd& x,
                  const Eigen::Vector3d& b, Eigen::VectorXd* r, Eigen::MatrixXd* J,
                  long* evaluations) {
  const Eigen::Matrix3d T = FromVec(x);
  r->resize(3 * static_cast<Eigen::Index>(moves.size()));
  J->resize(3 * static_cast<Eigen::Index>(moves.size()), 9);
  Eigen::Matrix<double, 3, 9> M;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const PreparedMove& p = moves[k];
    const Eigen::Quaterniond q =
        IntegrateRatesWithSensitivity(p.move->t_s, p.move->gyr_radps, T, b, &M);
    const Eigen::Vector3d v = q * p.up_end;
    const Eigen::Index row = 3 * static_cast<Eigen::Index>(k);
    r->segment<3>(row) = v - p.up_begin;
    Eigen::Matrix3d skew;
    skew << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    J->block<3, 9>(row, 0) = -skew * M;
  }
  *evaluations += 1;
}

double Rcond(const Eigen::MatrixXd& J) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const Eigen::VectorXd s = svd.singularValues();
  return s.size() > 0 && s[0] > 0.0 ? s[s.size() - 1] / s[0] : 0.0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void MagAccelAlignmentParams::Validate() const {
  if (max_iterations < 1)
    throw ParamError("MagAccelAlignmentParams", "max_iterations", "must be >= 1");
  if (!(initial_lambda > 0.0))
    throw ParamError("MagAccelAlignmentParams", "initial_lambda", "must be > 0");
  if (!(step_tol >= 0.0)) throw ParamError("MagAccelAlignmentParams", "step_tol", "must be >= 0");
  if (!(cost_rel_tol >= 0.0))
    throw ParamError("MagAccelAlignmentParams", "cost_rel_tol", "must be >= 0");
  if (min_poses < 5)
    throw ParamError("MagAccelAlignmentParams", "min_poses", "must be >= 5 (4 unknowns)");
  if (!(distinct_angle_rad >= 0.0) || !(distinct_angle_rad < 1.0))
    throw ParamError("MagAccelAlignmentParams", "distinct_angle_rad", "must be in [0, 1) rad");
  if (!(min_observability >= 0.0) || !(min_observability < 1.0))
    throw ParamError("MagAccelAlignmentParams", "min_observability", "must be in [0, 1)");
}

MagAccelAlignmentResult FitMagToAccelRotation(const std::vector<Eigen::Vector3d>& acc,
                                              const std::vector<Eigen::Vector3d>& mag,
                                              const MagAccelAlignmentParams& params) {
  params.Validate();
  MagAccelAlignmentResult res;
  if (acc.size() != mag.size()) {
    res.message = "accelerometer and magnetometer pose counts differ (" +
                  std::to_string(acc.size()) + " vs " + std::to_string(mag.size()) + ")";
    return res;
  }
  const auto n = static_cast<Eigen::Index>(acc.size());
  res.poses = static_cast<int>(n);
  Eigen::Matrix3Xd a(3, n), m(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!AllFinite(acc[k]) || !AllFinite(mag[k]) || !(acc[k].norm() > 0.0) ||
        !(mag[k].norm() > 0.0)) {
      res.message = "pose " + std::to_string(i) + " is zero or not finite";
      return res;
    }
    a.col(i) = acc[k].normalized(), m.col(i) = mag[k].normalized();
  }
  // distinct poses: by their up direction (a turn about up alone changes nothing the fit sees
  // only if the field turns with it; counting ups is the conservative test)
  int distinct = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    bool seen = false;
    for (Eigen::Index j = 0; j < i && !seen; ++j)
      seen = std::atan2(a.col(i).cross(a.col(j)).norm(), a.col(i).dot(a.col(j))) <
             params.distinct_angle_rad;
    distinct += seen ? 0 : 1;
  }
  if (distinct < params.min_poses) {
    res.message = std::to_string(distinct) + " distinct poses, fewer than min_poses (" +
                  std::to_string(params.min_poses) + ")";
    return res;
  }

  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double c = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) c += a.col(i).dot(m.col(i));
  c /= static_cast<double>(n);
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd J;
  MagResiduals(a, m, R, c, &r, &J);
  res.initial_rms_residual = std::sqrt(r.squaredNorm() / static_cast<double>(n));
  const double dof = std::max(1.0, static_cast<double>(n - 4));
  // refuse a pose set whose rotation is not determined before fitting it (the observability of a
  // small rotation barely changes along the way: it is checked again at the result)
  {
    const Observability o = MagObservability(J, 1.0);
    if (!(o.ratio >= params.min_observability)) {
      res.observability = o;
      res.message = "the poses do not determine the rotation about the axis (" +
                    Num(o.weakest_axis.x()) + ", " + Num(o.weakest_axis.y()) + ", " +
                    Num(o.weakest_axis.z()) + "): observability " + Num(o.ratio) +
                    " < min_observability " + Num(params.min_observability) +
                    " (all poses turned about one axis?)";
      return res;
    }
  }

  Eigen::Matrix3d R_new;
  double c_new = 0.0;
  const LoopEnd end = DampedGaussNewton(
      r, J, params,
      [&](const Eigen::VectorXd& dx) {
        R_new = QuatFromRotationVector(dx.head<3>()).toRotationMatrix() * R;
        c_new = c + dx[3];
        MagResiduals(a, m, R_new, c_new, &r_new, nullptr);
        return 0.5 * r_new.squaredNorm();
      },
      [&] {
        R = R_new, c = c_new;
        MagResiduals(a, m, R, c, &r, &J);
      });
  const double cost = end.cost;
  const CalibStatus status = end.status;
  const std::string& why = end.why;
  const int iter = end.iterations;
  // re-orthonormalise against rounding over the products
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  res.R_A_M = R;
  res.cos_angle = c;
  res.iterations = iter;
  res.rms_residual = std::sqrt(r.squaredNorm() / static_cast<double>(n));
  res.observability = MagObservability(J, std::sqrt(r.squaredNorm() / dof));
  if (!std::isfinite(cost)) {
    res.status = CalibStatus::kDiverged;
    res.message = "the residuals are not finite";
  } else if (!(res.observability.ratio >= params.min_observability)) {
    res.status = CalibStatus::kIllConditioned;
    res.message = "at the result the rotation's observability " + Num(res.observability.ratio) +
                  " < min_observability " + Num(params.min_observability);
  } else {
    res.status = status;
    res.message = why + " after " + std::to_string(iter) + " iterations";
  }
  return res;
}

// ---------------------------------------------------------------------------------------------

std::vector<GyroMove> MovesBetweenIntervals(const std::vector<ImuSample>& samples,
                                            const std::vector<StaticInterval>& intervals,
                                            const std::vector<Eigen::Vector3d>& acc_at_rest) {
  if (acc_at_rest.size() != intervals.size())
    throw std::invalid_argument("acc_at_rest must have one entry per interval");
  std::vector<GyroMove> moves;
  std::size_t j = 0;
  for (std::size_t k = 0; k + 1 < intervals.size(); ++k) {
    const double t0 = intervals[k].t_end_s, t1 = intervals[k + 1].t_begin_s;
    if (!(t1 > t0)) throw std::invalid_argument("intervals must be in time order");
    GyroMove mv;
    mv.acc_begin = acc_at_rest[k];
    mv.acc_end = acc_at_rest[k + 1];
    while (j < samples.size() && samples[j].t_s < t0 - 1e-9) ++j;
    for (std::size_t i = j; i < samples.size() && samples[i].t_s <= t1 + 1e-9; ++i) {
      mv.t_s.push_back(samples[i].t_s);
      mv.gyr_radps.push_back(samples[i].gyr_radps);
    }
    moves.push_back(std::move(mv));
  }
  return moves;
}

Eigen::Quaterniond IntegrateRates(const std::vector<double>& t_s,
                                  const std::vector<Eigen::Vector3d>& gyr_radps,
                                  const Eigen::Matrix3d& T, const Eigen::Vector3d& bias_radps) {
  Eigen::Vector4d q(1.0, 0.0, 0.0, 0.0);  // (w, x, y, z)
  const std::size_t n = std::min(t_s.size(), gyr_radps.size());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t_s[i + 1] - t_s[i];
    const Eigen::Vector3d w0 = T * (gyr_radps[i] - bias_radps);
    const Eigen::Vector3d w1 = T * (gyr_radps[i + 1] - bias_radps);
    const Eigen::Vector3d wm = 0.5 * (w0 + w1);  // the rate is linear between samples
    const Eigen::Vector4d k1 = QuatRate(q, w0);
    const Eigen::Vector4d k2 = QuatRate(q + 0.5 * h * k1, wm);
    const Eigen::Vector4d k3 = QuatRate(q + 0.5 * h * k2, wm);
    const Eigen::Vector4d k4 = QuatRate(q + h * k3, w1);
    q += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    q.normalize();
  }
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

Eigen::Quaterniond IntegrateRatesWithSensitivity(const std::vector<double>& t_s,
                                                 const std::vector<Eigen::Vector3d>& gyr_radps,
                                                 const Eigen::Matrix3d& T, const Eigen::Vector3d& b,
                                                 Eigen::Matrix<double, 3, 9>* M) {
  M->setZero();
  Eigen::Vector4d q(1.0, 0.0, 0.0, 0.0);  // (w, x, y, z)
  const std::size_t n = std::min(t_s.size(), gyr_radps.size());
  Eigen::Vector3d u0 =
      gyr_radps.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(gyr_radps[0] - b);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t_s[i + 1] - t_s[i];
    const Eigen::Vector3d u1 = gyr_radps[i + 1] - b;
    const Eigen::Vector3d w0 = T * u0, w1 = T * u1, wm = 0.5 * (w0 + w1);
    const Eigen::Vector4d k1 = QuatRate(q, w0);
    const Eigen::Vector4d k2 = QuatRate(q + 0.5 * h * k1, wm);
    const Eigen::Vector4d k3 = QuatRate(q + 0.5 * h * k2, wm);
    const Eigen::Vector4d k4 = QuatRate(q + h * k3, w1);
    Eigen::Vector4d q1 = q + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    q1.normalize();
    const Eigen::Vector4d mid = (q + q1).normalized();
    const Eigen::Matrix3d R = Eigen::Quaterniond(mid[0], mid[1], mid[2], mid[3]).toRotationMatrix();
    const Eigen::Vector3d hu = (0.5 * h) * (u0 + u1);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M->col(3 * r + c) += hu[c] * R.col(r);
    q = q1;
    u0 = u1;
  }
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

void GyroAlignmentParams::Validate() const {
  if (max_iterations < 1) throw ParamError("GyroAlignmentParams", "max_iterations", "must be >= 1");
  if (!(initial_lambda > 0.0))
    throw ParamError("GyroAlignmentParams", "initial_lambda", "must be > 0");
  if (!(step_tol >= 0.0)) throw ParamError("GyroAlignmentParams", "step_tol", "must be >= 0");
  if (!(cost_rel_tol >= 0.0))
    throw ParamError("GyroAlignmentParams", "cost_rel_tol", "must be >= 0");
  if (min_moves < 5)
    throw ParamError("GyroAlignmentParams", "min_moves", "must be >= 5 (9 unknowns, 2 per move)");
  if (!(min_move_angle_rad >= 0.0) || !(min_move_angle_rad < 3.14159265358979323846))
    throw ParamError("GyroAlignmentParams", "min_move_angle_rad", "must be in [0, π)");
  if (!(saturation_radps >= 0.0) || !std::isfinite(saturation_radps))
    throw ParamError("GyroAlignmentParams", "saturation_radps", "must be >= 0");
  if (!(min_rcond >= 0.0) || !(min_rcond < 1.0))
    throw ParamError("GyroAlignmentParams", "min_rcond", "must be in [0, 1)");
}

GyroAlignmentResult FitGyroToAccel(const std::vector<GyroMove>& moves,
                                   const Eigen::Vector3d& bias_radps,
                                   const GyroAlignmentParams& params) {
  params.Validate();
  GyroAlignmentResult res;
  if (!bias_radps.allFinite()) {
    res.message = "the gyro offset is not finite";
    return res;
  }
  std::vector<PreparedMove> used;
  int counted = 0;
  for (const GyroMove& mv : moves) {
    if (mv.t_s.size() != mv.gyr_radps.size() || mv.t_s.size() < 2) continue;
    if (!AllFinite(mv.acc_begin) || !AllFinite(mv.acc_end) || !(mv.acc_begin.norm() > 0.0) ||
        !(mv.acc_end.norm() > 0.0))
      continue;
    bool ok = true, clipped = false;
    for (std::size_t i = 0; i < mv.t_s.size() && ok; ++i) {
      ok = std::isfinite(mv.t_s[i]) && mv.gyr_radps[i].allFinite() &&
           (i == 0 || mv.t_s[i] > mv.t_s[i - 1]);
      if (ok && params.saturation_radps > 0.0 &&
          mv.gyr_radps[i].cwiseAbs().maxCoeff() >= params.saturation_radps)
        clipped = true;
    }
    if (!ok) continue;
    if (clipped) {
      ++res.moves_saturated;
      continue;
    }
    PreparedMove p{&mv, mv.acc_begin.normalized(), mv.acc_end.normalized()};
    const double angle = std::atan2(p.up_begin.cross(p.up_end).norm(), p.up_begin.dot(p.up_end));
    if (angle >= params.min_move_angle_rad) ++counted;
    used.push_back(p);
  }
  res.moves_used = static_cast<int>(used.size());
  std::size_t samples_integrated = 0;
  for (const PreparedMove& p : used) samples_integrated += p.move->t_s.size();
  if (counted < params.min_moves) {
    res.message = std::to_string(counted) + " usable moves that turn \"up\" by at least " +
                  Num(params.min_move_angle_rad * kDegPerRad) + "°, fewer than min_moves (" +
                  std::to_string(params.min_moves) + ")" +
                  (res.moves_saturated > 0
                       ? "; " + std::to_string(res.moves_saturated) + " dropped as clipped"
                       : std::string());
    return res;
  }
  const double m = static_cast<double>(used.size());
  Eigen::VectorXd x = ToVec(Eigen::Matrix3d::Identity());
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd J;
  long evaluations = 0;
  GyroJacobian(used, x, bias_radps, &r, &J, &evaluations);
  res.initial_rms_residual_rad = std::sqrt(r.squaredNorm() / m);
  const double rcond0 = Rcond(J);
  if (!(rcond0 >= params.min_rcond)) {
    res.rcond = rcond0;
    res.message = "the moves do not determine T: rcond " + Num(rcond0) + " < min_rcond " +
                  Num(params.min_rcond) + " (all moves about one axis?)";
    return res;
  }
  Eigen::VectorXd x_new;
  const LoopEnd end = DampedGaussNewton(
      r, J, params,
      [&](const Eigen::VectorXd& dx) {
        x_new = x + dx;
        GyroResiduals(used, FromVec(x_new), bias_radps, &r_new);
        ++evaluations;
        return 0.5 * r_new.squaredNorm();
      },
      [&] {
        x = x_new;
        GyroJacobian(used, x, bias_radps, &r, &J, &evaluations);  // r as r_new, with J
      },
      // each integration step rounds at ε; over every sample of every move that bounds the
      // cost's relative rounding
      std::numeric_limits<double>::epsilon() * static_cast<double>(samples_integrated));
  const double cost = end.cost;
  const CalibStatus status = end.status;
  const std::string& why = end.why;
  const int iter = end.iterations;
  res.T = FromVec(x);
  res.iterations = iter;
  res.evaluations = evaluations;
  res.rms_residual_rad = std::sqrt(r.squaredNorm() / m);
  res.rcond = std::min(rcond0, Rcond(J));
  {
    const double s2 = r.squaredNorm() / std::max(1.0, 2.0 * m - 9.0);
    const Eigen::VectorXd var =
        (J.transpose() * J).ldlt().solve(Eigen::MatrixXd::Identity(9, 9)).diagonal() * s2;
    res.T_sigma = FromVec(var.cwiseMax(0.0).cwiseSqrt());
  }
  if (!std::isfinite(cost) || !res.T.allFinite()) {
    res.status = CalibStatus::kDiverged;
    res.message = "the residuals are not finite";
  } else if (std::abs(res.T.determinant()) < 0.5 || std::abs(res.T.determinant()) > 2.0) {
    res.status = CalibStatus::kDiverged;
    res.message = "det T = " + Num(res.T.determinant()) + ": not a gyro correction";
  } else if (!(res.rcond >= params.min_rcond)) {
    res.status = CalibStatus::kIllConditioned;
    res.message = "at the result rcond " + Num(res.rcond) + " < min_rcond " + Num(params.min_rcond);
  } else {
    res.status = status;
    res.message = why + " after " + std::to_string(iter) + " iterations, " +
                  std::to_string(used.size()) + " moves";
  }
  return res;
}

}  // namespace armsim::tracker
