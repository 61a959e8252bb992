#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "tracker/accel_calibration.h"

// shared by the ant-colony solvers; not installed.
namespace armsim::tracker::calib_internal {

/// The common start of every fit: `result` tagged with the parameterisation and objective, the
/// poses packed into `poses`, and the data check applied. Returns false — `result` then says
/// ill_conditioned with the check's message — when the poses cannot identify the model.
bool StartFit(const std::vector<Eigen::Vector3d>& pose_averages_g, CalibParameterisation p,
              CalibObjective objective, const CalibDataCheckParams& check_params,
              CalibrationResult& result, Eigen::Matrix3Xd& poses);

/// Index of the first parameter within 1e-6 of the box width of a bound, or −1.
int BoundaryIndex(const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper);

/// Fills result (calibration, x, objective, status, message) from the final best x; a non-finite
/// objective, or a parameter on the box boundary where the box binds (a step outward lowers the
/// objective by more than 1e-6 relative), turns the status into kDiverged with the reason appended.
/// Boundary entries where the objective is flat (kFull12's rotation drift) are not flagged.
void Finish(const Eigen::VectorXd& x, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
            double f, CalibStatus status, const std::string& what,
            const std::function<double(const Eigen::VectorXd&)>& evaluate,
            CalibrationResult* result);

}  // namespace armsim::tracker::calib_internal
