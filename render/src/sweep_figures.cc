#include "render/sweep_figures.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>

#include "sim/io/file_names.h"

namespace armsim::render {
namespace {

namespace fs = std::filesystem;

bool ParseNumber(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end != s.c_str() && *end == '\0' && std::isfinite(out);
}

/// A value for a title: numbers to 3 significant digits (results.csv keeps the exact text).
std::string ShortValue(const std::string& s) {
  double v = 0.0;
  if (!ParseNumber(s, v)) return s;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

std::vector<std::string> PlotSweep(const sim::SweepSpec& spec, const sim::SweepTally& tally,
                                   const std::string& dir, SweepPlotter* plotter) {
  std::vector<std::string> written;
  std::vector<std::pair<std::string, SweepFigure>> figures;
  if (tally.plot.empty()) return written;
  const fs::path plots = fs::path(dir) / "plots";
  fs::create_directories(plots);
  std::map<std::pair<std::size_t, std::size_t>, const sim::PointStats*> at;
  for (const sim::PointStats& p : tally.plot) at[{p.point, p.variant}] = &p;
  const std::vector<std::string> variants = spec.VariantNames();
  const std::size_t n_points = spec.PointCount();
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    std::vector<double> x(spec.axes[a].values.size());
    bool numeric = true;
    for (std::size_t i = 0; i < x.size(); ++i) numeric &= ParseNumber(spec.axes[a].values[i], x[i]);
    // other values (preset names, motions): a categorical x axis, value i at x = i, its tick
    // labelled as the tables show it; a single value is no axis
    std::vector<std::string> categories;
    if (!numeric) {
      if (x.size() < 2) continue;
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] = static_cast<double>(i);
        std::string c = spec.axes[a].Shown(i);  // a tick label: long YAML cut (label the axis)
        if (c.size() > 24) c = c.substr(0, 21) + "...";
        categories.push_back(c);
      }
    }
    // panels: one per combination of the other axes' value indices (zip: one panel)
    std::map<std::vector<std::size_t>, std::vector<std::size_t>> panel_points;
    for (std::size_t p = 0; p < n_points; ++p) {
      std::vector<std::size_t> idx = spec.PointIndices(p), other;
      if (!spec.zip)
        for (std::size_t b = 0; b < idx.size(); ++b)
          if (b != a) other.push_back(idx[b]);
      panel_points[other].push_back(p);
    }
    std::vector<std::vector<std::size_t>> keys;
    for (const auto& [k, pts] : panel_points) keys.push_back(k);
    std::vector<std::vector<std::size_t>> shown;
    const std::size_t max_panels = 12;
    for (std::size_t i = 0; i < std::min(keys.size(), max_panels); ++i)
      shown.push_back(
          keys[keys.size() <= max_panels ? i : i * (keys.size() - 1) / (max_panels - 1)]);
    for (std::size_t m = 0; m < spec.plot_metrics.size(); ++m) {
      SweepFigure fig;
      fig.title = spec.name + ": " + spec.plot_metrics[m] + " against " + spec.axes[a].name;
      if (shown.size() < keys.size())
        fig.title +=
            " (" + std::to_string(shown.size()) + " of " + std::to_string(keys.size()) + " panels)";
      fig.x_label = spec.axes[a].name;
      fig.y_label = spec.plot_metrics[m] + (spec.band == "std"      ? " (mean, band +-1 std)"
                                            : spec.band == "minmax" ? " (median, band min-max)"
                                                                    : " (median, band p25-p75)");
      fig.log_x = spec.axes[a].log;
      fig.x_categories = categories;
      fig.log_y = spec.plot_log_y;
      for (const auto& key : shown) {
        SweepPanel panel;
        std::size_t o = 0;
        for (std::size_t b = 0; b < spec.axes.size() && !spec.zip; ++b) {
          if (b == a) continue;
          panel.title += (panel.title.empty() ? "" : ", ") + spec.axes[b].name + " = " +
                         ShortValue(spec.axes[b].Shown(key[o++]));
        }
        if (panel.title.empty()) panel.title = spec.zip ? "axes in step (zip)" : "all points";
        for (std::size_t v = 0; v < variants.size(); ++v) {
          SweepSeries s;
          s.name = variants[v];
          s.rgb = SweepColor(static_cast<int>(v));
          for (std::size_t p : panel_points[key]) {
            const auto it = at.find({p, v});
            if (it == at.end()) continue;
            const sim::RepeatStats& st = it->second->metrics[m];
            s.x.push_back(x[spec.PointIndices(p)[a]]);
            if (spec.band == "std") {
              s.center.push_back(st.mean), s.lo.push_back(st.mean - st.std),
                  s.hi.push_back(st.mean + st.std);
            } else if (spec.band == "minmax") {
              s.center.push_back(st.median), s.lo.push_back(st.min), s.hi.push_back(st.max);
            } else {
              s.center.push_back(st.median), s.lo.push_back(st.p25), s.hi.push_back(st.p75);
            }
          }
          panel.series.push_back(std::move(s));
        }
        fig.panels.push_back(std::move(panel));
      }
      const fs::path out = plots / (sim::FileSafe(spec.plot_metrics[m]) + "-vs-" +
                                    sim::FileSafe(spec.axes[a].name) + ".png");
      figures.emplace_back(out.string(), std::move(fig));
      written.push_back(out.string());
    }
  }
  if (plotter != nullptr) {
    plotter->Write(figures);
  } else {
    WriteSweepPlots(figures);
  }
  return written;
}

}  // namespace armsim::render
