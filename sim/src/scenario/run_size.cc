#include "sim/scenario/run_size.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>

#include "sim/io/errors.h"
#include "sim/io/one_line.h"
#include "sim/motion/motion_builder.h"
#include "sim/motion/playback.h"
#include "tracker/imu_sample.h"

namespace armsim::sim {
namespace {

// Typical bytes of one CSV row (shortest round-trip numbers): imu_*.csv has 10 numbers,
// timeseries.csv 67. An estimate for messages and limits, not a bound.
constexpr double kImuRowBytes = 130.0, kTimeseriesRowBytes = 800.0;
// Heap bytes of one Eigen::VectorXd of the arm's joints with its allocation overhead.
constexpr double kDof = static_cast<double>(kArmDof);
constexpr double kPoseBytes = sizeof(Eigen::VectorXd) + 8.0 * kDof + 16.0;
// The decimators (sim/sensors/decimator.h) span ±8 output periods at the internal rate: per unit,
// taps plus the held window of three sensor series, for the ideal signal and the part's model.
constexpr double kDecimatorSpanPeriods = 8.0;
constexpr double kDecimatorBytesPerTap = 2.0 * (8.0 + 3.0 * sizeof(Eigen::Vector3d));

std::string Seconds(double s) {
  char buf[64];
  if (s >= 3600.0)
    std::snprintf(buf, sizeof buf, "%.3g s (%.3g h)", s, s / 3600.0);
  else
    std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}

}  // namespace

std::string FormatBytes(double b) {
  char buf[64];
  const char* unit[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int i = 0;
  while (b >= 1000.0 && i < 5) b /= 1000.0, ++i;
  if (b >= 1000.0)
    std::snprintf(buf, sizeof buf, "%.3g %s", b, unit[i]);
  else
    std::snprintf(buf, sizeof buf, i == 0 ? "%.0f %s" : "%.1f %s", b, unit[i]);
  return buf;
}

RunSize EstimateRunSize(const Scenario& sc) {
  RunSize z;
  z.simulated_s = MotionDurationS(sc.motion, sc.calibration_posture);
  z.steps = z.simulated_s * sc.internal_rate_hz + 1.0;
  const double upper = z.simulated_s * sc.upper.rate_hz + 1.0;
  const double fore = z.simulated_s * sc.fore.rate_hz + 1.0;
  z.samples = upper + fore;
  z.output_bytes = kImuRowBytes * z.samples + kTimeseriesRowBytes * upper;

  double best = -1.0;
  const auto add = [&](double bytes, const std::string& key) {
    z.memory_bytes += bytes;
    if (bytes > best) best = bytes, z.memory_key = key;
  };
  const auto single = [](const auto& s) -> double {
    using T = std::decay_t<decltype(s)>;
    if constexpr (std::is_same_v<T, WristPathMotionSpec>)  // knots, spline, build copy
      return IkKnotCount(s) * (2.0 * 8.0 * kDof + kPoseBytes);
    else if constexpr (std::is_same_v<T, JointAnglesMotionSpec>)  // file, spline, copy
      return s.track ? static_cast<double>(s.track->t_s.size()) *
                           (sizeof(double) * (2.0 + 3.0 * kDof) + kPoseBytes)
                     : 0.0;
    else if constexpr (std::is_same_v<T, ElbowCyclesMotionSpec>)
      return (2.0 * s.count + 3.0) * (8.0 + kPoseBytes);
    else
      return 2.0 * static_cast<double>(s.keyframes.size()) * (8.0 + kPoseBytes);
  };
  add(std::visit(
          [&](const auto& s) -> double {
            using T = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<T, SequenceMotionSpec>) {  // every part held at once
              double sum = 0.0;
              for (const SingleMotionSpec& p : s.parts)
                sum += std::visit(single, p) + 4.0 * (8.0 + kPoseBytes);
              return sum;
            } else {
              return single(s);
            }
          },
          sc.motion),
      "motion");
  for (const auto& [imu, key] :
       {std::pair{&sc.upper, "imu.upper.rate_hz"}, std::pair{&sc.fore, "imu.fore.rate_hz"}}) {
    const double factor = sc.internal_rate_hz / imu->rate_hz;
    add((2.0 * kDecimatorSpanPeriods * factor + 1.0) * kDecimatorBytesPerTap, key);
  }
  // a `calibration:` fit needs the whole recording: raw and corrected samples, and the truth
  // for the trackers that run on the corrected ones
  if (sc.calibration.enabled)
    add(z.samples * 2.0 * sizeof(tracker::ImuSample) + upper * sizeof(TruthSample), "calibration");
  return z;
}

void CheckRunSize(const Scenario& sc, const RunLimits& limits) {
  const RunSize z = EstimateRunSize(sc);
  const std::string where = sc.motion_where.empty() ? sc.file : sc.motion_where;
  if (!(z.simulated_s <= limits.max_duration_s))
    throw ScenarioError(where + ": motion: the run would simulate " + Seconds(z.simulated_s) +
                        ", over the limit of " + Seconds(limits.max_duration_s) +
                        " (raise it with --max-duration S)");
  if (!(z.memory_bytes <= limits.max_memory_bytes))
    throw ScenarioError((z.memory_key == "motion" ? where : sc.file) + ": " + z.memory_key +
                        ": the run would need about " + FormatBytes(z.memory_bytes) +
                        " of memory, over the limit of " + FormatBytes(limits.max_memory_bytes) +
                        " (raise it with --max-memory MB)");
}

}  // namespace armsim::sim
