#include "track_cmd.h"

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "imu_csv.h"
#include "sim/atomic_file.h"
#include "sim/calibration_run.h"
#include "sim/scenario.h"
#include "tracker/arm_pipeline.h"
#include "tracker/euler_kf.h"
#include "tracker/rotation.h"
#include "tracker/sample_health.h"
#if ARMSIM_HAVE_QUAT_FILTER
#include "tracker/quat_filter.h"
#endif

namespace armsim::apps {

namespace {

namespace fs = std::filesystem;
using tracker::ImuSample;

constexpr int kOk = 0, kBadInput = 2, kOutputFailed = 3;
constexpr double kGravity_mps2 = 9.80665;
constexpr double kGapFactor = 5.0;                 // a step > 5 × the median step is a gap
constexpr double kReferenceTimeTol_s = 1e-6;    // reference and IMU rows pair at equal times
constexpr std::size_t kProgressRows = 1000000;  // a progress line for files this long

// `flags` bits of OUT.csv (docs/track.md)
enum : unsigned {
  kFlagNotFinite = 1u,        // the input row has NaN/Inf: ignored, the row holds the estimate
  kFlagGap = 2u,              // time step before this row > 5 × the median step
  kFlagNotInitialised = 4u,   // no estimate yet (no finite sample so far): q is nan
  kFlagInitialised = 8u,      // the filter (re)initialised from acc/mag on this row
  kFlagAccSkipped = 16u,      // accelerometer update skipped (|a| − g outside the gate)
  kFlagHeadingSkipped = 32u,  // magnetometer heading update skipped
  kFlagMagDisturbed = 64u,    // field judged disturbed (QuatFilter)
  kFlagAtRest = 128u,         // rest detected (QuatFilter)
  kFlagSaturated = 256u,  // a gyro/accelerometer channel at full scale (tracker/sample_health.h)
  kFlagFrozen = 512u,     // the input stopped changing: identical to the last 3 rows
  kFlagAllZero = 1024u,   // every sensor channel reads exactly 0
};

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct OutputFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Num(double v, const char* fmt = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

void Warn(const std::string& what) {
  std::fprintf(stderr, "armsim track: warning: %s\n", what.c_str());
}

// ---- number formatting into a preallocated buffer (no allocation per row) ----------------------

constexpr std::uint64_t kPow10[] = {1ull,         10ull,         100ull,        1000ull,
                                    10000ull,     100000ull,     1000000ull,    10000000ull,
                                    100000000ull, 1000000000ull, 10000000000ull};
constexpr std::size_t kMaxField = 25;  // the longest text any of the writers below produce

char* WriteNonFinite(char* p, double x) {
  const char* s = std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  while (*s != '\0') *p++ = *s++;
  return p;
}

// Shortest text that reads back as exactly x.
char* WriteShortest(char* p, double x) {
  if (!std::isfinite(x)) return WriteNonFinite(p, x);
  return std::to_chars(p, p + kMaxField, x).ptr;
}

// x with `decimals` (≤ 10) digits after the point; values too large for that fall back to the
// shortest form.
// "00" … "99"
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// v as exactly n digits, zero-padded on the left (v < 10^n)
char* WriteDigits(char* p, std::uint64_t v, int n) {
  char* const end = p + n;
  char* q = end;
  for (; n >= 2; n -= 2) {
    q -= 2;
    std::memcpy(q, kDigitPairs + 2 * (v % 100), 2);
    v /= 100;
  }
  if (n == 1) *--q = static_cast<char>('0' + v);
  return end;
}

char* WriteFixed(char* p, double x, int decimals) {
  if (!std::isfinite(x)) return WriteNonFinite(p, x);
  const double scaled = std::abs(x) * static_cast<double>(kPow10[decimals]);
  if (!(scaled < 1e15)) return WriteShortest(p, x);
  const std::uint64_t n = static_cast<std::uint64_t>(scaled + 0.5);
  if (x < 0.0 && n != 0) *p++ = '-';
  const std::uint64_t whole = n / kPow10[decimals];
  if (whole < 10)
    *p++ = static_cast<char>('0' + whole);
  else
    p = std::to_chars(p, p + 20, whole).ptr;
  if (decimals > 0) {
    *p++ = '.';
    p = WriteDigits(p, n % kPow10[decimals], decimals);
  }
  return p;
}

char* WriteText(char* p, std::string_view s) {
  std::copy(s.begin(), s.end(), p);
  return p + s.size();
}

// Writes a file so that a reader never sees a partial one, with sim::WriteFileAtomic's recipe
// (a temporary beside it, fsync, rename; removed on failure), but from one fixed buffer flushed as
// it fills: rows are formatted into it with std::to_chars and a large output is never held whole
// in memory (fresh pages cost more here than the formatting).
class AtomicWriter {
 public:
  explicit AtomicWriter(std::string path)
      : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputFailed(path_ + ": cannot write: " + std::strerror(errno));
    buf_.reset(new char[kCapacity]);
  }
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;
  ~AtomicWriter() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(tmp_.c_str());
  }
  // room for `bytes` (≤ kCapacity) more; returns where to write
  char* Need(std::size_t bytes) {
    if (kCapacity - used_ < bytes) Flush();
    return buf_.get() + used_;
  }
  void Commit(char* end) { used_ = static_cast<std::size_t>(end - buf_.get()); }
  std::size_t bytes() const { return written_ + used_; }
  void Finish() {
    Flush();
    if (::fsync(fd_) != 0) Fail("fsync failed");
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) Fail("close failed");
    if (::rename(tmp_.c_str(), path_.c_str()) != 0) Fail("rename failed");
    committed_ = true;
  }

 private:
  static constexpr std::size_t kCapacity = std::size_t{1} << 20;
  [[noreturn]] void Fail(const char* what) {
    throw OutputFailed(path_ + ": " + what + ": " + std::strerror(errno));
  }
  void Flush() {
    const char* p = buf_.get();
    std::size_t left = used_;
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        Fail("write failed");
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    written_ += used_;
    used_ = 0;
  }
  std::string path_, tmp_;
  int fd_ = -1;
  std::unique_ptr<char[]> buf_;
  std::size_t used_ = 0, written_ = 0;
  bool committed_ = false;
};

// q with w ≥ 0 (q and −q are the same rotation), scalar first.
char* WriteQuat(char* p, const Eigen::Quaterniond& q) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 4; ++k) {
    *p++ = ',';
    p = WriteFixed(p, sign * c[k], 9);
  }
  return p;
}

// ---- checks on a recording, sample by sample ----------------------------------------------------

// Gaps: steps longer than kGapFactor × the median step.
/// Rows SampleHealth judged faulty, per fault: how many and the first (file line).
struct FaultStats {
  std::size_t count[3] = {0, 0, 0}, first_line[3] = {0, 0, 0};
  /// `faults`: SampleHealth's bits; returns the output flag bits.
  unsigned Add(std::uint32_t faults, std::size_t line) {
    static constexpr unsigned kFlags[3] = {kFlagSaturated, kFlagFrozen, kFlagAllZero};
    unsigned flags = 0u;
    for (int i = 0; i < 3; ++i) {
      if ((faults & (1u << i)) == 0u) continue;
      if (count[i]++ == 0) first_line[i] = line;
      flags |= kFlags[i];
    }
    return flags;
  }
};

void WarnFaults(const std::string& path, const FaultStats& f) {
  static const char* const kWhat[3] = {
      "at full scale (saturated; judged against ±2000 °/s and ±16 g)",
      "frozen (identical to the 3 rows before)", "all zero (a dead or unpowered sensor)"};
  static constexpr unsigned kFlags[3] = {kFlagSaturated, kFlagFrozen, kFlagAllZero};
  for (int i = 0; i < 3; ++i) {
    if (f.count[i] == 0) continue;
    Warn(path + ":" + std::to_string(f.first_line[i]) + ": " + std::to_string(f.count[i]) + " row" +
         (f.count[i] == 1 ? "" : "s") + " " + kWhat[i] +
         " (first here): the filter still uses them; their output rows carry flag " +
         std::to_string(kFlags[i]));
  }
}

struct GapStats {
  std::size_t count = 0, first_line = 0;
  double first_s = 0.0, largest_s = 0.0;
  void Add(double dt, std::size_t line) {
    if (count++ == 0) first_line = line, first_s = dt;
    largest_s = std::max(largest_s, dt);
  }
};

double MedianInPlace(std::vector<double>& v) {  // reorders v
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
double MedianOf(std::vector<double> v) { return MedianInPlace(v); }

void CheckSomeFinite(const std::string& path, const ImuCsvReport& report, std::size_t rows) {
  if (report.nonfinite_rows == rows) {
    throw BadInput(path + ": every row has a NaN/Inf value (first at line " +
                   std::to_string(report.first_nonfinite_line) + "): nothing to track");
  }
}

void WarnNonFinite(const std::string& path, const ImuCsvReport& report) {
  if (report.nonfinite_rows == 0) return;
  Warn(path + ":" + std::to_string(report.first_nonfinite_line) + ": " +
       std::to_string(report.nonfinite_rows) + " row" + (report.nonfinite_rows == 1 ? "" : "s") +
       " with NaN/Inf values (first here, column '" + report.first_nonfinite_column +
       "'): the filter ignores them; their output rows hold the last estimate (flag 1)");
}

void WarnGaps(const std::string& path, const GapStats& g, double median_step_s) {
  if (g.count == 0) return;
  Warn(path + ":" + std::to_string(g.first_line) + ": " + std::to_string(g.count) + " gap" +
       (g.count == 1 ? "" : "s") + " in time (step > " + Num(kGapFactor) + " × the median " +
       Num(median_step_s) + " s; the first " + Num(g.first_s) +
       " s before this line, the largest " + Num(g.largest_s) + " s): the rows after them " +
       "carry flag 2");
}

ImuCsvOptions TrackCsvOptions() {
  ImuCsvOptions opt;
  opt.require_mag = true;
  opt.allow_nonfinite = true;  // NaN/Inf rows are flagged, not fatal
  return opt;
}

std::optional<tracker::AccelCalibration> LoadCalibration(const std::string& cal_path) {
  if (cal_path.empty()) return std::nullopt;
  try {
    return sim::LoadAccelCalibrationJson(cal_path);
  } catch (const std::runtime_error& e) {
    throw BadInput(e.what());
  }
}

// ---- the arm: both recordings in memory (TrackArm takes vectors) --------------------------------

struct Recording {
  std::string path;
  std::vector<ImuSample> samples;
  ImuCsvReport report;
};

Recording LoadRecording(const std::string& path, const std::string& cal_path) {
  Recording r;
  r.path = path;
  try {
    r.samples = ReadImuCsv(path, TrackCsvOptions(), &r.report);
  } catch (const std::runtime_error& e) {
    throw BadInput(e.what());
  }
  const std::size_t n = r.samples.size();
  try {
    CheckImuUnits(path, r.samples, r.report);
  } catch (const ImuUnitsError& e) {
    throw BadInput(e.what());
  }
  CheckSomeFinite(path, r.report, n);
  WarnNonFinite(path, r.report);
  std::vector<double> steps;
  steps.reserve(n);
  for (std::size_t i = 1; i < n; ++i) steps.push_back(r.samples[i].t_s - r.samples[i - 1].t_s);
  const double median = MedianOf(steps);
  GapStats gaps;
  for (std::size_t i = 1; i < n; ++i)
    if (steps[i - 1] > kGapFactor * median) gaps.Add(steps[i - 1], r.report.lines[i]);
  WarnGaps(path, gaps, median);
  tracker::SampleHealth health;
  FaultStats faults;
  for (std::size_t i = 0; i < n; ++i) faults.Add(health.Check(r.samples[i]), r.report.lines[i]);
  WarnFaults(path, faults);
  if (const auto cal = LoadCalibration(cal_path))
    r.samples = sim::ApplyAccelCalibration(*cal, std::move(r.samples), kGravity_mps2);
  return r;
}

// ---- reference and score ------------------------------------------------------------------------

struct Reference {
  std::string path;
  ReferenceCsv csv;
  std::vector<Eigen::Quaterniond> q;  // normalised; NaN where there is none
  std::size_t movement = 0;           // rows with movement = 1
  std::size_t scorable = 0;           // … and a usable quaternion
};

Reference LoadReference(const std::string& path) {
  Reference ref;
  ref.path = path;
  try {
    ref.csv = ReadReferenceCsv(path);
  } catch (const std::runtime_error& e) {
    throw BadInput(e.what());
  }
  const auto& rows = ref.csv.rows;
  ref.q.resize(rows.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Quaterniond q = tracker::QuatFromWxyz(rows[i].wxyz);
    const double norm = q.norm();
    const bool usable = std::isfinite(norm) && norm > 0.5 && norm < 1.5;
    ref.q[i] =
        usable ? Eigen::Quaterniond(q.coeffs() / norm) : Eigen::Quaterniond(nan, nan, nan, nan);
    if (rows[i].movement) {
      ++ref.movement;
      if (usable) ++ref.scorable;
    }
  }
  if (ref.scorable == 0) {
    throw BadInput(path + ": no row with movement = 1 and a finite quaternion (" +
                   std::to_string(ref.movement) + " with movement = 1): nothing to score");
  }
  return ref;
}

[[noreturn]] void ReferenceLengthMismatch(const Reference& ref, const std::string& imu_path,
                                          std::size_t imu_rows) {
  throw BadInput(ref.path + ": " + std::to_string(ref.csv.rows.size()) + " rows, but " + imu_path +
                 " has " + std::to_string(imu_rows) +
                 ": the reference needs one row per IMU row, at the same times");
}

struct Score {
  std::size_t scored = 0, no_estimate = 0;
  double sum_total = 0.0, sum_heading = 0.0, sum_inclination = 0.0;  // rad²
  double Rmse(double sum) const {
    return scored > 0 ? std::sqrt(sum / static_cast<double>(scored)) * tracker::kDegPerRad
                      : std::numeric_limits<double>::quiet_NaN();  // null in the JSON
  }
};

// ---- the single-IMU run -------------------------------------------------------------------------

std::uint64_t AccUpdates(const tracker::EulerKfState& s) { return s.tilt_updates; }
unsigned FilterFlags(const tracker::EulerKfState&) { return 0u; }
#if ARMSIM_HAVE_QUAT_FILTER
std::uint64_t AccUpdates(const tracker::QuatFilterState& s) { return s.acc_updates; }
unsigned FilterFlags(const tracker::QuatFilterState& s) {
  return (s.mag_disturbed ? kFlagMagDisturbed : 0u) | (s.at_rest ? kFlagAtRest : 0u);
}
#endif

// q_enu_ned: x_enu = y_ned (east), y_enu = x_ned (north), z_enu = −z_ned: a half turn about
// (1, 1, 0)/√2.
const Eigen::Quaterniond& QuatEnuNed() {
  static const Eigen::Quaterniond q(0.0, std::sqrt(0.5), std::sqrt(0.5), 0.0);
  return q;
}

struct SingleResult {
  std::size_t rows = 0;
  double t_first_s = 0.0, t_last_s = 0.0;
  double median_step_s = 0.0;   // of the whole recording
  bool gaps_consistent = true;  // false: the early estimate of the median misjudged a step
  GapStats gaps;
  FaultStats faults;
  ImuCsvReport report;
  Score score;
  std::size_t bytes = 0;
};

// One pass over the recording, a block of kBlockRows rows at a time: rows are parsed and checked,
// then calibrated, filtered, scored and formatted into the output, so no recording is ever held
// in memory.
// Gaps need the median step, known only at the end: rows are judged against the median of the
// first kBlockRows steps (the first rows wait for it) or `known_median_s` when given; if the final
// median would have judged any step differently, the result says so and the caller runs again
// with it. Every input error throws BadInput, which drops the unfinished output.
template <class Filter>
SingleResult TrackSingle(Filter& filter, const TrackCliState& st, const Reference* ref,
                         const tracker::AccelCalibration* cal, double known_median_s) {
  constexpr std::size_t kBlockRows = 4096;
  constexpr std::size_t kMaxRow = 6 * (kMaxField + 1);
  SingleResult res;
  AtomicWriter out(st.out_path);
  char* p = out.Need(64);
  p = WriteText(p, "t_s,qw,qx,qy,qz,flags\n");
  out.Commit(p);

  const bool enu = st.frame == "enu";
  const double max_gap_s = filter.params().max_gap_s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Quaterniond q_nan(nan, nan, nan, nan);
  const auto& state = filter.state();
  double gap_limit_s = known_median_s > 0.0 ? kGapFactor * known_median_s : 0.0;
  bool have_limit = known_median_s > 0.0;
  std::size_t row = 0;
  double prev_t = 0.0;

  tracker::SampleHealth health;
  auto track = [&](ImuSample s, std::size_t line) {
    unsigned flags = res.faults.Add(health.Check(s), line);
    if (row > 0 && s.t_s - prev_t > gap_limit_s) {
      flags |= kFlagGap;
      res.gaps.Add(s.t_s - prev_t, line);
    }
    prev_t = s.t_s;
    if (cal != nullptr) s.acc_mps2 = kGravity_mps2 * cal->Correct(s.acc_mps2 / kGravity_mps2);
    const std::uint64_t accepted0 = state.samples, acc0 = AccUpdates(state),
                        head0 = state.heading_updates;
    const bool was_initialised = state.initialised;
    const double t_prev = state.t_s;
    filter.Update(s);
    if (state.samples == accepted0) {
      flags |= kFlagNotFinite;
    } else {
      if (!was_initialised || s.t_s - t_prev > max_gap_s) {
        flags |= kFlagInitialised;
      } else {
        if (AccUpdates(state) == acc0) flags |= kFlagAccSkipped;
        if (state.heading_updates == head0) flags |= kFlagHeadingSkipped;
      }
      flags |= FilterFlags(state);
    }
    Eigen::Quaterniond q_enu = q_nan, q_out = q_nan;
    if (state.initialised) {
      const Eigen::Quaterniond q_ned = filter.q_world_sensor();
      q_enu = QuatEnuNed() * q_ned;
      q_out = enu ? q_enu : q_ned;
    } else {
      flags |= kFlagNotInitialised;
    }
    if (ref != nullptr && row < ref->csv.rows.size()) {
      const ReferenceRow& r = ref->csv.rows[row];
      if (!(std::abs(r.t_s - s.t_s) <= kReferenceTimeTol_s)) {
        throw BadInput(ref->path + ":" + std::to_string(ref->csv.lines[row]) + ": time " +
                       sim::FormatDouble(r.t_s) + " s differs from " + st.imu_path + ":" +
                       std::to_string(line) + "'s " + sim::FormatDouble(s.t_s) +
                       " s: the reference needs one row per IMU row, at the same times (±1 µs)");
      }
      if (r.movement && !std::isnan(ref->q[row].w())) {
        if (!state.initialised) {
          ++res.score.no_estimate;
        } else {
          const tracker::OrientationError e = tracker::ErrorBetween(q_enu, ref->q[row]);
          ++res.score.scored;
          res.score.sum_total += e.total_rad * e.total_rad;
          res.score.sum_heading += e.heading_rad * e.heading_rad;
          res.score.sum_inclination += e.inclination_rad * e.inclination_rad;
        }
      }
    }
    p = out.Need(kMaxRow);
    p = WriteShortest(p, s.t_s);
    p = WriteQuat(p, q_out);
    *p++ = ',';
    p = std::to_chars(p, p + 4, flags).ptr;
    *p++ = '\n';
    out.Commit(p);
    ++row;
  };

  ImuUnitsCheck units(st.imu_path, &res.report.short_names);
  std::vector<double> steps;  // every time step, for the median
  // rows are parsed a block at a time, then tracked: two tight loops run faster than one that
  // interleaves parser, filter and formatter (and the first block waits for the gap limit)
  std::vector<std::pair<ImuSample, std::size_t>> block;
  block.reserve(kBlockRows);
  const bool progress = !st.quiet;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next_progress = kProgressRows;
  double last_t = 0.0;
  const auto release_block = [&] {
    if (!have_limit) {
      gap_limit_s = kGapFactor * MedianOf(steps);
      have_limit = true;
    }
    for (const auto& [s, line] : block) track(s, line);
    block.clear();
    if (progress && row >= next_progress) {  // a line per million rows on long files
      std::fprintf(stderr, "armsim track: %s: %zu rows tracked in %.1f s\n", st.imu_path.c_str(),
                   row, Seconds(t0));
      next_progress += kProgressRows;
    }
  };
  try {
    ForEachImuSample(
        st.imu_path, TrackCsvOptions(), &res.report,
        [&](const ImuSample& s, std::size_t line) {
          units.Add(s, line);
          if (res.rows++ == 0)
            res.t_first_s = s.t_s;
          else
            steps.push_back(s.t_s - last_t);
          last_t = s.t_s;
          block.emplace_back(s, line);
          if (block.size() == kBlockRows) release_block();
        },
        [&](std::size_t rows) {  // address space only: untouched pages cost nothing
          steps.reserve(rows);
          AdviseHugePages(steps.data(), rows * sizeof(double));
          units.Reserve(rows);
        });
  } catch (const BadInput&) {
    throw;
  } catch (const OutputFailed&) {
    throw;
  } catch (const std::runtime_error& e) {  // the reader's "FILE:LINE: column 'x': what"
    throw BadInput(e.what());
  }
  release_block();
  res.t_last_s = last_t;
  try {
    units.Finish();
  } catch (const ImuUnitsError& e) {
    throw BadInput(e.what());
  }
  CheckSomeFinite(st.imu_path, res.report, res.rows);
  if (ref != nullptr && ref->csv.rows.size() != res.rows)
    ReferenceLengthMismatch(*ref, st.imu_path, res.rows);

  // the median of every step: does it judge the same steps as gaps? (a question of counts, so
  // the order nth_element leaves does not matter)
  res.median_step_s = MedianInPlace(steps);
  const double limit = kGapFactor * res.median_step_s;
  const double lo = std::min(limit, gap_limit_s), hi = std::max(limit, gap_limit_s);
  res.gaps_consistent =
      std::none_of(steps.begin(), steps.end(), [&](double dt) { return dt > lo && !(dt > hi); });
  if (!res.gaps_consistent) return res;  // the output is dropped; run again with the median
  out.Finish();
  res.bytes = out.bytes();
  return res;
}

template <class Filter>
SingleResult TrackSingleExact(const Filter& prototype, const TrackCliState& st,
                              const Reference* ref, const tracker::AccelCalibration* cal) {
  Filter filter = prototype;
  SingleResult res = TrackSingle(filter, st, ref, cal, 0.0);
  if (res.gaps_consistent) return res;
  Filter again = prototype;  // rare: the first rows' rate was not the recording's
  return TrackSingle(again, st, ref, cal, res.median_step_s);
}

std::string DefaultScorePath(const std::string& out_path) {
  const fs::path p(out_path);
  return (p.parent_path() / (p.stem().string() + ".score.json")).string();
}

void WriteOutput(const std::string& path, const std::string& content) {
  try {
    sim::WriteFileAtomic(path, content);
  } catch (const std::runtime_error& e) {
    throw OutputFailed(e.what());
  }
}

int RunSingle(const TrackCliState& st) {
  const std::string filter_name = st.filter.empty() ? DefaultTrackFilter() : st.filter;
#if !ARMSIM_HAVE_QUAT_FILTER
  if (filter_name == "quat") {
    throw BadInput(
        "--filter quat: this build has no QuatFilter (tracker/src/quat_filter.cc is not in "
        "armsim_tracker yet); use --filter euler or euler_paper");
  }
#endif
  std::optional<Reference> ref;
  if (!st.reference_path.empty()) ref = LoadReference(st.reference_path);
  const std::optional<tracker::AccelCalibration> cal = LoadCalibration(st.calibration_path);
  const Reference* ref_ptr = ref ? &*ref : nullptr;
  const tracker::AccelCalibration* cal_ptr = cal ? &*cal : nullptr;

  const auto t0 = std::chrono::steady_clock::now();
  SingleResult res;
  if (filter_name == "euler" || filter_name == "euler_paper") {
    tracker::EulerKfParams params;
    if (filter_name == "euler_paper") {
      params.heading = tracker::HeadingMode::kPaper;
      params.integration = tracker::GyroIntegration::kFirstOrder;
    }
    res = TrackSingleExact(tracker::EulerKf(params), st, ref_ptr, cal_ptr);
  } else {
#if ARMSIM_HAVE_QUAT_FILTER
    res = TrackSingleExact(tracker::QuatFilter(tracker::QuatFilterParams{}), st, ref_ptr, cal_ptr);
#endif
  }
  WarnNonFinite(st.imu_path, res.report);
  WarnGaps(st.imu_path, res.gaps, res.median_step_s);
  WarnFaults(st.imu_path, res.faults);
  if (!st.quiet && res.rows >= kProgressRows) {
    const double s = Seconds(t0);
    std::fprintf(stderr, "armsim track: %zu rows read, tracked and written in %.2f s (%.2f M/s)\n",
                 res.rows, s, static_cast<double>(res.rows) / s / 1e6);
  }
  const bool enu = st.frame == "enu";
  std::printf("%s: %zu samples, %.1f s at %.1f Hz, filter %s: wrote %s (sensor -> %s)\n",
              st.imu_path.c_str(), res.rows, res.t_last_s - res.t_first_s,
              res.median_step_s > 0.0 ? 1.0 / res.median_step_s : 0.0, filter_name.c_str(),
              st.out_path.c_str(), enu ? "ENU" : "NED");
  if (!ref) return kOk;

  const Score& score = res.score;
  nlohmann::json j;
  j["imu"] = st.imu_path;
  j["reference"] = st.reference_path;
  j["filter"] = filter_name;
  j["calibration"] =
      st.calibration_path.empty() ? nlohmann::json() : nlohmann::json(st.calibration_path);
  j["metric"] =
      "BROAD (Laidig et al. 2021): q_err = q_est * q_ref^-1 in ENU; total = 2 acos|w|, heading = "
      "2 atan(|z|/|w|), inclination = 2 acos sqrt(w^2 + z^2); RMSE over rows with movement = 1 "
      "and a reference";
  j["samples"] = res.rows;
  j["movement_samples"] = ref->movement;
  j["reference_missing"] = ref->movement - ref->scorable;
  j["no_estimate"] = score.no_estimate;
  j["scored_samples"] = score.scored;
  j["rmse_deg"] = {{"total", score.Rmse(score.sum_total)},
                   {"heading", score.Rmse(score.sum_heading)},
                   {"inclination", score.Rmse(score.sum_inclination)}};
  const std::string json_path =
      st.score_json_path.empty() ? DefaultScorePath(st.out_path) : st.score_json_path;
  WriteOutput(json_path, j.dump(2) + "\n");
  std::printf(
      "score against %s (BROAD metric, %zu of %zu movement rows): RMSE total %.3f°, heading "
      "%.3f°, inclination %.3f°\n",
      st.reference_path.c_str(), score.scored, ref->movement, score.Rmse(score.sum_total),
      score.Rmse(score.sum_heading), score.Rmse(score.sum_inclination));
  std::printf("wrote %s\n", json_path.c_str());
  return kOk;
}

// ---- the arm run --------------------------------------------------------------------------------

int RunArm(const TrackCliState& st) {
  for (const auto& [name, v] : {std::pair<const char*, double>{"--upper-length", st.upper_length_m},
                                {"--fore-length", st.fore_length_m}}) {
    if (!(std::isfinite(v) && v > 0.0 && v <= 2.0))
      throw BadInput(std::string(name) + " " + Num(v) + ": must be in (0, 2] m");
  }
  const Recording upper = LoadRecording(st.upper_path, st.calibration_upper_path);
  const Recording fore = LoadRecording(st.fore_path, st.calibration_fore_path);

  // the scenario's named tracker, without a posture alignment: a user's recording need not
  // start with the calibration posture
  sim::TrackerConfig config;
  if (!sim::ApplyVariant(st.variant, config))
    throw BadInput("--variant " + st.variant + ": unknown");
  tracker::ArmTrackerParams params = config.params;
  params.geometry.upper_length_m = st.upper_length_m;
  params.geometry.fore_length_m = st.fore_length_m;
  std::vector<tracker::ArmEstimate> est;
  try {
    est = tracker::TrackArm(upper.samples, fore.samples, params);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("tracking the arm: ") + e.what());
  }

  std::error_code ec;
  fs::create_directories(st.out_path, ec);
  if (ec) throw OutputFailed(st.out_path + ": cannot create output folder: " + ec.message());
  const std::string path = (fs::path(st.out_path) / "arm.csv").string();
  AtomicWriter out(path);
  char* p = out.Need(512);
  p = WriteText(p,
                "t_s,elbow_x_m,elbow_y_m,elbow_z_m,wrist_x_m,wrist_y_m,wrist_z_m,flexion_deg,"
                "carrying_deg,pronation_deg,q_world_upper_w,q_world_upper_x,q_world_upper_y,"
                "q_world_upper_z,q_world_fore_w,q_world_fore_x,q_world_fore_y,q_world_fore_z\n");
  out.Commit(p);
  constexpr std::size_t kMaxRow = 18 * (kMaxField + 1);
  for (const auto& e : est) {
    p = out.Need(kMaxRow);
    p = WriteShortest(p, e.t_s);
    for (const Eigen::Vector3d* v : {&e.pose.elbow_m, &e.pose.wrist_m})
      for (int k = 0; k < 3; ++k) *p++ = ',', p = WriteFixed(p, (*v)[k], 6);
    for (double a : {e.angles.flexion_rad, e.angles.carrying_rad, e.angles.pronation_rad})
      *p++ = ',', p = WriteFixed(p, a * tracker::kDegPerRad, 4);
    p = WriteQuat(p, e.q_world_upper);
    p = WriteQuat(p, e.q_world_fore);
    *p++ = '\n';
    out.Commit(p);
  }
  out.Finish();
  std::printf(
      "arm: %zu upper samples (%s), %zu forearm samples (%s), segments %.3f m + %.3f m, tracker "
      "%s: wrote %s (positions NED, m, relative to the shoulder)\n",
      upper.samples.size(), st.upper_path.c_str(), fore.samples.size(), st.fore_path.c_str(),
      st.upper_length_m, st.fore_length_m, st.variant.c_str(), path.c_str());
  return kOk;
}

bool Given(const CLI::Option* o) { return o != nullptr && o->count() > 0; }

}  // namespace

const char* DefaultTrackFilter() {
#if ARMSIM_HAVE_QUAT_FILTER
  return "quat";
#else
  return "euler";
#endif
}

void AddTrackCommand(CLI::App& app, TrackCliState& st) {
  CLI::App* c = app.add_subcommand(
      "track",
      "Run the tracker on real recordings: one IMU's orientation (--imu), optionally scored "
      "against a reference with BROAD's metric, or a two-IMU arm (--upper, --fore)");
  st.command = c;
  c->footer(
      "Input CSV columns by header name: t_s|t (s), gyr_x_radps..|gx,gy,gz (rad/s), "
      "acc_x_mps2..|ax,ay,az (m/s^2), mag_x_uT..|mx,my,mz (uT). NaN/Inf rows are skipped and "
      "flagged; gaps (step > 5 x median) flagged; a gyro in deg/s or an accelerometer in g is "
      "refused. Output flags (bits): 1 input not finite (row "
      "holds the last estimate), 2 gap before this row, 4 not initialised (q = nan), 8 "
      "(re)initialised, 16 accelerometer update skipped, 32 heading update skipped, 64 magnetic "
      "disturbance, 128 at rest, 256 saturated, 512 frozen, 1024 all zero. Exit: 0 ok, 2 bad "
      "input, 3 output not written. See "
      "docs/track.md.\n");
  const std::string one = "One IMU";
  const std::string arm = "Arm (two IMUs)";
  st.opt_imu = c->add_option("--imu", st.imu_path, "IMU CSV of one sensor")->group(one);
  st.opt_frame = c->add_option("--frame", st.frame,
                               "World frame of the output orientation: enu (default) | ned")
                     ->check(CLI::IsMember({"enu", "ned"}))
                     ->group(one);
  st.opt_filter = c->add_option("--filter", st.filter,
                                std::string("quat | euler | euler_paper (default: ") +
                                    DefaultTrackFilter() + ")")
                      ->check(CLI::IsMember({"quat", "euler", "euler_paper"}))
                      ->group(one);
  st.opt_calibration =
      c->add_option("--calibration", st.calibration_path,
                    "Accelerometer calibration JSON (armsim calibrate) applied before fusion")
          ->group(one);
  st.opt_reference =
      c->add_option("--reference", st.reference_path,
                    "Reference CSV t,qw,qx,qy,qz,movement (BROAD: sensor -> ENU), one row per "
                    "IMU row at the same times; scores the estimate")
          ->group(one);
  st.opt_score_json = c->add_option("--score-json", st.score_json_path,
                                    "Score JSON (default: <OUT stem>.score.json beside OUT)")
                          ->group(one);
  st.opt_upper = c->add_option("--upper", st.upper_path, "Upper-arm IMU CSV")->group(arm);
  st.opt_fore = c->add_option("--fore", st.fore_path, "Forearm IMU CSV")->group(arm);
  st.opt_upper_length =
      c->add_option("--upper-length", st.upper_length_m, "Shoulder to elbow, m (default 0.30)")
          ->group(arm);
  st.opt_fore_length =
      c->add_option("--fore-length", st.fore_length_m, "Elbow to wrist, m (default 0.30)")
          ->group(arm);
  st.opt_cal_upper = c->add_option("--calibration-upper", st.calibration_upper_path,
                                   "Accelerometer calibration JSON of the upper-arm IMU")
                         ->group(arm);
  st.opt_cal_fore = c->add_option("--calibration-fore", st.calibration_fore_path,
                                  "Accelerometer calibration JSON of the forearm IMU")
                        ->group(arm);
  st.opt_variant =
      c->add_option("--variant", st.variant,
                    "The arm's tracker, as a scenario's tracker.variant: armsim (default: "
                    "quaternion filter, project, smoothing) | tilt_compensated | paper "
                    "(docs/scenarios.md)")
          ->check(CLI::IsMember({"armsim", "tilt_compensated", "paper"}))
          ->group(arm);
  c->add_option("-o,--out", st.out_path,
                "Output: OUT.csv (t_s,qw,qx,qy,qz,flags) with --imu; a folder for arm.csv with "
                "--upper/--fore")
      ->required();
  c->add_flag("-q,--quiet", st.quiet, "No progress lines on stderr for long files");
}

int RunTrack(const TrackCliState& st) {
  try {
    const bool single = Given(st.opt_imu);
    const bool arm = Given(st.opt_upper) || Given(st.opt_fore);
    if (single && arm) {
      throw BadInput(
          "--imu (one IMU) and --upper/--fore (arm) cannot be combined: give one or the other");
    }
    if (!single && !arm)
      throw BadInput("give --imu FILE (one IMU) or --upper FILE --fore FILE (arm)");
    if (single) {
      for (const CLI::Option* o : {st.opt_upper_length, st.opt_fore_length, st.opt_cal_upper,
                                   st.opt_cal_fore, st.opt_variant}) {
        if (Given(o)) throw BadInput(o->get_name() + " is for the arm (--upper/--fore), not --imu");
      }
      if (Given(st.opt_score_json) && !Given(st.opt_reference))
        throw BadInput("--score-json needs --reference");
      return RunSingle(st);
    }
    if (!Given(st.opt_upper) || !Given(st.opt_fore))
      throw BadInput("the arm needs both --upper FILE and --fore FILE");
    for (const CLI::Option* o :
         {st.opt_frame, st.opt_filter, st.opt_reference, st.opt_score_json}) {
      if (Given(o)) {
        throw BadInput(o->get_name() +
                       " is for --imu; the arm (--upper/--fore) runs tracker::TrackArm and writes "
                       "NED");
      }
    }
    if (Given(st.opt_calibration)) {
      throw BadInput(
          "--calibration is for --imu; give the arm's IMUs --calibration-upper and "
          "--calibration-fore");
    }
    return RunArm(st);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "armsim track: error: %s\n", e.what());
    return kBadInput;
  } catch (const OutputFailed& e) {
    std::fprintf(stderr, "armsim track: error: %s\n", e.what());
    return kOutputFailed;
  }
}

}  // namespace armsim::apps
