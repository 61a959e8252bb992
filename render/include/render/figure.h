#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

/// Helpers around MuJoCo's 2-D figure renderer (mjvFigure / mjr_figure), shared by the video's
/// live chart and `armsim plot`.
namespace armsim::render {

/// mjvFigure is large (~800 kB of line data): keep it on the heap. Starts from mjv_defaultFigure.
std::unique_ptr<mjvFigure> MakeFigure();

/// Copies (x, y) into line `line` of `fig` (x increasing). Longer series than mjMAXLINEPNT are
/// reduced to each bucket's minimum and maximum, in time order, so peaks survive. Non-finite
/// values are skipped. Returns the number of points stored.
int SetFigureLine(mjvFigure& fig, int line, const std::vector<double>& x,
                  const std::vector<double>& y, const std::string& name,
                  const std::array<float, 3>& rgb);

/// Copies a C string into a fixed-size mjvFigure field, truncating.
template <std::size_t N>
void CopyLabel(char (&dst)[N], const std::string& src) {
  const std::size_t n = src.size() < N - 1 ? src.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
  dst[n] = '\0';
}

/// An axis range with round ends and round tick steps: [lo, hi] covers the data range, and
/// gridsize = (hi − lo) / step + 1 points with step ∈ {1, 2, 2.5, 5}·10^k.
struct NiceAxis {
  double lo = 0.0, hi = 1.0, step = 0.25;
  int gridsize = 5;
};
NiceAxis NiceRange(double lo, double hi, int max_intervals = 6);
/// Sets fig.range[axis] and fig.gridsize[axis] from a NiceAxis.
void ApplyAxis(mjvFigure& fig, int axis, const NiceAxis& a);

/// Pixel width of `text` in `font` of the context (for layout).
int TextWidthPx(const mjrContext& con, int font, const std::string& text);

}  // namespace armsim::render
