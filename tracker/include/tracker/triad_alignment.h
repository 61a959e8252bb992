#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "tracker/accel_calibration.h"
#include "tracker/imu_sample.h"
#include "tracker/static_detector.h"

/// Inter-sensor alignment of one IMU from a static-pose session (docs/calibration.md, "Bench
/// calibration"): what a magnitude-only fit of each sensor cannot see — the rotation between the
/// accelerometer's, the magnetometer's and the gyroscope's axes inside one unit — and the gyro's
/// scale and cross-axis errors. Both fits express the other sensor in the accelerometer's
/// (corrected) frame "A", since that is the frame the mounting alignment and the tilt use.
///
/// 1. Magnetometer → accelerometer (FitMagToAccelRotation): at rest the angle between gravity
///    and the field is the same in every pose (the dip), so with â_i, m̂_i the calibrated unit
///    vectors of pose i, R_A_M and c minimise Σ (â_i · R_A_M m̂_i − c)².
/// 2. Gyroscope → accelerometer (FitGyroToAccel; imu_tk's idea, Tedaldi et al. 2014): over each
///    move between two holds the rate ω_A = T (ω_m − b), integrated, must carry the accelerometer's
///    "up" of the later hold onto that of the earlier one: q_begin_end(T) · â_end = â_begin.
///
/// Both are Levenberg–Marquardt fits (own implementation, Eigen only), return a status with a
/// message, and refuse data that cannot determine the parameters (kIllConditioned; the result
/// is then not a calibration). Pure computation: no I/O, no allocation guarantees.
namespace armsim::tracker {

// ---------------------------------------------------------------------------------------------
// Magnetometer → accelerometer rotation

struct MagAccelAlignmentParams {
  int max_iterations = 50;       ///< LM iterations, default 50
  double initial_lambda = 1e-3;  ///< default 1e-3, relative to diag(JᵀJ)
  double step_tol = 1e-12;       ///< converged when |Δx| ≤ step_tol, rad (and c); default 1e-12
  double cost_rel_tol = 1e-14;   ///< converged when the cost falls by less than this fraction
  int min_poses = 6;             ///< default 6: fewer distinct poses → kIllConditioned
  /// default 3°: two poses whose up directions are closer than this count as one
  double distinct_angle_rad = 3.0 * 3.14159265358979323846 / 180.0;
  /// default 0.05: the rotation's observability (Observability::ratio, below) under this →
  /// kIllConditioned. Poses all turned about one axis give ≈ 0 (≈ 1e-5 at R = I, off the truth).
  double min_observability = 0.05;
  void Validate() const;  ///< throws ParamError naming the field
};

/// How well a pose set determines a rotation, from the Jacobian of the residuals at the result,
/// with the scalar nuisance parameter (c, or none) eliminated: the information matrix of the
/// rotation vector, F = J_θᵀ (I − P_c) J_θ (rad⁻²).
struct Observability {
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();   ///< of F, ascending, rad⁻²
  Eigen::Vector3d weakest_axis = Eigen::Vector3d::Zero();  ///< eigenvector of the smallest, frame A
  /// √(λ_min/λ_max): 1 when every axis is as well determined as the best one, 0 when one axis is
  /// not determined at all
  double ratio = 0.0;
  /// 1σ of the rotation about the weakest axis given the residual scatter (rms·√(1/λ_min)), rad
  double weakest_sigma_rad = 0.0;
  /// the same about the strongest axis, rad
  double strongest_sigma_rad = 0.0;
};

struct MagAccelAlignmentResult {
  CalibStatus status = CalibStatus::kIllConditioned;
  std::string message;  ///< a sentence: why it stopped, or what is wrong with the data
  /// the rotation taking magnetometer-frame vectors into the accelerometer frame: m_A = R_A_M m_M
  Eigen::Matrix3d R_A_M = Eigen::Matrix3d::Identity();
  double cos_angle = 0.0;     ///< c: the cosine of the angle between gravity-up and the field
  double rms_residual = 0.0;  ///< √(mean (â·R m̂ − c)²) at the result
  double initial_rms_residual = 0.0;  ///< the same at R = I (c its best value there)
  Observability observability;
  int poses = 0;
  int iterations = 0;
};

/// acc[i], mag[i]: the calibrated (magnitude-corrected) accelerometer and magnetometer pose
/// averages of pose i, sensor frames, any unit (they are normalised here). Sizes must agree.
/// Started at R = I, c = mean(â·m̂). Rejects non-finite values, fewer than min_poses distinct
/// poses, and pose sets whose rotation observability is below min_observability.
MagAccelAlignmentResult FitMagToAccelRotation(const std::vector<Eigen::Vector3d>& acc,
                                              const std::vector<Eigen::Vector3d>& mag,
                                              const MagAccelAlignmentParams& params = {});

// ---------------------------------------------------------------------------------------------
// Gyroscope scale and misalignment against the accelerometer

/// One move between two static holds: the gyro samples from the last sample of the earlier hold
/// to the first sample of the later one, and the accelerometer's specific force (any unit,
/// normalised here) in each hold, sensor frame.
struct GyroMove {
  std::vector<double> t_s;                              ///< strictly increasing sample times, s
  std::vector<Eigen::Vector3d> gyr_radps;               ///< measured rate ω_m at t_s, rad/s
  Eigen::Vector3d acc_begin = Eigen::Vector3d::Zero();  ///< accelerometer at rest before the move
  Eigen::Vector3d acc_end = Eigen::Vector3d::Zero();    ///< … and after it
};

/// The moves between consecutive static intervals of `samples` (tracker/static_detector.h): move
/// k runs from intervals[k].t_end_s to intervals[k+1].t_begin_s (both ends included).
/// acc_at_rest[k]: the (calibrated) accelerometer of interval k, sensor frame; its size must be
/// intervals.size(). Intervals must be in time order.
std::vector<GyroMove> MovesBetweenIntervals(const std::vector<ImuSample>& samples,
                                            const std::vector<StaticInterval>& intervals,
                                            const std::vector<Eigen::Vector3d>& acc_at_rest);

/// Integrates body rates ω(t) (linear between samples) into q_begin_end, the orientation at the
/// last sample relative to the first (v_begin = q_begin_end · v_end): classical Runge–Kutta 4 on
/// q̇ = ½ q ⊗ (0, ω), one step per sample interval, normalised after each step. ω_i = T (ω_m,i − b).
Eigen::Quaterniond IntegrateRates(const std::vector<double>& t_s,
                                  const std::vector<Eigen::Vector3d>& gyr_radps,
                                  const Eigen::Matrix3d& T = Eigen::Matrix3d::Identity(),
                                  const Eigen::Vector3d& bias_radps = Eigen::Vector3d::Zero());

/// IntegrateRates, and the sensitivity of its rotation to T in the same pass: M (3×9, over T's
/// entries row-major) with q(T + δT) ≈ Exp(M·vec(δT))·q(T), the change as a rotation vector in
/// the begin frame. A change δω̄ of step i's mean rate turns the rest of the move by h·δω̄ about
/// the step's middle frame (the geodesic midpoint of q_i and q_{i+1}: exact for a constant rate
/// over the step, second order otherwise), R(q_mid)·h·δω̄ in the begin frame; δω̄ = δT·w̄, w̄ the
/// mean of the step's ω_m − b. FitGyroToAccel's Jacobian.
Eigen::Quaterniond IntegrateRatesWithSensitivity(const std::vector<double>& t_s,
                                                 const std::vector<Eigen::Vector3d>& gyr_radps,
                                                 const Eigen::Matrix3d& T,
                                                 const Eigen::Vector3d& bias_radps,
                                                 Eigen::Matrix<double, 3, 9>* M);

struct GyroAlignmentParams {
  int max_iterations = 50;       ///< LM iterations, default 50
  double initial_lambda = 1e-3;  ///< default 1e-3, relative to diag(JᵀJ)
  double step_tol = 1e-12;       ///< converged when |ΔT|_F ≤ step_tol; default 1e-12
  double cost_rel_tol = 1e-14;   ///< converged when the cost falls by less than this fraction
  /// default 5: each move gives two constraints on T's 9 entries; fewer usable moves →
  /// kIllConditioned
  int min_moves = 5;
  /// default 5°: a move whose up directions differ by less than this is still used (it constrains
  /// the rotation about up too little to matter) but does not count toward min_moves
  double min_move_angle_rad = 5.0 * 3.14159265358979323846 / 180.0;
  /// |ω_m| on any axis at or above this, rad/s, drops the move (a clipped rate integrates wrong);
  /// default 0: not checked (pass the gyro's range)
  double saturation_radps = 0.0;
  /// default 1e-3: smallest/largest singular value of the Jacobian ∂r/∂T (at T = I and at the
  /// result; T's entries are dimensionless and alike, so unscaled) under this → kIllConditioned
  /// (e.g. every move about one axis: the other axes' scale is not seen)
  double min_rcond = 1e-3;
  void Validate() const;  ///< throws ParamError naming the field
};

struct GyroAlignmentResult {
  CalibStatus status = CalibStatus::kIllConditioned;
  std::string message;
  /// the gyro correction into the accelerometer frame: ω_A = T (ω_m − b). Unconstrained 3×3
  /// (scale, cross-axis coupling and the rotation gyro → accelerometer together).
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  int moves_used = 0;       ///< moves in the fit (after dropping clipped ones)
  int moves_saturated = 0;  ///< dropped: a rate reached saturation_radps
  double rcond = 0.0;       ///< of the Jacobian at T = I and at the result (the smaller of the two)
  /// 1σ of each entry of T from the residual scatter: √diag(s²·(JᵀJ)⁻¹), s² = Σr²/(2·moves − 9)
  /// (each move constrains two directions). It takes the moves as independent; when consecutive
  /// moves share a hold (its gravity direction ends one and starts the next) the true spread is
  /// somewhat larger (up to ~2.5σ seen on the bench). Zero when not fitted.
  Eigen::Matrix3d T_sigma = Eigen::Matrix3d::Zero();
  double rms_residual_rad = 0.0;          ///< √(mean over moves of |q(T)·â_end − â_begin|²)
  double initial_rms_residual_rad = 0.0;  ///< the same at T = I
  int iterations = 0;
  long evaluations = 0;  ///< passes over the moves (residuals, or residuals with the Jacobian)
};

/// Fits T by LM on the residuals q_begin_end(T)·â_end − â_begin (3 per move), started at T = I.
/// The Jacobian comes from the same pass that integrates each move: a change of one step's rate
/// turns the rest of the move about the step's middle frame, so ∂r/∂T accumulates along the
/// move (one integration per evaluation instead of 19 for central differences). bias_radps: the
/// gyro's zero-rate offset during the session (e.g. the mean rate over the holds).
GyroAlignmentResult FitGyroToAccel(const std::vector<GyroMove>& moves,
                                   const Eigen::Vector3d& bias_radps,
                                   const GyroAlignmentParams& params = {});

}  // namespace armsim::tracker
