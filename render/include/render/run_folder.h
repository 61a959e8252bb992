#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

/// A run folder as `armsim run` writes it (metrics.json, timeseries.csv), read back for rendering
/// and plotting. Columns are found by their header names, so added columns do not break it.
namespace armsim::render {

/// Bad input in a run folder: what() is one line, "PATH[:LINE]: what is wrong".
class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One arm state as the run folder stores it, in the tracker's world (NED, origin at the shoulder).
struct ArmState {
  Eigen::Quaterniond q_world_upper = Eigen::Quaterniond::Identity();  ///< upper sensor → NED
  Eigen::Quaterniond q_world_fore = Eigen::Quaterniond::Identity();   ///< forearm sensor → NED
  Eigen::Vector3d elbow_m = Eigen::Vector3d::Zero();                  ///< NED, from the shoulder
  Eigen::Vector3d wrist_m = Eigen::Vector3d::Zero();                  ///< NED, from the shoulder
};

/// One tracker's estimate over the run: the run's own, or a compared run's (a further ghost).
struct EstimateTrack {
  std::string label;            ///< tracker variant, or the compared folder's name
  std::vector<ArmState> state;  ///< one per sample, at RunData::t_s
};

struct RunData {
  std::string dir;            ///< the folder as given
  std::string scenario_name;  ///< metrics.json "scenario"
  std::string scenario_file;  ///< metrics.json "scenario_file" (as given to `armsim run`)
  nlohmann::json metrics;     ///< the whole metrics.json
  std::vector<double> t_s;    ///< sample times, strictly increasing
  std::vector<ArmState> truth;
  std::vector<EstimateTrack> estimates;  ///< [0] is the run's own estimate
  /// Model joint names found as true_<joint>_deg columns, in file order.
  std::vector<std::string> joint_names;
  /// True joint angles, rad: joints_rad[i * joint_names.size() + j] is joint j at sample i.
  std::vector<double> joints_rad;
  std::vector<double> err_upper_deg, err_fore_deg;  ///< orientation error of the run's estimate
  std::vector<double> err_elbow_cm, err_wrist_cm;   ///< 3-D position error of the run's estimate

  std::size_t size() const { return t_s.size(); }
  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back() - t_s.front(); }
};

/// Reads `dir`/metrics.json and `dir`/timeseries.csv. Throws RunFolderError naming the file (and
/// line) when the folder, a file, a key or a column is missing or a value is malformed.
RunData ReadRunFolder(const std::string& dir);

/// Adds the estimate of another run of the same motion as a further ghost. Throws RunFolderError
/// when its sample times differ from `run`'s.
void AddComparison(RunData& run, const std::string& other_dir);

/// Where time t falls among the samples: t_s[index] ≤ t ≤ t_s[index + 1], weight w ∈ [0, 1] toward
/// index + 1. Times outside the run clamp to its first or last sample.
struct SamplePoint {
  std::size_t index = 0;
  double weight = 0.0;
};
SamplePoint LocateTime(const std::vector<double>& t_s, double t);

/// Linear interpolation of positions, slerp of orientations.
ArmState Interpolate(const ArmState& a, const ArmState& b, double weight);
/// A track at a sample point.
ArmState StateAt(const std::vector<ArmState>& track, const SamplePoint& p);
/// True joint angles (rad, joint_names order) at a sample point, linearly interpolated.
std::vector<double> JointsAt(const RunData& run, const SamplePoint& p);

}  // namespace armsim::render
