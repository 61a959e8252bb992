#include "tracker/sample_health.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tracker/param_error.h"

namespace armsim::tracker {

namespace {

// within a thousandth of full scale: an ADC pinned at its last code reads the range or a hair
// under it once scaled
constexpr double kFullScaleFraction = 1.0 - 1e-3;

bool Same(const ImuSample& a, const ImuSample& b) {
  return a.gyr_radps == b.gyr_radps && a.acc_mps2 == b.acc_mps2 && a.mag_uT == b.mag_uT;
}

}  // namespace

void SampleHealthParams::Validate() const {
  const ParamCheck check("SampleHealthParams");
  check.Positive("gyro_range_radps", gyro_range_radps);
  check.Positive("acc_range_mps2", acc_range_mps2);
  check.AtLeast("frozen_samples", frozen_samples, 2);
}

SampleHealth::SampleHealth(const SampleHealthParams& params) : params_(params) {
  params_.Validate();
}

std::uint32_t SampleHealth::Check(const ImuSample& s) {
  std::uint32_t faults = kSampleOk;
  // a finite value at full scale: a NaN or ±Inf is a non-finite sample (flagged as that by the
  // reader), not a saturated one
  const auto at_full_scale = [](const Eigen::Vector3d& v, double range) {
    for (int i = 0; i < 3; ++i)
      if (std::isfinite(v[i]) && std::abs(v[i]) >= kFullScaleFraction * range) return true;
    return false;
  };
  if (at_full_scale(s.gyr_radps, params_.gyro_range_radps) ||
      at_full_scale(s.acc_mps2, params_.acc_range_mps2))
    faults |= kSaturated;
  if (s.gyr_radps.isZero(0.0) && s.acc_mps2.isZero(0.0) && s.mag_uT.isZero(0.0)) faults |= kAllZero;
  // a gyro reading exactly 0 on all three axes is a noise-free source at rest (armsim's ideal
  // parts), not a stale driver: a real part's noise and bias never give three exact zeros
  const bool noise_free_rest = s.gyr_radps.isZero(0.0);
  same_run_ = have_last_ && !noise_free_rest && Same(s, last_) ? same_run_ + 1 : 1;
  if (same_run_ >= params_.frozen_samples) faults |= kFrozen;
  last_ = s;
  have_last_ = true;
  return faults;
}

}  // namespace armsim::tracker
