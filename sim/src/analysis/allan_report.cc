#include "sim/io/json.h"
#include "sim/analysis/allan_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/errors.h"
#include "sim/io/imu_csv.h"
#include "sim/io/one_line.h"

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

AllanResult AnalyseImuAllanFile(const std::string& csv_path, std::optional<double> rate_hz,
                                int points_per_decade) {
  AllanResult result;
  try {
    ImuCsvOptions csv_options;
    csv_options.require_mag = false;  // only the inertial axes are analysed
    ImuCsvReport report;
    const std::vector<tracker::ImuSample> samples = ReadImuCsv(csv_path, csv_options, &report);
    CheckImuUnits(csv_path, samples, report);  // a recording in g or deg/s is refused
    if (samples.size() < kMinSamples) {
      throw InputError(csv_path + ": only " + std::to_string(samples.size()) +
                       " samples; the Allan analysis needs at least " +
                       std::to_string(kMinSamples));
    }
    const double median_rate = MedianRateHz(samples);
    double rate = median_rate;
    if (rate_hz) rate = *rate_hz;
    result = AnalyseImuAllan(samples, rate, points_per_decade);
    result.input_path = csv_path;
    result.rate_from_option = rate_hz.has_value();
    if (rate_hz && std::abs(rate / median_rate - 1.0) > kRateMismatchTol) {
      result.notes.push_back("--rate " + FormatNumber(rate, "%.6g") +
                             " Hz differs from the CSV's median rate " +
                             FormatNumber(median_rate, "%.6g") + " Hz");
    }
    const double dt_med = 1.0 / median_rate;
    std::size_t irregular = 0;
    double largest = 0.0;
    for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
      const double dt = samples[i + 1].t_s - samples[i].t_s;
      if (std::abs(dt / dt_med - 1.0) > kIrregularStepTol) ++irregular;
      largest = std::max(largest, dt);
    }
    if (irregular > 0) {
      result.notes.push_back(std::to_string(irregular) + " time steps differ from the median " +
                             FormatNumber(dt_med) + " s by more than 10 % (largest " +
                             FormatNumber(largest) +
                             " s): the Allan deviation assumes uniform sampling");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // the reader's and the unit check's one line
    throw InputError(e.what());
  }
  return result;
}

}  // namespace armsim::sim
