#include "tracker/quat_smoother.h"

#include <Eigen/Cholesky>
#include <limits>

#include "tracker/rotation.h"

namespace armsim::tracker {

const char* OfflineHeadingName(OfflineHeading h) {
  return h == OfflineHeading::kForward ? "forward" : "smoothed";
}

bool OfflineHeadingFromString(std::string_view name, OfflineHeading& out) {
  for (const OfflineHeading h : {OfflineHeading::kForward, OfflineHeading::kSmoothed}) {
    if (name == OfflineHeadingName(h)) {
      out = h;
      return true;
    }
  }
  return false;
}

void SmoothSteps(std::vector<QuatFilterStep>& steps, bool estimate_gyro_bias,
                 OfflineHeading heading) {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  if (steps.empty()) return;
  // steps[k] holds the forward estimate until it is replaced by the output; the last sample's
  // forward estimate already uses every measurement. next_q: the full smoothed estimate of the
  // step after the current one (the recursion needs it whatever the output keeps).
  Eigen::Quaterniond next_q = steps.back().q;
  for (std::size_t k = steps.size(); k-- > 1;) {
    const QuatFilterStep& next = steps[k];  // smoothed
    QuatFilterStep& cur = steps[k - 1];     // forward, about to be smoothed
    if (!next.linked) {                     // a new stretch starts at k: nothing flows back
      next_q = cur.q;
      continue;
    }
    // the smoothed estimate at k seen as an error of the prediction to k
    Vec6 e;
    e.head<3>() = RotationVectorFromQuat(next_q * next.q_pred.conjugate());
    e.tail<3>() = next.b - next.b_pred;
    Vec6 dx = Vec6::Zero();
    if (estimate_gyro_bias) {
      // δx = P·Fᵀ·y with P⁻·y = e; Fᵀ·y = (y_θ, Gᵀ·y_θ + y_b), G = −Δt·R(q_pred)
      const Vec6 y = next.P_pred.llt().solve(e);
      Vec6 fty;
      fty.head<3>() = y.head<3>();
      fty.tail<3>() =
          -next.dt_s * (next.q_pred.toRotationMatrix().transpose() * y.head<3>()) + y.tail<3>();
      dx = cur.P * fty;
    } else {  // F = I on the attitude; the bias is held at zero
      dx.head<3>() =
          cur.P.topLeftCorner<3, 3>() * next.P_pred.topLeftCorner<3, 3>().llt().solve(e.head<3>());
    }
    const Eigen::Quaterniond c = QuatFromRotationVector(dx.head<3>());
    next_q = (c * cur.q).normalized();
    if (heading == OfflineHeading::kForward) {
      // c = swing ⊗ twist, the twist about the world vertical (BROAD's heading part): keep the
      // swing, the inclination part, only.
      const Eigen::Quaterniond twist = Eigen::Quaterniond(c.w(), 0.0, 0.0, c.z()).normalized();
      cur.q = (c * twist.conjugate() * cur.q).normalized();
    } else {
      cur.q = next_q;
    }
    cur.b += dx.tail<3>();
  }
}

std::vector<Eigen::Quaterniond> SmoothOrientation(const QuatFilterParams& params,
                                                  const std::vector<ImuSample>& samples,
                                                  OfflineHeading heading) {
  QuatFilter filter(params);
  std::vector<QuatFilterStep> steps;
  steps.reserve(samples.size());
  std::vector<std::ptrdiff_t> step_of(samples.size(), -1);  // the step that holds each sample
  QuatFilterStep step;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (filter.Update(samples[i], step)) steps.push_back(step);
    if (!steps.empty()) step_of[i] = static_cast<std::ptrdiff_t>(steps.size()) - 1;
  }
  SmoothSteps(steps, params.estimate_gyro_bias, heading);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Quaterniond> out(samples.size(), Eigen::Quaterniond(nan, nan, nan, nan));
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (step_of[i] >= 0) out[i] = steps[static_cast<std::size_t>(step_of[i])].q;
  return out;
}

}  // namespace armsim::tracker
