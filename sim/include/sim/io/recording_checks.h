#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/io/imu_csv.h"

/// Checks on a user's IMU recording, row by row: gaps in time, faulty rows
/// (tracker/sample_health.h) and NaN/Inf rows. Each check counts what it saw; the *Warning
/// functions say it in one line naming the file and the first line concerned (empty when there is
/// nothing to say).
namespace armsim::sim {

/// A time step longer than this many median steps is a gap.
constexpr double kGapFactor = 5.0;

/// Bits of the `flags` column of `armsim track`'s outputs (docs/track.md).
enum TrackFlag : unsigned {
  kFlagNotFinite = 1u,        ///< the input row has NaN/Inf: ignored, the row holds the estimate
  kFlagGap = 2u,              ///< time step before this row > kGapFactor × the median step
  kFlagNotInitialised = 4u,   ///< no estimate yet (no finite sample so far): q is nan
  kFlagInitialised = 8u,      ///< the filter (re)initialised from acc/mag on this row
  kFlagAccSkipped = 16u,      ///< accelerometer update skipped (|a| − g outside the gate)
  kFlagHeadingSkipped = 32u,  ///< magnetometer heading update skipped
  kFlagMagDisturbed = 64u,    ///< field judged disturbed (QuatFilter)
  kFlagAtRest = 128u,         ///< rest detected (QuatFilter)
  kFlagSaturated = 256u,      ///< a gyro/accelerometer channel at full scale
  kFlagFrozen = 512u,         ///< the input stopped changing: identical to the last 3 rows
  kFlagAllZero = 1024u,       ///< every sensor channel reads exactly 0
};

/// Rows SampleHealth judged faulty, per fault (saturated, frozen, all zero): how many and the
/// first (file line).
struct FaultStats {
  std::size_t count[3] = {0, 0, 0}, first_line[3] = {0, 0, 0};
  /// `faults`: SampleHealth's bits; returns the TrackFlag bits of this row.
  unsigned Add(std::uint32_t faults, std::size_t line);
};

/// Steps longer than kGapFactor × the median step.
struct GapStats {
  std::size_t count = 0, first_line = 0;
  double first_s = 0.0, largest_s = 0.0;
  void Add(double dt_s, std::size_t line);
};

/// The time steps of a recording read whole (`lines`: each sample's file line, as
/// ImuCsvReport::lines): their median and the gaps, steps longer than kGapFactor × the median,
/// each named by the line it ends at.
struct TimeSteps {
  double median_s = 0.0;
  GapStats gaps;
};
TimeSteps StepsOf(const std::vector<tracker::ImuSample>& samples,
                  const std::vector<std::uint32_t>& lines);

/// How a recording to be tracked is read: the magnetometer required, NaN/Inf rows kept (they are
/// flagged, not fatal).
ImuCsvOptions TrackedRecordingCsvOptions(const RecordingFormat& format = {});

/// The median of `v`, which it reorders; 0 for an empty v.
double MedianInPlace(std::vector<double>& v);

/// The slowest rate a recording is taken to have: no MEMS IMU delivers below 1 Hz (the same
/// floor as a scenario's `imu.*.rate_hz`), so a slower median step means the times are not in the
/// unit assumed.
constexpr double kMinRecordingRateHz = 1.0;

/// Throws InputError when the median time step is longer than 1 / kMinRecordingRateHz, saying
/// which --time-unit the column's magnitude suggests (`time_unit_s`: the unit assumed).
void CheckPlausibleStep(const std::string& path, double median_step_s, double time_unit_s);

/// Seconds per unit for a --time-unit name (s, ms, us, ns); false for another name.
bool TimeUnitSeconds(const std::string& name, double& seconds);

/// Throws InputError when every one of `rows` rows has a NaN/Inf value.
void CheckSomeFinite(const std::string& path, const ImuCsvReport& report, std::size_t rows);

std::string NonFiniteWarning(const std::string& path, const ImuCsvReport& report);
/// One line on the gaps ("PATH:LINE: N gaps in time (...): CONSEQUENCE"); empty without gaps.
std::string GapWarning(const std::string& path, const GapStats& gaps, double median_step_s,
                       const std::string& consequence = "the rows after them carry flag 2");
std::vector<std::string> FaultWarnings(const std::string& path, const FaultStats& faults);

}  // namespace armsim::sim
