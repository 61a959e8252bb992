#include "allan_cmd.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

#include "imu_csv.h"
#include "render/log_plot.h"
#include "sim/atomic_file.h"

namespace armsim::apps {

namespace {

namespace fs = std::filesystem;

constexpr int kOk = 0, kBadInput = 2, kOutputFailed = 3;
constexpr std::size_t kMinSamples = 10;     // fewer: not a single τ with 10 clusters
constexpr double kIrregularStepTol = 0.10;  // relative deviation of a time step from the median
constexpr double kRateMismatchTol = 0.01;   // --rate vs the CSV's median rate
constexpr double kDegPerRad = 57.29577951308232;
constexpr double kStandardGravity_mps2 = 9.80665;

std::string Num(double v, const char* fmt = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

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

// allan.png: log–log σ(τ) per axis, gyro and accelerometer panels, with each axis's fitted
// white-noise line N/√τ and random-walk line K·√(τ/3) in a lighter shade, and the bias-instability
// floor 0.664·B drawn as a short bar around τ_B.
std::vector<std::string> WriteAllanPlot(const AllanResult& result, const std::string& out_dir) {
  const std::array<render::Rgb, 3> kAxis = {
      {{0.85f, 0.20f, 0.15f}, {0.15f, 0.62f, 0.20f}, {0.15f, 0.35f, 0.85f}}};
  std::vector<render::LogPanel> panels(2);
  panels[0].title = "gyroscope Allan deviation";
  panels[0].y_label = "sigma [rad/s]";
  panels[1].title = "accelerometer Allan deviation";
  panels[1].y_label = "sigma [m/s2]";
  for (auto& p : panels) p.x_label = "tau [s]";
  for (std::size_t i = 0; i < result.axes.size() && i < 6; ++i) {
    const AllanAxis& ax = result.axes[i];
    render::LogPanel& panel = panels[i < 3 ? 0 : 1];
    const render::Rgb rgb = kAxis[i % 3];
    const render::Rgb light{0.55f + 0.45f * rgb[0], 0.55f + 0.45f * rgb[1], 0.55f + 0.45f * rgb[2]};
    panel.series.push_back({ax.curve.tau_s, ax.curve.adev, ax.name, rgb});
    const sim::AllanFit& f = ax.fit;
    if (f.white_density > 0.0) {
      std::vector<double> y;
      for (double t : ax.curve.tau_s) y.push_back(f.white_density / std::sqrt(t));
      panel.series.push_back({ax.curve.tau_s, y, ax.name + " N/sqrt(tau)", light});
    }
    if (f.random_walk > 0.0) {
      std::vector<double> y;
      for (double t : ax.curve.tau_s) y.push_back(f.random_walk * std::sqrt(t / 3.0));
      panel.series.push_back({ax.curve.tau_s, y, ax.name + " K*sqrt(tau/3)", light});
    }
    if (f.bias_instability > 0.0 && f.bias_instability_tau_s > 0.0) {
      const double tb = f.bias_instability_tau_s, yb = 0.664 * f.bias_instability;
      panel.series.push_back({{tb / 2.0, tb * 2.0}, {yb, yb}, ax.name + " 0.664 B", light});
    }
  }
  const std::string path = (fs::path(out_dir) / "allan.png").string();
  render::WriteLogLogPlot(path, panels);
  return {path};
}

void PrintSummary(const AllanResult& r, const std::string& out_dir,
                  const std::vector<std::string>& plots) {
  const auto& c0 = r.axes.front().curve;
  std::printf("%s: %zu samples at %s Hz (%s s); %zu tau from %s s to %s s\n", r.input_path.c_str(),
              r.n_samples, Num(r.rate_hz, "%.6g").c_str(), Num(r.duration_s, "%.1f").c_str(),
              c0.tau_s.size(), c0.tau_s.empty() ? "-" : Num(c0.tau_s.front()).c_str(),
              c0.tau_s.empty() ? "-" : Num(c0.tau_s.back()).c_str());
  std::printf("%-6s %-11s %-11s %-9s %-11s| %-13s %s\n", "axis", "N [u/rtHz]", "B [u]", "tau_B [s]",
              "K [u/rts]", "N", "B");
  for (const AllanAxis& a : r.axes) {
    const sim::AllanFit& f = a.fit;
    const bool gyr = a.unit == "radps";
    const std::string n = Num(f.white_density, "%.3e") + (f.white_density_is_bound ? "*" : "");
    const std::string b =
        Num(f.bias_instability, "%.3e") + (f.bias_instability_is_bound ? "*" : "");
    const std::string k = f.random_walk_points > 0 ? Num(f.random_walk, "%.3e") : "-";
    const std::string n_conv = gyr ? Num(f.white_density * kDegPerRad * 60.0) + " deg/rth"
                                   : Num(f.white_density * 60.0) + " m/s/rth";
    const std::string b_conv = gyr ? Num(f.bias_instability * kDegPerRad * 3600.0) + " deg/h"
                                   : Num(f.bias_instability / kStandardGravity_mps2 * 1e3) + " mg";
    std::printf("%-6s %-11s %-11s %-9s %-11s| %-13s %s\n", a.name.c_str(), n.c_str(), b.c_str(),
                Num(f.bias_instability_tau_s, "%.3g").c_str(), k.c_str(), n_conv.c_str(),
                b_conv.c_str());
  }
  std::printf("u = rad/s (gyr), m/s^2 (acc); * upper bound; - random walk not resolved\n");
  for (const std::string& note : r.notes) std::printf("note: %s\n", note.c_str());
  std::string files = "allan.csv, allan_fit.json";
  for (const std::string& p : plots) files += ", " + fs::path(p).filename().string();
  std::printf("results in %s/ (%s)\n", out_dir.c_str(), files.c_str());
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
  const std::vector<double> taus = sim::AllanTaus(samples.size(), rate_hz, points_per_decade);
  std::vector<double> x(samples.size());
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int axis = 0; axis < 3; ++axis) {
      for (std::size_t i = 0; i < samples.size(); ++i)
        x[i] = sensor == 0 ? samples[i].gyr_radps[axis] : samples[i].acc_mps2[axis];
      AllanAxis a;
      a.name = std::string(sensor == 0 ? "gyr_" : "acc_") + "xyz"[axis];
      a.unit = sensor == 0 ? "radps" : "mps2";
      a.curve = sim::OverlappingAllan(x, rate_hz, taus);
      a.fit = sim::FitAllan(a.curve);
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
    s += sim::FormatDouble(r.axes.front().curve.tau_s[i]);
    for (const AllanAxis& a : r.axes) {
      s += ',';
      s += sim::FormatDouble(a.curve.adev[i]);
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
    const sim::AllanFit& f = a.fit;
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
  return j.dump(2) + "\n";
}

void AddAllanCommand(CLI::App& app, AllanCliState& state) {
  CLI::App* cmd = app.add_subcommand(
      "allan",
      "Allan deviation of an IMU recording: per gyro and accelerometer axis, the overlapping "
      "Allan deviation and its IEEE 952 noise coefficients (white noise N, bias instability B, "
      "random walk K)");
  cmd->add_option("csv", state.csv_path,
                  "IMU CSV: t_s,gyr_x_radps,...,acc_z_mps2[,mag_*] or t,gx,...,az[,mx,my,mz] "
                  "(s, rad/s, m/s^2)")
      ->required();
  cmd->add_option("-o,--out", state.out_dir,
                  "Results folder (default: <csv folder>/<csv stem>_allan)");
  // checked in RunAllan (CLI::PositiveNumber's message prints DBL_MAX in full)
  cmd->add_option("--rate", state.rate_hz, "Sample rate, Hz > 0 (default: 1 / median time step)");
  cmd->add_option("--points-per-decade", state.points_per_decade, "tau points per decade")
      ->check(CLI::Range(1, 100));
  state.command = cmd;
}

int RunAllan(const AllanCliState& state) {
  AllanResult result;
  try {
    if (state.rate_hz && (!std::isfinite(*state.rate_hz) || *state.rate_hz <= 0.0)) {
      throw std::runtime_error("armsim allan: --rate must be a finite number > 0, got " +
                               Num(*state.rate_hz));
    }
    ImuCsvOptions csv_options;
    csv_options.require_mag = false;  // only the inertial axes are analysed
    ImuCsvReport report;
    const std::vector<tracker::ImuSample> samples =
        ReadImuCsv(state.csv_path, csv_options, &report);
    CheckImuUnits(state.csv_path, samples, report);  // a recording in g or deg/s is refused
    if (samples.size() < kMinSamples) {
      throw std::runtime_error(state.csv_path + ": only " + std::to_string(samples.size()) +
                               " samples; the Allan analysis needs at least " +
                               std::to_string(kMinSamples));
    }
    const double median_rate = MedianRateHz(samples);
    double rate = median_rate;
    if (state.rate_hz) rate = *state.rate_hz;
    result = AnalyseImuAllan(samples, rate, state.points_per_decade);
    result.input_path = state.csv_path;
    result.rate_from_option = state.rate_hz.has_value();
    if (state.rate_hz && std::abs(rate / median_rate - 1.0) > kRateMismatchTol) {
      result.notes.push_back("--rate " + Num(rate, "%.6g") +
                             " Hz differs from the CSV's median rate " + Num(median_rate, "%.6g") +
                             " Hz");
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
                             Num(dt_med) + " s by more than 10 % (largest " + Num(largest) +
                             " s): the Allan deviation assumes uniform sampling");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }

  std::string out_dir = state.out_dir;
  if (out_dir.empty()) {
    const fs::path csv(state.csv_path);
    out_dir = (csv.parent_path() / (csv.stem().string() + "_allan")).string();
  }
  std::vector<std::string> plots;
  try {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error(out_dir + ": cannot create folder: " + ec.message());
    sim::WriteFileAtomic((fs::path(out_dir) / "allan.csv").string(), AllanCsv(result));
    sim::WriteFileAtomic((fs::path(out_dir) / "allan_fit.json").string(), AllanFitJson(result));
    plots = WriteAllanPlot(result, out_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armsim allan: error: %s\n", e.what());
    return kOutputFailed;
  }
  PrintSummary(result, out_dir, plots);
  return kOk;
}

}  // namespace armsim::apps
