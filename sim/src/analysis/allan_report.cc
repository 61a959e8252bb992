#include "sim/analysis/allan_report.h"

#include <fcntl.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/imu_csv.h"
#include "sim/io/json.h"
#include "sim/io/one_line.h"
#include "sim/io/recording_checks.h"

namespace armsim::sim {
namespace {

constexpr std::size_t kMinSamples = 10;     // fewer: not a single τ with 10 clusters
constexpr double kIrregularStepTol = 0.10;  // relative deviation of a time step from the median
constexpr double kRateMismatchTol = 0.01;   // --rate vs the CSV's median rate

// Unit suffixes of the JSON keys, per signal unit (σ has the unit of the signal).
struct KeyUnits {
  const char* value;     // B
  const char* per_rthz;  // N
  const char* per_rts;   // K
};
KeyUnits UnitsOf(const std::string& unit) {
  if (unit == "radps") return {"radps", "radps_per_rthz", "radps_per_rts"};
  return {"mps2", "mps2_per_rthz", "mps2_per_rts"};
}

}  // namespace

AllanResult AnalyseImuAllan(const std::vector<tracker::ImuSample>& samples, double rate_hz,
                            int points_per_decade) {
  if (samples.size() < 3) throw std::invalid_argument("AnalyseImuAllan: fewer than 3 samples");
  AllanResult r;
  r.n_samples = samples.size();
  r.duration_s = samples.back().t_s - samples.front().t_s;
  r.rate_hz = rate_hz;
  r.points_per_decade = points_per_decade;
  const std::vector<double> taus = AllanTaus(samples.size(), rate_hz, points_per_decade);
  std::vector<double> x(samples.size());
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int axis = 0; axis < 3; ++axis) {
      for (std::size_t i = 0; i < samples.size(); ++i)
        x[i] = sensor == 0 ? samples[i].gyr_radps[axis] : samples[i].acc_mps2[axis];
      AllanAxis a;
      a.name = std::string(sensor == 0 ? "gyr_" : "acc_") + "xyz"[axis];
      a.unit = sensor == 0 ? "radps" : "mps2";
      a.curve = OverlappingAllan(x, rate_hz, taus);
      a.fit = FitAllan(a.curve);
      r.axes.push_back(std::move(a));
    }
  }
  return r;
}

std::string AllanCsv(const AllanResult& r) {
  std::string s = "tau_s";
  for (const AllanAxis& a : r.axes) {
    s += ',';  // appended piecewise: g++ 12 warns (-Wrestrict) on a chain of operator+
    s += a.name;
    s += '_';
    s += a.unit;
  }
  s += "\n";
  const std::size_t rows = r.axes.empty() ? 0 : r.axes.front().curve.tau_s.size();
  for (std::size_t i = 0; i < rows; ++i) {
    s += FormatDouble(r.axes.front().curve.tau_s[i]);
    for (const AllanAxis& a : r.axes) {
      s += ',';
      s += FormatDouble(a.curve.adev[i]);
    }
    s += "\n";
  }
  return s;
}

std::string AllanFitJson(const AllanResult& r) {
  using Json = nlohmann::ordered_json;
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j;
  j["input"] = r.input_path;
  j["n_samples"] = r.n_samples;
  j["duration_s"] = num(r.duration_s);
  j["rate_hz"] = num(r.rate_hz);
  j["rate_source"] = r.rate_from_option ? "--rate" : "median time step";
  j["points_per_decade"] = r.points_per_decade;
  j["conventions"] = {
      {"standard", "IEEE Std 952-1997 Annex C, overlapping Allan deviation"},
      {"white_density",
       "N: sigma(tau) = N/sqrt(tau), read at tau = 1 s; discrete sigma = N*sqrt(rate)"},
      {"bias_instability",
       "B: min sigma(tau) / 0.664 (sqrt(2 ln2/pi)), at tau = bias_instability_tau_s"},
      {"random_walk", "K: sigma(tau) = K*sqrt(tau/3), read at tau = 3 s; 0 when not resolved"},
      {"is_bound", "true: no clear region, the value is an upper bound"}};
  Json axes = Json::object();
  for (const AllanAxis& a : r.axes) {
    const KeyUnits u = UnitsOf(a.unit);
    const AllanFit& f = a.fit;
    Json ax;
    ax[std::string("white_density_") + u.per_rthz] = num(f.white_density);
    ax["white_density_is_bound"] = f.white_density_is_bound;
    ax[std::string("bias_instability_") + u.value] = num(f.bias_instability);
    ax["bias_instability_tau_s"] = num(f.bias_instability_tau_s);
    ax["bias_instability_is_bound"] = f.bias_instability_is_bound;
    ax[std::string("random_walk_") + u.per_rts] = num(f.random_walk);
    ax["white_points"] = f.white_points;
    ax["random_walk_points"] = f.random_walk_points;
    ax["message"] = f.message;
    axes[a.name] = ax;
  }
  j["axes"] = axes;
  j["notes"] = r.notes;
  return DumpJson(j) + "\n";
}

namespace {

// One column of doubles spooled to an anonymous temporary file (O_TMPFILE in the temporary
// folder: it has no name, so nothing is left behind, whatever ends the process), read back whole.
class SpoolColumn {
 public:
  SpoolColumn() {
    const std::string dir = std::filesystem::temp_directory_path().string();
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_EXCL | O_CLOEXEC, 0600);
    if (fd_ < 0) {  // a file system without O_TMPFILE: a named one, unlinked at once
      std::string name = dir + "/armsim-allan-XXXXXX";
      fd_ = ::mkostemp(name.data(), O_CLOEXEC);
      if (fd_ >= 0) ::unlink(name.c_str());
    }
    if (fd_ < 0)
      throw std::runtime_error("cannot create a temporary file in " + dir + ": " +
                               std::strerror(errno));
    buf_.reserve(kBlock);
  }
  ~SpoolColumn() { ::close(fd_); }
  SpoolColumn(const SpoolColumn&) = delete;
  SpoolColumn& operator=(const SpoolColumn&) = delete;
  void Add(double v) {
    buf_.push_back(v);
    if (buf_.size() == kBlock) Flush();
  }
  // the whole column, into `out` (resized)
  void ReadAll(std::vector<double>& out) {
    Flush();
    out.resize(count_);
    auto* p = reinterpret_cast<char*>(out.data());
    std::size_t left = count_ * sizeof(double), off = 0;
    while (left > 0) {
      const ssize_t n = ::pread(fd_, p + off, left, static_cast<off_t>(off));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw std::runtime_error(std::string("temporary file: read failed: ") +
                                 (n < 0 ? std::strerror(errno) : "short file"));
      off += static_cast<std::size_t>(n), left -= static_cast<std::size_t>(n);
    }
  }

 private:
  static constexpr std::size_t kBlock = 8192;
  void Flush() {
    const auto* p = reinterpret_cast<const char*>(buf_.data());
    std::size_t left = buf_.size() * sizeof(double);
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw std::runtime_error(std::string("temporary file: write failed: ") +
                                 std::strerror(errno));
      p += n, left -= static_cast<std::size_t>(n);
    }
    count_ += buf_.size();
    buf_.clear();
  }
  int fd_ = -1;
  std::vector<double> buf_;
  std::size_t count_ = 0;
};

constexpr std::size_t kProgressRows = std::size_t{1} << 21;

// Is the sensor still? The accelerometer's direction, averaged over each second, against its
// direction over the whole record: a tilt of 2° moves gravity by 34 mg on an axis, about a
// hundred times a MEMS accelerometer's noise averaged over a second (ADXL345: ~0.3 mg), and far
// more than a bias drifts, so a larger swing is the sensor moving — and the Allan deviation then
// measures the motion, not the noise.
constexpr double kStillBlock_s = 1.0;
constexpr double kStillAngleDeg = 2.0;

class StillnessCheck {
 public:
  void Add(double t_s, const Eigen::Vector3d& acc) {
    if (!acc.allFinite()) return;
    if (count_ == 0) t0_ = t_s;
    const auto block = static_cast<long long>(std::floor((t_s - t0_) / kStillBlock_s));
    if (block != block_ && n_ > 0) EndBlock();
    block_ = block;
    sum_ += acc, total_ += acc;
    ++n_, ++count_;
  }
  // the largest angle, degrees, of a second's mean direction from the whole record's, and when
  double LargestSwingDeg(double& at_s) {
    if (n_ > 0) EndBlock();
    const Eigen::Vector3d mean = total_.normalized();
    double largest = 0.0;
    for (const auto& [t, dir] : blocks_) {
      const double deg =
          std::atan2(dir.cross(mean).norm(), dir.dot(mean)) * 180.0 / std::numbers::pi;
      if (deg > largest) largest = deg, at_s = t;
    }
    return largest;
  }

 private:
  void EndBlock() {
    if (sum_.norm() > 0.0) blocks_.emplace_back(t0_ + block_ * kStillBlock_s, sum_.normalized());
    sum_.setZero();
    n_ = 0;
  }
  double t0_ = 0.0;
  long long block_ = 0;
  std::size_t n_ = 0, count_ = 0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero(), total_ = Eigen::Vector3d::Zero();
  std::vector<std::pair<double, Eigen::Vector3d>> blocks_;  // 32 bytes a second of record
};

}  // namespace

AllanResult AnalyseImuAllanFile(const std::string& csv_path, std::optional<double> rate_hz,
                                int points_per_decade, const AllanProgress& progress,
                                const RecordingFormat& format) {
  AllanResult result;
  try {
    ImuCsvOptions csv_options;
    csv_options.require_mag = false;  // only the inertial axes are analysed
    csv_options.format = format;
    ImuCsvReport report;
    ImuUnitsCheck units(csv_path, &report.short_names);  // a recording in g or deg/s is refused
    // the time steps and the six axes, spooled as the rows come
    SpoolColumn steps, step_lines, axis[6];  // step i ends at the row of line step_lines[i]
    std::size_t n = 0;
    double t_first = 0.0, t_last = 0.0;
    StillnessCheck still;
    ForEachImuSample(
        csv_path, csv_options, &report,
        [&](const tracker::ImuSample& s, std::size_t line) {
          units.Add(s, line);
          if (n == 0) {
            t_first = s.t_s;
          } else {
            steps.Add(s.t_s - t_last);
            step_lines.Add(static_cast<double>(line));
          }
          t_last = s.t_s;
          for (int k = 0; k < 3; ++k) axis[k].Add(s.gyr_radps[k]), axis[3 + k].Add(s.acc_mps2[k]);
          still.Add(s.t_s, s.acc_mps2);
          ++n;
          if (progress && n % kProgressRows == 0) progress(n, "");
        },
        [&](std::size_t rows) { units.Reserve(rows); });
    units.Finish();
    if (n < kMinSamples) {
      throw InputError(csv_path + ": only " + std::to_string(n) +
                       " samples; the Allan analysis needs at least " +
                       std::to_string(kMinSamples));
    }
    std::vector<double> x;  // one column in memory at a time: the steps, then each axis
    steps.ReadAll(x);
    const double dt_med = MedianInPlace(x);  // reorders x
    CheckPlausibleStep(csv_path, dt_med, format.time_unit_s);
    steps.ReadAll(x);
    const double median_rate = dt_med > 0.0 ? 1.0 / dt_med : 0.0;
    std::size_t irregular = 0, first_gap = 0;
    double largest = 0.0;
    GapStats gaps;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::abs(x[i] / dt_med - 1.0) > kIrregularStepTol) ++irregular;
      largest = std::max(largest, x[i]);
      if (x[i] > kGapFactor * dt_med) {
        if (gaps.count == 0) first_gap = i;
        gaps.Add(x[i], 0);
      }
    }
    if (gaps.count > 0) {  // the line the first gap ends at
      step_lines.ReadAll(x);
      gaps.first_line = static_cast<std::size_t>(x[first_gap]);
    }
    const double rate = rate_hz ? *rate_hz : median_rate;
    result.n_samples = n;
    result.duration_s = t_last - t_first;
    result.rate_hz = rate;
    result.points_per_decade = points_per_decade;
    result.input_path = csv_path;
    result.rate_from_option = rate_hz.has_value();
    if (rate_hz && std::abs(rate / median_rate - 1.0) > kRateMismatchTol) {
      result.notes.push_back("--rate " + FormatNumber(rate, "%.6g") +
                             " Hz differs from the CSV's median rate " +
                             FormatNumber(median_rate, "%.6g") + " Hz");
    }
    if (irregular > 0) {
      result.notes.push_back(std::to_string(irregular) + " time steps differ from the median " +
                             FormatNumber(dt_med) + " s by more than 10 % (largest " +
                             FormatNumber(largest) +
                             " s): the Allan deviation assumes uniform sampling");
    }
    if (gaps.count > 0)
      result.warnings.push_back(GapWarning(
          csv_path, gaps, dt_med,
          "the Allan deviation treats the samples as evenly spaced, so across a gap it is "
          "wrong; analyse the parts between gaps separately"));
    double swing_at_s = 0.0;
    if (const double swing = still.LargestSwingDeg(swing_at_s); swing > kStillAngleDeg)
      result.warnings.push_back(
          csv_path + ": not a still recording: the accelerometer's direction, averaged over a " +
          "second, turns up to " + FormatNumber(swing, "%.3g") +
          "° from its mean (at t = " + FormatFixed(swing_at_s) +
          " s; a still sensor stays within " + FormatNumber(kStillAngleDeg) +
          "°): the Allan deviation then measures the motion, not "
          "the sensor's noise");
    const std::vector<double> taus = AllanTaus(n, rate, points_per_decade);
    for (int k = 0; k < 6; ++k) {
      AllanAxis a;
      a.name = std::string(k < 3 ? "gyr_" : "acc_") + "xyz"[k % 3];
      a.unit = k < 3 ? "radps" : "mps2";
      if (progress) progress(n, a.name);
      axis[k].ReadAll(x);
      a.curve = OverlappingAllan(x, rate, taus);
      a.fit = FitAllan(a.curve);
      result.axes.push_back(std::move(a));
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // the reader's and the unit check's one line
    throw InputError(e.what());
  }
  return result;
}

}  // namespace armsim::sim
