#include "render/log_plot.h"

#include <cmath>
#include <limits>

namespace armsim::render {

void WriteLogLogPlot(const std::string& path, const std::vector<LogPanel>& panels, int width,
                     int height) {
  if (panels.empty()) throw RenderError("log plot: no panels");
  Canvas c(width, height);
  c.Clear();
  const int w = width / static_cast<int>(panels.size());
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const LogPanel& panel = panels[p];
    auto f = MakeFigure();
    LightTheme(*f);
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
    int line = 0;
    for (const LogSeries& s : panel.series) {
      if (line >= mjMAXLINE) break;
      std::vector<double> lx, ly;
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!(s.x[i] > 0.0) || !(s.y[i] > 0.0) || !std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
          continue;
        lx.push_back(std::log10(s.x[i]));
        ly.push_back(std::log10(s.y[i]));
        x_lo = std::min(x_lo, lx.back()), x_hi = std::max(x_hi, lx.back());
        y_lo = std::min(y_lo, ly.back()), y_hi = std::max(y_hi, ly.back());
      }
      SetFigureLine(*f, line++, lx, ly, s.name, s.rgb);
    }
    if (!(x_hi > x_lo)) x_lo -= 1, x_hi += 1;
    if (!(y_hi > y_lo)) y_lo -= 1, y_hi += 1;
    // whole decades on both axes
    const NiceAxis xa{std::floor(x_lo), std::ceil(x_hi), 1.0,
                      static_cast<int>(std::ceil(x_hi) - std::floor(x_lo)) + 1};
    const NiceAxis ya{std::floor(y_lo), std::ceil(y_hi), 1.0,
                      static_cast<int>(std::ceil(y_hi) - std::floor(y_lo)) + 1};
    ApplyAxis(*f, 0, xa);
    ApplyAxis(*f, 1, ya);
    CopyLabel(f->xformat, "%.0f");
    CopyLabel(f->yformat, "%.0f");
    CopyLabel(f->title, panel.title);
    CopyLabel(f->xlabel, panel.x_label + "  (log10)");
    CopyLabel(f->yformat, "%.0f");
    f->flg_legend = 1;
    // the y label has no field in mjvFigure: it goes into the title
    if (!panel.y_label.empty())
      CopyLabel(f->title, panel.title + "  -  " + panel.y_label + " (log10)");
    mjr_figure({static_cast<int>(p) * w, 0, w, height}, f.get(), &c.con());
  }
  c.Save(path);
}

}  // namespace armsim::render
