#include "tracker/arm_pipeline.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace armsim::tracker {
namespace {

// validates one sub-struct and prefixes its complaint with the sub-struct's name ("upper.").
template <typename Validatable>
void ValidateField(const char* prefix, const Validatable& field) {
  try {
    field.Validate();
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string(prefix) + error.what());
  }
}

// the forearm at `t_s`: slerp between the bracketing outputs, held before the first and after the
// last. `times_s` is strictly increasing (the filter rejects anything else) and not empty.
Eigen::Quaterniond ForeAt(double t_s, const std::vector<double>& times_s,
                          const std::vector<Eigen::Quaterniond>& q_world_fore) {
  const auto after = std::upper_bound(times_s.begin(), times_s.end(), t_s);
  if (after == times_s.begin()) return q_world_fore.front();
  if (after == times_s.end()) return q_world_fore.back();
  const std::size_t i1 = static_cast<std::size_t>(after - times_s.begin());
  const std::size_t i0 = i1 - 1;
  // equal timestamps pair exactly, not through slerp's rounding.
  if (t_s == times_s[i0]) return q_world_fore[i0];
  const double s = (t_s - times_s[i0]) / (times_s[i1] - times_s[i0]);
  return q_world_fore[i0].slerp(s, q_world_fore[i1]);
}

}  // namespace

void ArmTrackerParams::Validate() const {
  ValidateField("upper.", upper);
  ValidateField("fore.", fore);
  ValidateField("geometry.", geometry);
}

std::vector<ArmEstimate> TrackArm(const std::vector<ImuSample>& upper,
                                  const std::vector<ImuSample>& fore,
                                  const ArmTrackerParams& params) {
  params.Validate();
  if (fore.empty()) throw std::invalid_argument("fore stream is empty");

  // the forearm filter runs first; only accepted samples produce an output to interpolate.
  std::vector<double> fore_times_s;
  std::vector<Eigen::Quaterniond> q_world_fore;
  fore_times_s.reserve(fore.size());
  q_world_fore.reserve(fore.size());
  EulerKf fore_kf(params.fore);
  for (const ImuSample& sample : fore) {
    const std::uint64_t accepted = fore_kf.state().samples;
    fore_kf.Update(sample);
    if (fore_kf.state().samples == accepted) continue;
    fore_times_s.push_back(fore_kf.state().t_s);
    q_world_fore.push_back(fore_kf.q_world_sensor());
  }
  if (fore_times_s.empty()) throw std::invalid_argument("fore stream has no valid sample");

  std::vector<ArmEstimate> estimates;
  estimates.reserve(upper.size());
  EulerKf upper_kf(params.upper);
  for (const ImuSample& sample : upper) {
    upper_kf.Update(sample);
    ArmEstimate estimate;
    estimate.t_s = sample.t_s;
    estimate.q_world_upper = upper_kf.q_world_sensor();
    // a rejected upper sample repeats the last accepted estimate, paired at that estimate's time.
    estimate.q_world_fore = ForeAt(upper_kf.state().t_s, fore_times_s, q_world_fore);
    estimate.pose =
        ForwardKinematics(estimate.q_world_upper, estimate.q_world_fore, params.geometry);
    estimate.angles = ElbowAnglesFrom(estimate.q_world_upper, estimate.q_world_fore);
    estimates.push_back(estimate);
  }
  return estimates;
}

}  // namespace armsim::tracker
