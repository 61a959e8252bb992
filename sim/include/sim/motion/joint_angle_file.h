#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sim/model/arm_model.h"

/// A recorded joint-angle trajectory for `motion.kind: joint_angles`, format `armsim`: a CSV with
/// a `t_s` column (seconds, strictly increasing) and one column per model joint it drives, named
/// as the model's joints (docs/scenarios.md, "Joint angles from a file"), in degrees. Joints
/// without a column are held. `#` lines are comments. Read whole when the scenario loads, so a bad
/// file fails `armsim validate` with one line naming the file, line and column.
namespace armsim::sim {

struct JointAngleTrack {
  std::string path;                              ///< as resolved (named in messages)
  std::vector<double> t_s;                       ///< sample times, strictly increasing
  std::vector<std::array<double, kArmDof>> deg;  ///< per sample, ArmJoint order (absent: 0)
  std::vector<std::size_t> line;                 ///< each sample's file line (1-based)
  std::array<bool, kArmDof> has{};               ///< which joints the file gives
  std::array<std::size_t, kArmDof> column{};     ///< their column (1-based) where `has`
};

/// The most samples a file may hold: 4·10⁶ (11 h at 100 Hz; 200 MB held).
constexpr std::size_t kMaxJointAngleSamples = 4'000'000;

/// Reads a joint-angle CSV. Throws InputError "PATH:LINE: column NAME: message" for a missing
/// or unknown column, a short or long row, a value that is not a finite number, time that does
/// not increase, fewer than 2 samples or more than kMaxJointAngleSamples.
JointAngleTrack ReadJointAngleCsv(const std::string& path);

/// The samples a window [start_s, end_s] of file time holds (end_s < 0: to the last sample), as
/// indices {first, last}. Throws InputError when it holds fewer than 2.
std::pair<std::size_t, std::size_t> JointAngleWindow(const JointAngleTrack& track, double start_s,
                                                     double end_s);

}  // namespace armsim::sim
