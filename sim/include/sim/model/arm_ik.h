#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "sim/model/arm_model.h"
#include "sim/model/mujoco_model.h"

/// Inverse kinematics of the arm for a wrist target, with a stated redundancy rule.
///
/// The wrist position fixes 3 of the 4 joints that move it (3 shoulder hinges + elbow flexion);
/// the fourth freedom is the swivel of the elbow about the shoulder→wrist line. Rule: the elbow
/// sits on that circle at `swivel_rad` from its lowest point, positive toward the right arm's
/// lateral side (outward). Carrying and pronation are given, not solved. The elbow target is
/// computed in closed form and the shoulder and elbow hinges by Gauss–Newton on the wrist and
/// elbow positions (MuJoCo's Jacobians), warm-started from the previous solution.
namespace armsim::sim {

struct IkTarget {
  Eigen::Vector3d wrist_mj;    ///< wrist position relative to the shoulder, MuJoCo world, m
  double swivel_rad = 0.0;     ///< elbow swivel (see above)
  double carrying_rad = 0.0;   ///< fixed elbow_carrying
  double pronation_rad = 0.0;  ///< fixed forearm_pronation
};

class ArmIk {
 public:
  explicit ArmIk(const mjModel* m);
  /// Solves for q (kArmDof entries) starting from `q_start`. Returns an error message (why the
  /// target is unreachable) instead of a solution when the wrist is out of reach, the iteration
  /// does not converge to 1e-9 m, or the solution leaves a joint's range.
  std::optional<std::string> Solve(const IkTarget& target, Eigen::VectorXd& q) const;

 private:
  const mjModel* m_;
  ArmModel arm_;
  DataPtr d_;
};

}  // namespace armsim::sim
