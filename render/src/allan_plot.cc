#include "render/allan_plot.h"

#include <array>
#include <cmath>
#include <filesystem>

#include "render/log_plot.h"

namespace armsim::render {
namespace fs = std::filesystem;

std::vector<std::string> WriteAllanPlot(const sim::AllanResult& result,
                                        const std::string& out_dir) {
  const std::array<Rgb, 3> kAxis = {
      {{0.85f, 0.20f, 0.15f}, {0.15f, 0.62f, 0.20f}, {0.15f, 0.35f, 0.85f}}};
  std::vector<LogPanel> panels(2);
  panels[0].title = "gyroscope Allan deviation";
  panels[0].y_label = "sigma [rad/s]";
  panels[1].title = "accelerometer Allan deviation";
  panels[1].y_label = "sigma [m/s2]";
  for (auto& p : panels) p.x_label = "tau [s]";
  for (std::size_t i = 0; i < result.axes.size() && i < 6; ++i) {
    const sim::AllanAxis& ax = result.axes[i];
    LogPanel& panel = panels[i < 3 ? 0 : 1];
    const Rgb rgb = kAxis[i % 3];
    const Rgb light{0.55f + 0.45f * rgb[0], 0.55f + 0.45f * rgb[1], 0.55f + 0.45f * rgb[2]};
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
  WriteLogLogPlot(path, panels);
  return {path};
}

}  // namespace armsim::render
