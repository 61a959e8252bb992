#include "tracker/accel_calibration.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "calib_common.h"
#include "tracker/param_error.h"

namespace armsim::tracker {

const char* ToString(CalibStatus status) {
  switch (status) {
    case CalibStatus::kConverged:
      return "converged";
    case CalibStatus::kIterationCap:
      return "iteration_cap";
    case CalibStatus::kStalled:
      return "stalled";
    case CalibStatus::kIllConditioned:
      return "ill_conditioned";
    case CalibStatus::kDiverged:
      return "diverged";
  }
  return "unknown";
}

const char* ToString(CalibObjective objective) {
  switch (objective) {
    case CalibObjective::kSigned:
      return "signed";
    case CalibObjective::kAbs:
      return "abs";
    case CalibObjective::kSquared:
      return "squared";
  }
  return "unknown";
}

const char* ToString(CalibParameterisation p) {
  return p == CalibParameterisation::kFull12 ? "full12" : "upper9";
}

bool FromString(const std::string& name, CalibObjective& out) {
  for (CalibObjective o :
       {CalibObjective::kSigned, CalibObjective::kAbs, CalibObjective::kSquared}) {
    if (name == ToString(o)) {
      out = o;
      return true;
    }
  }
  return false;
}

bool FromString(const std::string& name, CalibParameterisation& out) {
  for (CalibParameterisation p : {CalibParameterisation::kFull12, CalibParameterisation::kUpper9}) {
    if (name == ToString(p)) {
      out = p;
      return true;
    }
  }
  return false;
}

int ParameterCount(CalibParameterisation p) { return p == CalibParameterisation::kFull12 ? 12 : 9; }

AccelCalibration AccelCalibration::FromK(const Eigen::Matrix3d& K, const Eigen::Vector3d& b_g) {
  AccelCalibration cal;
  cal.K = K;
  cal.b_g = b_g;
  cal.C = K.inverse();
  return cal;
}

AccelCalibration AccelCalibration::FromC(const Eigen::Matrix3d& C, const Eigen::Vector3d& b_g) {
  AccelCalibration cal;
  cal.C = C;
  cal.b_g = b_g;
  cal.K = C.inverse();
  return cal;
}

AccelCalibration FromParameters(CalibParameterisation p, const Eigen::VectorXd& x) {
  if (x.size() != ParameterCount(p)) {
    throw std::invalid_argument("FromParameters: x has the wrong size for " +
                                std::string(ToString(p)));
  }
  if (p == CalibParameterisation::kFull12) {
    Eigen::Matrix3d K;
    K << x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8];  // eq. (5): X1..X9 row-major
    return AccelCalibration::FromK(K, x.segment<3>(9));
  }
  Eigen::Matrix3d C;
  C << x[0], x[1], x[2], 0.0, x[3], x[4], 0.0, 0.0, x[5];
  return AccelCalibration::FromC(C, x.segment<3>(6));
}

Eigen::Matrix3d UpperTriangularCorrection(const Eigen::Matrix3d& C) {
  // CᵀC = UᵀU with U upper: U is the transpose of the lower Cholesky factor.
  const Eigen::Matrix3d M = C.transpose() * C;
  const Eigen::Matrix3d L = M.llt().matrixL();
  return L.transpose();
}

Eigen::VectorXd ToParameters(CalibParameterisation p, const AccelCalibration& cal) {
  Eigen::VectorXd x(ParameterCount(p));
  if (p == CalibParameterisation::kFull12) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) x[3 * r + c] = cal.K(r, c);
    }
    x.segment<3>(9) = cal.b_g;
    return x;
  }
  const Eigen::Matrix3d U = UpperTriangularCorrection(cal.C);
  x << U(0, 0), U(0, 1), U(0, 2), U(1, 1), U(1, 2), U(2, 2), cal.b_g;
  return x;
}

Eigen::Matrix3Xd PackPoses(const std::vector<Eigen::Vector3d>& pose_averages_g) {
  Eigen::Matrix3Xd poses(3, static_cast<Eigen::Index>(pose_averages_g.size()));
  for (std::size_t i = 0; i < pose_averages_g.size(); ++i) {
    poses.col(static_cast<Eigen::Index>(i)) = pose_averages_g[i];
  }
  return poses;
}

Eigen::VectorXd CorrectedMagnitudes(const AccelCalibration& cal, const Eigen::Matrix3Xd& poses_g) {
  return (cal.C * (poses_g.colwise() - cal.b_g)).colwise().norm().transpose();
}

double EvaluateObjective(CalibObjective objective, const AccelCalibration& cal,
                         const Eigen::Matrix3Xd& poses_g) {
  if (poses_g.cols() == 0) return std::numeric_limits<double>::infinity();
  const Eigen::ArrayXd r = 1.0 - CorrectedMagnitudes(cal, poses_g).array();
  double value = 0.0;
  switch (objective) {
    case CalibObjective::kSigned:
      value = r.mean();  // eq. (4) as printed
      break;
    case CalibObjective::kAbs:
      value = r.abs().mean();
      break;
    case CalibObjective::kSquared:
      value = r.square().mean();
      break;
  }
  return std::isfinite(value) ? value : std::numeric_limits<double>::infinity();
}

void MagnitudeResiduals(CalibParameterisation p, const Eigen::VectorXd& x,
                        const Eigen::Matrix3Xd& poses_g, Eigen::VectorXd* residuals,
                        Eigen::MatrixXd* jacobian) {
  const AccelCalibration cal = FromParameters(p, x);
  const Eigen::Index n = poses_g.cols();
  const Eigen::Matrix3Xd u = poses_g.colwise() - cal.b_g;
  const Eigen::Matrix3Xd a = cal.C * u;
  const Eigen::RowVectorXd norm = a.colwise().norm();
  if (residuals != nullptr) *residuals = (1.0 - norm.array()).transpose().matrix();
  if (jacobian == nullptr) return;
  jacobian->resize(n, ParameterCount(p));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d a_hat = a.col(i) / norm[i];
    // r = 1 − |a| → dr = −â·da
    if (p == CalibParameterisation::kFull12) {
      // a = K⁻¹u: da/dK_jk = −K⁻¹ e_j a_k, da/db = −K⁻¹ → dr/dK_jk = (K⁻ᵀâ)_j a_k
      const Eigen::Vector3d g = cal.C.transpose() * a_hat;
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) (*jacobian)(i, 3 * j + k) = g[j] * a(k, i);
      }
      jacobian->row(i).segment<3>(9) = g.transpose();
    } else {
      // a = C u: da/dC_jk = e_j u_k, da/db = −C
      const Eigen::Vector3d& ui = u.col(i);
      (*jacobian)(i, 0) = -a_hat[0] * ui[0];
      (*jacobian)(i, 1) = -a_hat[0] * ui[1];
      (*jacobian)(i, 2) = -a_hat[0] * ui[2];
      (*jacobian)(i, 3) = -a_hat[1] * ui[1];
      (*jacobian)(i, 4) = -a_hat[1] * ui[2];
      (*jacobian)(i, 5) = -a_hat[2] * ui[2];
      jacobian->row(i).segment<3>(6) = (cal.C.transpose() * a_hat).transpose();
    }
  }
}

MagnitudeStats ComputeMagnitudeStats(const Eigen::VectorXd& magnitudes) {
  MagnitudeStats s;
  if (magnitudes.size() == 0) return s;
  s.mean = magnitudes.mean();
  s.std = std::sqrt((magnitudes.array() - s.mean).square().mean());
  return s;
}

MagnitudeStats ComputeMagnitudeStats(const std::vector<Eigen::Vector3d>& samples_g) {
  return ComputeMagnitudeStats(PackPoses(samples_g).colwise().norm().transpose().eval());
}

MagnitudeStats ComputeMagnitudeStats(const std::vector<Eigen::Vector3d>& samples_g,
                                     const AccelCalibration& cal) {
  return ComputeMagnitudeStats(CorrectedMagnitudes(cal, PackPoses(samples_g)));
}

void CalibDataCheckParams::Validate() const {
  if (min_distinct_poses < 9) {
    throw ParamError("CalibDataCheckParams", "min_distinct_poses", "must be >= 9");
  }
  if (!(distinct_angle_rad >= 0.0 && distinct_angle_rad < 3.14159265358979323846)) {
    throw ParamError("CalibDataCheckParams", "distinct_angle_rad", "must be in [0, pi)");
  }
  if (!(min_spread_ratio >= 0.0 && min_spread_ratio < 1.0)) {
    throw ParamError("CalibDataCheckParams", "min_spread_ratio", "must be in [0, 1)");
  }
  if (!(min_rcond >= 0.0 && min_rcond < 1.0)) {
    throw ParamError("CalibDataCheckParams", "min_rcond", "must be in [0, 1)");
  }
}

namespace {

// rows (x², y², z², 2xy, 2xz, 2yz, 2x, 2y, 2z) of the quadric Σ coeff·row = 1.
Eigen::MatrixXd EllipsoidDesign(const Eigen::Matrix3Xd& p) {
  const Eigen::Index n = p.cols();
  Eigen::MatrixXd D(n, 9);
  const auto x = p.row(0).transpose().array();
  const auto y = p.row(1).transpose().array();
  const auto z = p.row(2).transpose().array();
  D.col(0) = (x * x).matrix();
  D.col(1) = (y * y).matrix();
  D.col(2) = (z * z).matrix();
  D.col(3) = (2.0 * x * y).matrix();
  D.col(4) = (2.0 * x * z).matrix();
  D.col(5) = (2.0 * y * z).matrix();
  D.col(6) = (2.0 * x).matrix();
  D.col(7) = (2.0 * y).matrix();
  D.col(8) = (2.0 * z).matrix();
  return D;
}

/// The direction on the sphere farthest (in angle) from every one of `dirs` (unit vectors): the
/// pose a set of poses misses most. Searched over a Fibonacci sphere of 2 000 directions (spacing
/// ≈ 4.5°, finer than any hint needs).
Eigen::Vector3d FarthestDirection(const std::vector<Eigen::Vector3d>& dirs) {
  constexpr int kCandidates = 2000;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  Eigen::Vector3d best = Eigen::Vector3d::UnitZ();
  double best_cos = 2.0;  // the smallest "largest cosine to a pose" wins
  for (int i = 0; i < kCandidates; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kCandidates, r = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d c(r * std::cos(golden * i), r * std::sin(golden * i), z);
    double nearest = -1.0;
    for (const Eigen::Vector3d& d : dirs) nearest = std::max(nearest, c.dot(d));
    if (nearest < best_cos) best_cos = nearest, best = c;
  }
  return best;
}

/// "; the orientation it misses most: the accelerometer reading +1 g along (x, y, z) ...".
std::string MissingPoseHint(const std::vector<Eigen::Vector3d>& distinct) {
  const Eigen::Vector3d d = FarthestDirection(distinct);
  double nearest = -1.0;
  for (const Eigen::Vector3d& e : distinct) nearest = std::max(nearest, d.dot(e));
  std::ostringstream msg;
  msg << std::fixed << std::setprecision(2) << "; the orientation it misses most: the "
      << "accelerometer reading +1 g along (" << d.x() << ", " << d.y() << ", " << d.z()
      << ") of its own axes, "
      << std::acos(std::clamp(nearest, -1.0, 1.0)) * 180.0 / 3.14159265358979323846
      << " deg from every pose so far";
  return msg.str();
}

}  // namespace

CalibDataCheck CheckPoseSet(const Eigen::Matrix3Xd& poses_g, const CalibDataCheckParams& params) {
  params.Validate();
  CalibDataCheck check;
  const Eigen::Index n = poses_g.cols();
  if (!poses_g.allFinite()) {
    check.message = "pose averages contain non-finite values";
    return check;
  }
  // distinct directions, greedily clustered by angle
  std::vector<Eigen::Vector3d> distinct;
  const double cos_tol = std::cos(params.distinct_angle_rad);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double len = poses_g.col(i).norm();
    if (!(len > 0.0)) continue;
    const Eigen::Vector3d d = poses_g.col(i) / len;
    bool seen = false;
    for (const Eigen::Vector3d& e : distinct) {
      if (d.dot(e) > cos_tol) {
        seen = true;
        break;
      }
    }
    if (!seen) distinct.push_back(d);
  }
  check.distinct_poses = static_cast<int>(distinct.size());
  if (check.distinct_poses < params.min_distinct_poses) {
    std::ostringstream msg;
    msg << "only " << check.distinct_poses << " distinct pose directions (of " << n
        << " poses, closer than " << params.distinct_angle_rad * 180.0 / 3.14159265358979323846
        << " deg merged); at least " << params.min_distinct_poses
        << " are needed for the 9 identifiable parameters";
    check.message = msg.str() + (distinct.empty() ? std::string() : MissingPoseHint(distinct));
    return check;
  }
  const Eigen::Matrix3Xd centred = poses_g.colwise() - poses_g.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  check.spread_ratio = sv[0] > 0.0 ? sv[2] / sv[0] : 0.0;
  if (check.spread_ratio < params.min_spread_ratio) {
    std::ostringstream msg;
    msg << "the poses lie in a plane (smallest/largest spread " << check.spread_ratio << " < "
        << params.min_spread_ratio
        << "): the sensor was turned about one axis only; the ellipsoid is not determined";
    check.message = msg.str() + MissingPoseHint(distinct);
    return check;
  }
  Eigen::MatrixXd D = EllipsoidDesign(poses_g);
  for (int c = 0; c < 9; ++c) {
    const double s = D.col(c).norm();
    if (s > 0.0) D.col(c) /= s;
  }
  const Eigen::VectorXd dsv = Eigen::JacobiSVD<Eigen::MatrixXd>(D).singularValues();
  const double rcond = dsv[0] > 0.0 ? dsv[dsv.size() - 1] / dsv[0] : 0.0;
  if (!(rcond >= params.min_rcond)) {
    std::ostringstream msg;
    msg << "the ellipsoid design is rank-deficient (reciprocal condition " << rcond << " < "
        << params.min_rcond << ")";
    check.message = msg.str();
    return check;
  }
  check.ok = true;
  check.message = "ok";
  return check;
}

namespace calib_internal {
bool StartFit(const std::vector<Eigen::Vector3d>& pose_averages_g, CalibParameterisation p,
              CalibObjective objective, const CalibDataCheckParams& check_params,
              CalibrationResult& result, Eigen::Matrix3Xd& poses) {
  result.parameterisation = p;
  result.objective_kind = objective;
  poses = PackPoses(pose_averages_g);
  const CalibDataCheck check = CheckPoseSet(poses, check_params);
  if (check.ok) return true;
  result.status = CalibStatus::kIllConditioned;
  result.message = check.message;
  return false;
}
}  // namespace calib_internal

CalibrationResult FitEllipsoidLinear(const std::vector<Eigen::Vector3d>& pose_averages_g,
                                     const CalibDataCheckParams& check_params) {
  CalibrationResult result;
  Eigen::Matrix3Xd poses;
  if (!calib_internal::StartFit(pose_averages_g, CalibParameterisation::kUpper9,
                                CalibObjective::kSquared, check_params, result, poses))
    return result;
  const Eigen::MatrixXd D = EllipsoidDesign(poses);
  const Eigen::VectorXd v = D.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(poses.cols()));
  Eigen::Matrix3d Q;
  Q << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  const Eigen::Vector3d g(v[6], v[7], v[8]);
  // xᵀQx + 2gᵀx = 1 → (x − c)ᵀQ(x − c) = 1 + cᵀQc with c = −Q⁻¹g
  const Eigen::Vector3d centre = -Q.ldlt().solve(g);
  const double s = 1.0 + centre.dot(Q * centre);
  const Eigen::Matrix3d M = Q / s;
  Eigen::LLT<Eigen::Matrix3d> llt(M);
  result.evaluations = 1;
  if (!(s > 0.0) || llt.info() != Eigen::Success || !M.allFinite()) {
    result.status = CalibStatus::kIllConditioned;
    result.message = "the fitted quadric is not an ellipsoid (M not positive definite)";
    return result;
  }
  const Eigen::Matrix3d C = llt.matrixL().transpose();
  result.calibration = AccelCalibration::FromC(C, centre);
  result.x = ToParameters(CalibParameterisation::kUpper9, result.calibration);
  result.objective = EvaluateObjective(CalibObjective::kSquared, result.calibration, poses);
  result.status = CalibStatus::kConverged;
  result.message = "closed-form linear ellipsoid fit";
  return result;
}

}  // namespace armsim::tracker
