#pragma once

#include <Eigen/Geometry>
#include <string_view>
#include <vector>

#include "tracker/quat_filter.h"

/// Offline orientation: the QuatFilter run forward over a whole recording, then a
/// Rauch–Tung–Striebel backward pass over its error state (Rauch, Tung & Striebel 1965; for a
/// multiplicative quaternion filter as in Markley & Crassidis 2014, §6), so that each sample's
/// estimate uses every measurement of the recording, later ones included: the heading and bias
/// learned after a disturbance or a slow start correct what came before.
///
/// The backward pass is linear in the error state about the forward estimates: with the
/// prediction F = [[I, G], [0, I]], G = −Δt·R(q_pred) (the filter's own, tracker/quat_filter.cc),
///   C_k = P_k·Fᵀ·(P⁻_{k+1})⁻¹,  δx_k = C_k·(x^s_{k+1} ⊖ x⁻_{k+1}),  x^s_k = x_k ⊕ δx_k,
/// where ⊖ is the global attitude error Log(q^s ⊗ q⁻⁻¹) and the bias difference, and ⊕ its
/// inverse (q ← Exp(δθ) ⊗ q). The forward pass's decisions (gating, rest, disturbance rejection)
/// are kept as they were made: the smoother re-weighs information, it does not re-judge it. A
/// re-initialisation (a gap) starts a new, independent stretch.
///
/// What the output keeps of the heading is a choice (OfflineHeading). The smoother assumes white
/// measurement errors; the magnetometer's are not: indoors the field differs from place to place
/// by degrees, so its heading error is correlated over the whole time the sensor stays in one
/// region. Averaging such errors moves them rather than shrinking them: the later field's heading
/// is carried into the stretch before it. Gravity is the same everywhere, so the inclination's
/// errors are the accelerometer's noise and the linear accelerations, which do average out.
namespace armsim::tracker {

enum class OfflineHeading {
  /// the smoothed inclination with the forward pass's heading: each step's correction without its
  /// twist about the world vertical (the default)
  kForward,
  /// the whole smoothed orientation, heading included: for a field without gradients (outdoors,
  /// away from steel)
  kSmoothed,
};

/// "forward" | "smoothed" (`armsim track --offline-heading`).
const char* OfflineHeadingName(OfflineHeading h);
/// The value of a name above; false (and `out` unchanged) for any other text.
bool OfflineHeadingFromString(std::string_view name, OfflineHeading& out);

/// The backward pass over a forward pass's steps (QuatFilter::Update(sample, step), in the order
/// fed): replaces each step's q (as `heading` says) and b by the smoothed estimate.
/// `estimate_gyro_bias` is the filter's parameter of that name (false: the bias stayed zero and
/// is not smoothed).
void SmoothSteps(std::vector<QuatFilterStep>& steps, bool estimate_gyro_bias,
                 OfflineHeading heading = OfflineHeading::kForward);

/// A whole recording forward through a QuatFilter with `params`, then smoothed: sensor → world
/// (NED) per sample; a sample the filter ignored (QuatFilter::Update) gets the estimate of the
/// accepted one before it, as the forward filter holds it, and any before the first accepted NaN.
/// Holds sizeof(QuatFilterStep) ≈ 0.7 KB per sample while it runs.
std::vector<Eigen::Quaterniond> SmoothOrientation(
    const QuatFilterParams& params, const std::vector<ImuSample>& samples,
    OfflineHeading heading = OfflineHeading::kForward);

}  // namespace armsim::tracker
