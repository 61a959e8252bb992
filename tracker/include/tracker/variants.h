#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tracker/arm_pipeline.h"

/// The library's named arm trackers and the ablations that show what each of their choices buys.
/// A scenario's `tracker.variant`, `armsim track --variant` and `armsim run --compare` all come
/// from here, so an installed armsim::tracker gives a user the very same trackers.
namespace armsim::tracker {

/// "paper", "tilt_compensated", "armsim": the names ArmTrackerVariant knows, in that order.
const std::vector<std::string>& ArmTrackerVariantNames();

/// The names joined for a message: "paper, tilt_compensated, armsim".
std::string ArmTrackerVariantList();

/// The named tracker's parameters (every other field at its default); nullopt for another name.
/// - paper: the method as printed: EulerKf per IMU, the heading of eq. 9, infeasible elbow
///   orientations rejected (§4).
/// - tilt_compensated: EulerKf with a levelled (tilt-compensated) heading, no constraints.
/// - armsim: QuatFilter per IMU (gyro-bias estimation, rest detection, magnetic rejection) with a
///   short accelerometer low-pass, the nearest feasible elbow (project), and zero-phase smoothing
///   of the skin's wobble (docs/tracker.md, "The armsim variant").
std::optional<ArmTrackerParams> ArmTrackerVariant(std::string_view name);

/// One tracker of a comparison: a label and its parameters.
struct NamedTracker {
  std::string name;
  ArmTrackerParams params;
};

/// Ablations of `base`, each with one of its choices taken back: every other constraint mode
/// ("constraints: MODE"; pseudo_measurement only with the quaternion filter), "no gyro-bias
/// estimation" (quaternion filter), "no alignment", "no warm start", "no smoothing" (where `base`
/// uses them), in that order.
std::vector<NamedTracker> Ablations(const ArmTrackerParams& base);

}  // namespace armsim::tracker
