#include "render/figure.h"

#include <algorithm>
#include <cmath>

namespace armsim::render {

std::unique_ptr<mjvFigure> MakeFigure() {
  auto fig = std::make_unique<mjvFigure>();
  mjv_defaultFigure(fig.get());
  return fig;
}

int SetFigureLine(mjvFigure& fig, int line, const std::vector<double>& x,
                  const std::vector<double>& y, const std::string& name,
                  const std::array<float, 3>& rgb) {
  if (line < 0 || line >= mjMAXLINE) return 0;
  CopyLabel(fig.linename[line], name);
  for (int i = 0; i < 3; ++i) fig.linergb[line][i] = rgb[i];
  float* out = fig.linedata[line];
  int count = 0;
  const auto push = [&](double xv, double yv) {
    if (count >= mjMAXLINEPNT) return;
    out[2 * count] = static_cast<float>(xv);
    out[2 * count + 1] = static_cast<float>(yv);
    ++count;
  };
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= static_cast<std::size_t>(mjMAXLINEPNT)) {
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(x[i]) && std::isfinite(y[i])) push(x[i], y[i]);
  } else {
    // min and max of each bucket, in the order they occur
    const std::size_t buckets = mjMAXLINEPNT / 2;
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
      std::size_t imin = lo, imax = lo;
      bool any = false;
      for (std::size_t i = lo; i < hi; ++i) {
        if (!std::isfinite(y[i]) || !std::isfinite(x[i])) continue;
        if (!any || y[i] < y[imin]) imin = i;
        if (!any || y[i] > y[imax]) imax = i;
        any = true;
      }
      if (!any) continue;
      push(x[std::min(imin, imax)], y[std::min(imin, imax)]);
      if (imin != imax) push(x[std::max(imin, imax)], y[std::max(imin, imax)]);
    }
  }
  fig.linepnt[line] = count;
  return count;
}

NiceAxis NiceRange(double lo, double hi, int max_intervals) {
  NiceAxis a;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return a;
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12) hi = lo + (lo == 0.0 ? 1.0 : std::abs(lo) * 0.1);
  const double raw = (hi - lo) / std::max(1, max_intervals);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double c : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (c * p >= raw * (1.0 - 1e-9)) {
      step = c * p;
      break;
    }
  }
  a.step = step;
  a.lo = std::floor(lo / step + 1e-9) * step;
  a.hi = std::ceil(hi / step - 1e-9) * step;
  a.gridsize = static_cast<int>(std::lround((a.hi - a.lo) / step)) + 1;
  return a;
}

void ApplyAxis(mjvFigure& fig, int axis, const NiceAxis& a) {
  fig.range[axis][0] = static_cast<float>(a.lo);
  fig.range[axis][1] = static_cast<float>(a.hi);
  fig.gridsize[axis] = a.gridsize;
}

int TextWidthPx(const mjrContext& con, int font, const std::string& text) {
  int w = 0;
  for (unsigned char c : text) {
    if (c >= 127) continue;
    w += font == mjFONT_BIG ? con.charWidthBig[c] : con.charWidth[c];
  }
  return w;
}

}  // namespace armsim::render
