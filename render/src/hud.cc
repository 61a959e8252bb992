#include "render/hud.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/figure.h"

namespace armsim::render {
namespace {

double Interp(const std::vector<double>& y, const SamplePoint& p) {
  if (y.size() < 2) return y.empty() ? 0.0 : y.front();
  return (1.0 - p.weight) * y[p.index] + p.weight * y[p.index + 1];
}

constexpr int kMinRowsForChart = 360;

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

Hud::Hud(const RunData& run, const SceneStyle& style, bool has_target)
    : run_(run), style_(style), has_target_(has_target), chart_(MakeFigure()) {
  double ymax = 0.0;
  for (const EstimateTrack& est : run.estimates) {
    std::vector<double> w(run.size()), e(run.size());
    for (std::size_t i = 0; i < run.size(); ++i) {
      w[i] = 100.0 * (est.state[i].wrist_m - run.truth[i].wrist_m).norm();
      e[i] = 100.0 * (est.state[i].elbow_m - run.truth[i].elbow_m).norm();
      if (std::isfinite(w[i])) ymax = std::max(ymax, w[i]);
    }
    wrist_cm_.push_back(std::move(w));
    elbow_cm_.push_back(std::move(e));
  }

  mjvFigure& f = *chart_;
  f.flg_legend = 0;  // the legend chips (bottom left) name the colours
  f.flg_extend = 0;
  f.flg_selection = 1;
  f.flg_ticklabel[0] = 1;
  f.flg_ticklabel[1] = 1;
  f.linewidth = 2.0f;
  f.gridwidth = 1.0f;
  const float grid[3] = {0.45f, 0.45f, 0.50f};
  for (int i = 0; i < 3; ++i) f.gridrgb[i] = grid[i];
  const float fig_rgba[4] = {0.05f, 0.06f, 0.08f, 0.70f};
  const float pane_rgba[4] = {0.10f, 0.11f, 0.14f, 0.70f};
  for (int i = 0; i < 4; ++i) f.figurergba[i] = fig_rgba[i], f.panergba[i] = pane_rgba[i];
  const NiceAxis x = NiceRange(run.t_s.front(), run.t_s.back(), 5);
  ApplyAxis(f, 0, x);
  // a fixed y range, so the axis does not jump as the line grows
  const NiceAxis y = NiceRange(0.0, ymax > 0.0 ? ymax * 1.05 : 1.0, 3);
  ApplyAxis(f, 1, y);
  // no x label: the title says it, and the plot area keeps its height at big font sizes
  CopyLabel(f.title, "wrist error (cm) over time (s)");
  CopyLabel(f.xformat, x.step < 1.0 ? "%.1f" : "%.0f");
  CopyLabel(f.yformat,
            y.step < 0.01 ? "%.3f" : (y.step < 0.1 ? "%.2f" : (y.step < 1 ? "%.1f" : "%.0f")));
  CopyLabel(f.minwidth, "00.00");
  for (std::size_t k = 0; k < run.estimates.size() && k < mjMAXLINE; ++k) {
    const Rgba& c = style.ghost_rgba[k % style.ghost_rgba.size()];
    chart_points_.push_back(SetFigureLine(f, static_cast<int>(k), run.t_s, wrist_cm_[k],
                                          run.estimates[k].label, {c[0], c[1], c[2]}));
  }
}

Hud::~Hud() = default;

double Hud::WristErrorCm(std::size_t k, double t_s) const {
  return Interp(wrist_cm_.at(k), LocateTime(run_.t_s, t_s));
}

double Hud::ElbowErrorCm(std::size_t k, double t_s) const {
  return Interp(elbow_cm_.at(k), LocateTime(run_.t_s, t_s));
}

void Hud::DrawLegend(const mjrRect& vp, const mjrContext& con) {
  const int pad = std::max(3, con.charHeight / 3);
  const int h = con.charHeight + 2 * pad;
  struct Chip {
    std::string text;
    Rgba bg;
  };
  std::vector<Chip> chips;
  chips.push_back({"truth", {0.87f, 0.70f, 0.58f, 0.95f}});
  for (std::size_t k = 0; k < run_.estimates.size(); ++k) {
    Rgba c = style_.ghost_rgba[k % style_.ghost_rgba.size()];
    c[3] = 0.95f;
    chips.push_back({run_.estimates[k].label, c});
  }
  if (has_target_) chips.push_back({"target", {0.95f, 0.95f, 0.95f, 0.95f}});
  int y = vp.bottom + pad;
  for (auto it = chips.rbegin(); it != chips.rend(); ++it) {
    const int w = TextWidthPx(con, mjFONT_NORMAL, it->text) + 4 * pad;
    const mjrRect r{vp.left + pad, y, w, h};
    mjr_label(r, mjFONT_NORMAL, it->text.c_str(), it->bg[0], it->bg[1], it->bg[2], it->bg[3], 0.05f,
              0.05f, 0.08f, &con);
    y += h + pad;
  }
}

void Hud::Draw(const mjrRect& vp, double t_s, const mjrContext& con) {
  // top left: what and when, and the errors now (built with append: GCC 12 warns falsely on
  // "literal" + std::string)
  std::string left = "scenario\ntime";
  std::string right = run_.scenario_name;
  right.append("\n")
      .append(Format("%.2f", t_s - run_.t_s.front()))
      .append(" / ")
      .append(Format("%.2f s", run_.duration_s()));
  for (std::size_t k = 0; k < run_.estimates.size(); ++k) {
    std::string who;
    if (run_.estimates.size() > 1) who.append(" (").append(run_.estimates[k].label).append(")");
    left.append("\nwrist error").append(who).append("\nelbow error").append(who);
    right.append("\n")
        .append(Format("%.2f cm", WristErrorCm(k, t_s)))
        .append("\n")
        .append(Format("%.2f cm", ElbowErrorCm(k, t_s)));
  }
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, left.c_str(), right.c_str(), &con);
  if (vp.height < kMinRowsForChart) return;
  DrawLegend(vp, con);

  // bottom right: the wrist error so far
  mjvFigure& f = *chart_;
  for (std::size_t k = 0; k < chart_points_.size(); ++k) {
    const float* d = f.linedata[k];
    int n = 0;
    while (n < chart_points_[k] && d[2 * n] <= t_s + 1e-6) ++n;
    f.linepnt[k] = n;
  }
  f.selection = static_cast<float>(t_s);
  const int w = std::max(120, static_cast<int>(0.36 * vp.width));
  const int h = std::max(80, static_cast<int>(0.28 * vp.height));
  const mjrRect r{vp.left + vp.width - w, vp.bottom, w, h};
  mjr_figure(r, &f, &con);
}

}  // namespace armsim::render
