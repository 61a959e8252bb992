#pragma once

#include <cstdint>

#include "tracker/imu_sample.h"

/// Faults of a sensor that the fusion itself cannot tell from motion: a channel pinned at the end
/// of its range (saturation), a sensor whose output stops changing (a frozen driver or FIFO) and
/// one that reads exactly zero everywhere (dead, or unpowered). A filter fed such samples goes on
/// producing numbers; SampleHealth says which samples to distrust, so that a caller can flag
/// them (armsim track: output flags 256, 512, 1024) instead of degrading silently.
namespace armsim::tracker {

/// What SampleHealth::Check reports for one sample (bits, OR-ed).
enum SampleFault : std::uint32_t {
  kSampleOk = 0u,
  kSaturated = 1u,  ///< a gyro or accelerometer channel at or beyond its full-scale range (a finite
                    ///< value: NaN and ±Inf are not readings)
  /// all nine channels bit-identical over frozen_samples samples; a gyro reading exactly 0 on all
  /// axes (a noise-free simulated part at rest) is never called frozen
  kFrozen = 2u,
  kAllZero = 4u,  ///< all nine channels exactly 0 (an accelerometer never reads 0 on earth)
};

struct SampleHealthParams {
  /// Full-scale ranges; a channel with |value| ≥ range · (1 − 1e-3) is saturated. Defaults: the
  /// largest common MEMS ranges, ±2000 °/s and ±16 g; set them to the part's configured range.
  double gyro_range_radps = 34.9;
  double acc_range_mps2 = 156.9;
  /// Consecutive identical samples (counting the first) that make a freeze. Real sensors carry
  /// noise in the last bits; four identical 9-channel samples in a row do not happen by chance.
  int frozen_samples = 4;
  /// Throws ParamError (tracker/param_error.h) naming the field.
  void Validate() const;
};

/// Looks at each sample in order; cheap (a few comparisons), no allocation.
class SampleHealth {
 public:
  explicit SampleHealth(const SampleHealthParams& params = {});  ///< validates params
  /// The faults of `s` (kSampleOk when none). Non-finite values are not judged here.
  std::uint32_t Check(const ImuSample& s);

 private:
  SampleHealthParams params_;
  ImuSample last_;
  bool have_last_ = false;
  int same_run_ = 0;  ///< samples so far equal to last_, counting last_ itself
};

}  // namespace armsim::tracker
