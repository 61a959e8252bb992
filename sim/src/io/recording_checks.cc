#include "sim/io/recording_checks.h"

#include <algorithm>
#include <cstdio>

#include "sim/io/errors.h"
#include "sim/io/one_line.h"

namespace armsim::sim {
namespace {

constexpr unsigned kFaultFlags[3] = {kFlagSaturated, kFlagFrozen, kFlagAllZero};

}  // namespace

ImuCsvOptions TrackedRecordingCsvOptions(const RecordingFormat& format) {
  ImuCsvOptions opt;
  opt.format = format;
  opt.require_mag = true;
  opt.allow_nonfinite = true;
  return opt;
}

unsigned FaultStats::Add(std::uint32_t faults, std::size_t line) {
  unsigned flags = 0u;
  for (int i = 0; i < 3; ++i) {
    if ((faults & (1u << i)) == 0u) continue;
    if (count[i]++ == 0) first_line[i] = line;
    flags |= kFaultFlags[i];
  }
  return flags;
}

void GapStats::Add(double dt_s, std::size_t line) {
  if (count++ == 0) first_line = line, first_s = dt_s;
  largest_s = std::max(largest_s, dt_s);
}

TimeSteps StepsOf(const std::vector<tracker::ImuSample>& samples,
                  const std::vector<std::uint32_t>& lines) {
  std::vector<double> dt;
  dt.reserve(samples.size());
  for (std::size_t i = 1; i < samples.size(); ++i)
    dt.push_back(samples[i].t_s - samples[i - 1].t_s);
  std::vector<double> sorted = dt;
  TimeSteps t;
  t.median_s = MedianInPlace(sorted);
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (!(dt[i] > kGapFactor * t.median_s)) continue;
    // the line of sample i + 1 (without the lines: header, then one row a line)
    t.gaps.Add(dt[i], i + 1 < lines.size() ? lines[i + 1] : i + 3);
  }
  return t;
}

void CheckPlausibleStep(const std::string& path, double median_step_s, double time_unit_s) {
  if (!(median_step_s > 1.0 / kMinRecordingRateHz)) return;
  const double raw = median_step_s / time_unit_s;  // in the column's own unit
  std::string what;
  if (time_unit_s == 1.0) {
    const char* unit = raw < 1e3 ? "ms" : raw < 1e6 ? "us" : "ns";
    const char* name = raw < 1e3 ? "milliseconds" : raw < 1e6 ? "microseconds" : "nanoseconds";
    what = std::string("the times are not in seconds; if they are ") + name +
           ", give --time-unit " + unit;
  } else {
    what = "the times are not in the --time-unit given";
  }
  throw InputError(path + ": the median time step is " + FormatNumber(median_step_s) + " s (" +
                   FormatNumber(1.0 / median_step_s) + " Hz): no IMU records that slowly, so " +
                   what);
}

bool TimeUnitSeconds(const std::string& name, double& seconds) {
  if (name == "s")
    seconds = 1.0;
  else if (name == "ms")
    seconds = 1e-3;
  else if (name == "us")
    seconds = 1e-6;
  else if (name == "ns")
    seconds = 1e-9;
  else
    return false;
  return true;
}

double MedianInPlace(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void CheckSomeFinite(const std::string& path, const ImuCsvReport& report, std::size_t rows) {
  if (report.nonfinite_rows == rows) {
    throw InputError(path + ": every row has a NaN/Inf value (first at line " +
                     std::to_string(report.first_nonfinite_line) + "): nothing to track");
  }
}

std::string NonFiniteWarning(const std::string& path, const ImuCsvReport& report) {
  if (report.nonfinite_rows == 0) return {};
  return path + ":" + std::to_string(report.first_nonfinite_line) + ": " +
         std::to_string(report.nonfinite_rows) + " row" + (report.nonfinite_rows == 1 ? "" : "s") +
         " with NaN/Inf values (first here, column '" + report.first_nonfinite_column +
         "'): the filter ignores them; their output rows hold the last estimate (flag 1)";
}

std::string GapWarning(const std::string& path, const GapStats& g, double median_step_s,
                       const std::string& consequence) {
  if (g.count == 0) return {};
  return path + ":" + std::to_string(g.first_line) + ": " + std::to_string(g.count) + " gap" +
         (g.count == 1 ? "" : "s") + " in time (step > " + FormatNumber(kGapFactor) +
         " × the median " + FormatNumber(median_step_s) + " s; the first " +
         FormatNumber(g.first_s) + " s before this line, the largest " + FormatNumber(g.largest_s) +
         " s): " + consequence;
}

std::vector<std::string> FaultWarnings(const std::string& path, const FaultStats& f) {
  static const char* const kWhat[3] = {
      "at full scale (saturated; judged against ±2000 °/s and ±16 g)",
      "frozen (identical to the 3 rows before)", "all zero (a dead or unpowered sensor)"};
  std::vector<std::string> out;
  for (int i = 0; i < 3; ++i) {
    if (f.count[i] == 0) continue;
    out.push_back(path + ":" + std::to_string(f.first_line[i]) + ": " + std::to_string(f.count[i]) +
                  " row" + (f.count[i] == 1 ? "" : "s") + " " + kWhat[i] +
                  " (first here): the filter still uses them; their output rows carry " + "flag " +
                  std::to_string(kFaultFlags[i]));
  }
  return out;
}

}  // namespace armsim::sim
