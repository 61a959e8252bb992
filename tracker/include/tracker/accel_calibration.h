#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

/// Accelerometer static calibration (the paper, §1): the model, its parameterisations, the
/// magnitude objectives and the result type shared by the solvers in calib_solvers.h.
///
/// Units: everything here is in g (standard gravity = 1). Pose averages are the mean specific
/// force of one static pose, sensor frame, in g; at rest a perfect sensor reads |a| = 1.
///
/// Model (paper eq. 3): a_m = K a + b, K 3×3, b the bias in g. The correction is
/// a = C (a_m − b) with C = K⁻¹. A magnitude-only objective sees only CᵀC and b: K and K·Q
/// (Q any rotation) give the same magnitudes, so of the paper's 12 numbers only 9 are
/// identifiable. Two parameterisations:
/// - kFull12: x = (K row-major, b), the paper's X1..X12 (eq. 5); 3 null directions.
/// - kUpper9: x = (C00, C01, C02, C11, C12, C22, b), C upper-triangular (imu_tk's model); the
///   corrected x axis is the sensor's x axis and y lies in the sensor's x-y plane. Identifiable.
/// Every result is also given as the paper's K and b (eq. 6).
namespace armsim::tracker {

/// How a solver ended.
enum class CalibStatus {
  kConverged,       ///< the solver's convergence test passed (documented per solver)
  kIterationCap,    ///< iteration or evaluation cap reached before convergence
  kStalled,         ///< no progress for the configured number of iterations
  kIllConditioned,  ///< the pose set cannot determine the parameters; K, b are not a result
  kDiverged,        ///< the objective ran away (non-finite, or the solution hit the search box)
};
/// "converged", "iteration_cap", "stalled", "ill_conditioned", "diverged".
const char* ToString(CalibStatus status);

/// What is minimised over the N pose averages; r_i = 1 − |C (a_m,i − b)|.
enum class CalibObjective {
  kSigned,   ///< eq. (4) as printed: (1/N) Σ r_i. Unbounded below (|a| → ∞ gives −∞).
  kAbs,      ///< (1/N) Σ |r_i|
  kSquared,  ///< (1/N) Σ r_i² (maximum likelihood for Gaussian magnitude noise)
};
const char* ToString(CalibObjective objective);  ///< "signed", "abs", "squared"
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, CalibObjective& out);

enum class CalibParameterisation { kFull12, kUpper9 };
const char* ToString(CalibParameterisation p);  ///< "full12", "upper9"
/// Inverse of ToString; false for an unknown name.
bool FromString(const std::string& name, CalibParameterisation& out);
int ParameterCount(CalibParameterisation p);  ///< 12 or 9

/// The calibration: the paper's K and b (eq. 3), with the correction C = K⁻¹ kept alongside.
struct AccelCalibration {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< a_m = K a + b, dimensionless
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();    ///< bias, g
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();  ///< correction, K⁻¹

  /// From K and b (computes C). K must be invertible.
  static AccelCalibration FromK(const Eigen::Matrix3d& K, const Eigen::Vector3d& b_g);
  /// From the correction C and b (computes K).
  static AccelCalibration FromC(const Eigen::Matrix3d& C, const Eigen::Vector3d& b_g);
  /// a = C (a_m − b): the corrected specific force, same unit as the input.
  Eigen::Vector3d Correct(const Eigen::Vector3d& acc_measured_g) const {
    return C * (acc_measured_g - b_g);
  }
};

/// Parameter vector → calibration. x.size() must be ParameterCount(p). kFull12 with a singular K
/// gives non-finite C (the objectives then return +inf).
AccelCalibration FromParameters(CalibParameterisation p, const Eigen::VectorXd& x);
/// Calibration → parameter vector. For kUpper9 the correction is first made upper-triangular
/// with a positive diagonal (C = Q·U, the rotation Q dropped; magnitudes unchanged).
Eigen::VectorXd ToParameters(CalibParameterisation p, const AccelCalibration& cal);
/// Upper-triangular, positive-diagonal Ĉ with ĈᵀĈ = CᵀC (Cholesky of CᵀC).
Eigen::Matrix3d UpperTriangularCorrection(const Eigen::Matrix3d& C);

/// Pose averages packed 3×N (one column a pose), g.
Eigen::Matrix3Xd PackPoses(const std::vector<Eigen::Vector3d>& pose_averages_g);

/// |C (a_m,i − b)| for every column, g. Vectorised over the samples.
Eigen::VectorXd CorrectedMagnitudes(const AccelCalibration& cal, const Eigen::Matrix3Xd& poses_g);
/// The objective at cal; +inf when it is not finite (singular K). Vectorised over the samples.
double EvaluateObjective(CalibObjective objective, const AccelCalibration& cal,
                         const Eigen::Matrix3Xd& poses_g);

/// Residuals r_i = 1 − |a_i| and their Jacobian ∂r/∂x (N × ParameterCount(p)) at x.
void MagnitudeResiduals(CalibParameterisation p, const Eigen::VectorXd& x,
                        const Eigen::Matrix3Xd& poses_g, Eigen::VectorXd* residuals,
                        Eigen::MatrixXd* jacobian);

/// Mean and (population) standard deviation of a set of magnitudes.
struct MagnitudeStats {
  double mean = 0.0;  ///< same unit as the input
  double std = 0.0;
};
MagnitudeStats ComputeMagnitudeStats(const Eigen::VectorXd& magnitudes);
/// Stats of |a| of raw samples (no correction), g.
MagnitudeStats ComputeMagnitudeStats(const std::vector<Eigen::Vector3d>& samples_g);
/// Stats of |C (a − b)| of samples corrected with cal, g.
MagnitudeStats ComputeMagnitudeStats(const std::vector<Eigen::Vector3d>& samples_g,
                                     const AccelCalibration& cal);

/// When a pose set is refused as ill-conditioned.
struct CalibDataCheckParams {
  int min_distinct_poses = 9;  ///< default 9: as many poses as identifiable parameters
  /// default 3°: two pose averages whose directions are closer than this count as one pose
  double distinct_angle_rad = 3.0 * 3.14159265358979323846 / 180.0;
  /// default 0.1: smallest/largest singular value of the centred poses below this = the poses lie
  /// in a plane (all orientations about one axis, or a cone): the ellipsoid is not determined
  double min_spread_ratio = 0.1;
  /// default 1e-8: reciprocal condition number of the (column-scaled) linear ellipsoid design
  double min_rcond = 1e-8;
  void Validate() const;  ///< throws ParamError naming the field
};

struct CalibDataCheck {
  bool ok = false;
  std::string message;  ///< why not, in words; "ok" otherwise
  int distinct_poses = 0;
  double spread_ratio = 0.0;  ///< smallest/largest singular value of the centred poses
};
/// Refuses pose sets that cannot determine the 9 identifiable parameters: non-finite values, fewer
/// than min_distinct_poses distinct directions, coplanar poses, a rank-deficient ellipsoid design.
CalibDataCheck CheckPoseSet(const Eigen::Matrix3Xd& poses_g, const CalibDataCheckParams& params);

/// The result every solver returns.
struct CalibrationResult {
  CalibStatus status = CalibStatus::kIllConditioned;
  std::string message;           ///< a sentence: why it stopped, or what is wrong with the data
  AccelCalibration calibration;  ///< the paper's K, b (eq. 6) and C = K⁻¹
  CalibParameterisation parameterisation = CalibParameterisation::kUpper9;
  CalibObjective objective_kind = CalibObjective::kSquared;
  Eigen::VectorXd x;       ///< the solver's parameter vector at the end
  int iterations = 0;      ///< solver iterations
  long evaluations = 0;    ///< objective (or residual) evaluations
  double objective = 0.0;  ///< objective_kind at the result
};

/// Linear ellipsoid fit: least squares on (a_m − b)ᵀ M (a_m − b) = 1 written as a quadric with 9
/// unknowns, then b = centre and C = upper-triangular Cholesky factor of M. Status kConverged
/// (closed form) or kIllConditioned (data check fails, or M not positive definite).
/// objective_kind is kSquared, parameterisation kUpper9.
CalibrationResult FitEllipsoidLinear(const std::vector<Eigen::Vector3d>& pose_averages_g,
                                     const CalibDataCheckParams& check = {});

}  // namespace armsim::tracker
