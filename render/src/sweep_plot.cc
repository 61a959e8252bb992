#include "render/sweep_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <string>
#include <vector>

#include "render/figure.h"
#include "render/renderer.h"

namespace armsim::render {
namespace {

constexpr int kMinSizePx = 200, kMaxSizePx = 4096;
constexpr int kMaxPanels = 12;
constexpr int kMaxColumns = 4;
// pages drawn and thrown away by SweepPlotter's warm-up
constexpr int kWarmUpPages = 5;
// each centre line is one mjvFigure line (the bands and markers are drawn outside it)
constexpr int kMaxSeries = mjMAXLINE;
// the band is the line colour at this opacity over the pane: light, and overlaps stay readable
constexpr float kBandAlpha = 0.28f;
// mjr_figure widens its data range by this fraction on each side before mapping it onto the plot
// area (MuJoCo's render_gl2.c, `offset`); bands and markers use the same mapping
constexpr double kFigureRangePad = 0.001;

constexpr std::array<float, 4> kPage{1.0f, 1.0f, 1.0f, 1.0f};
constexpr Rgb kNoteInk{0.45f, 0.45f, 0.48f};

// Okabe & Ito (2008), "Color Universal Design", without its yellow (too light on a white page for a
// line, and its band tint would vanish); the order puts the most distinct colours first.
constexpr std::array<Rgb, 7> kPalette{{
    {0.000f, 0.447f, 0.698f},  // blue
    {0.835f, 0.369f, 0.000f},  // vermillion
    {0.000f, 0.620f, 0.451f},  // bluish green
    {0.800f, 0.475f, 0.655f},  // reddish purple
    {0.902f, 0.624f, 0.000f},  // orange
    {0.337f, 0.706f, 0.914f},  // sky blue
    {0.000f, 0.000f, 0.000f},  // black
}};

// ---------------------------------------------------------------------------------------------
// validation

std::string SizeMessage(const char* field, int v) {
  return std::string("sweep plot: ") + field + " must be within " + std::to_string(kMinSizePx) +
         " … " + std::to_string(kMaxSizePx) + " px, not " + std::to_string(v);
}

void ValidateSize(int width, int height) {
  if (width < kMinSizePx || width > kMaxSizePx) throw OptionError(SizeMessage("width", width));
  if (height < kMinSizePx || height > kMaxSizePx) throw OptionError(SizeMessage("height", height));
}

void Validate(const SweepFigure& figure, int width, int height) {
  ValidateSize(width, height);
  if (figure.panels.empty()) throw OptionError("sweep plot: panels is empty: nothing to plot");
  if (figure.panels.size() > static_cast<std::size_t>(kMaxPanels)) {
    throw OptionError("sweep plot: panels has " + std::to_string(figure.panels.size()) +
                      " entries, at most " + std::to_string(kMaxPanels));
  }
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const SweepPanel& panel = figure.panels[p];
    const std::string where = "panels[" + std::to_string(p) + "].series";
    if (panel.series.size() > static_cast<std::size_t>(kMaxSeries)) {
      throw OptionError("sweep plot: " + where + " has " + std::to_string(panel.series.size()) +
                        " entries, at most " + std::to_string(kMaxSeries));
    }
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const SweepSeries& s = panel.series[k];
      const auto check = [&](const std::vector<double>& v, const char* field) {
        if (v.size() == s.x.size()) return;
        throw OptionError("sweep plot: " + where + "[" + std::to_string(k) + "]." + field +
                          " has " + std::to_string(v.size()) + " values, x has " +
                          std::to_string(s.x.size()) + " (series \"" + s.name + "\")");
      };
      check(s.center, "center");
      check(s.lo, "lo");
      check(s.hi, "hi");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// axes

/// printf format for linear tick labels at this step: as many decimals as the step needs.
std::string FormatForStep(double step) {
  int decimals = 0;
  for (double scaled = step; decimals < 6; ++decimals, scaled *= 10.0) {
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * std::max(1.0, scaled)) break;
  }
  return "%." + std::to_string(decimals) + "f";
}

/// One axis as drawn, shared by all panels (small multiples compare by position): how values are
/// mapped into mjvFigure's float coordinates, and the range and ticks handed to mjr_figure.
struct AxisMap {
  bool log = false;
  int exponent = 0;  ///< linear: v · 10^-exponent is plotted, so mjr_figure's floats, its
                     ///< 1e-5 minimum range and short tick labels all stay usable
  NiceAxis nice;
  std::string format;

  bool Usable(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
  double Map(double v) const { return log ? std::log10(v) : v * std::pow(10.0, -exponent); }
  std::string Suffix() const {
    if (log) return " (log scale)";
    if (exponent != 0) return " (x 1e" + std::to_string(exponent) + ")";
    return "";
  }
};

/// lo, hi: the smallest and largest usable raw value (any == false: none).
AxisMap MakeAxis(bool log, bool any, double lo, double hi, int max_intervals) {
  AxisMap a;
  a.log = log;
  max_intervals = std::max(1, max_intervals);
  if (log) {
    // whole decades; labelled 1e-3 etc.: mjr_figure prints the exponent through the format
    double d_lo = 0.0, d_hi = 1.0;
    if (any) {
      // (the 1e-9 keeps an exact power of ten, whose log10 may be off by an ulp, on its tick)
      d_lo = std::floor(std::log10(lo) + 1e-9);
      d_hi = std::ceil(std::log10(hi) - 1e-9);
      if (d_hi <= d_lo) d_lo -= 1.0, d_hi += 1.0;  // one exact decade: centred
    }
    const double n = d_hi - d_lo;
    const double step = std::ceil(n / max_intervals);
    const int intervals = static_cast<int>(std::ceil(n / step));
    a.nice = {d_lo, d_lo + intervals * step, step, intervals + 1};
    a.format = "1e%.0f";
    return a;
  }
  if (!any) lo = 0.0, hi = 1.0;
  if (hi - lo <= 1e-9 * std::max(1.0, std::abs(lo))) {  // one value: centred, not on an edge
    const double d = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= d, hi += d;
  }
  const double m = std::max(std::abs(lo), std::abs(hi));
  if (m > 0.0 && (m < 1e-2 || m >= 1e5)) a.exponent = static_cast<int>(std::floor(std::log10(m)));
  a.nice = NiceRange(a.Map(lo), a.Map(hi), max_intervals);
  a.format = FormatForStep(a.nice.step);
  return a;
}

// ---------------------------------------------------------------------------------------------
// data

/// A series in plotted coordinates, sorted by x: the centre line and the band, each of the points
/// where its values are usable.
struct Prepared {
  std::vector<double> line_x, line_y;
  std::vector<double> band_x, band_lo, band_hi;  // band_lo ≤ band_hi
};

Prepared Prepare(const SweepSeries& s, const AxisMap& xa, const AxisMap& ya) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (xa.Usable(s.x[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
  Prepared p;
  for (std::size_t i : order) {
    const double x = xa.Map(s.x[i]);
    if (ya.Usable(s.center[i])) p.line_x.push_back(x), p.line_y.push_back(ya.Map(s.center[i]));
    if (ya.Usable(s.lo[i]) && ya.Usable(s.hi[i])) {
      const double a = ya.Map(s.lo[i]), b = ya.Map(s.hi[i]);
      p.band_x.push_back(x);
      p.band_lo.push_back(std::min(a, b));
      p.band_hi.push_back(std::max(a, b));
    }
  }
  return p;
}

/// The smallest and largest usable raw value seen.
struct Extent {
  bool any = false;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void Add(double v) { any = true, lo = std::min(lo, v), hi = std::max(hi, v); }
};

// ---------------------------------------------------------------------------------------------
// drawing

/// Where mjr_figure put the plot area and which data values its edges show.
struct PlotArea {
  bool ok = false;
  int left = 0, bottom = 0, width = 0, height = 0;
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;

  double Px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double Py(double y) const { return bottom + (y - y0) / (y1 - y0) * height; }
  double X(double px) const { return x0 + (px - left) / width * (x1 - x0); }
  int top() const { return bottom + height; }
  int right() const { return left + width; }
};

PlotArea AreaOf(const mjvFigure& f) {
  PlotArea a;
  a.left = f.xaxispixel[0];
  a.width = f.xaxispixel[1] - f.xaxispixel[0] + 1;
  a.bottom = f.yaxispixel[0];
  a.height = f.yaxispixel[1] - f.yaxispixel[0] + 1;
  const double dx = f.xaxisdata[1] - f.xaxisdata[0], dy = f.yaxisdata[1] - f.yaxisdata[0];
  a.x0 = f.xaxisdata[0] - dx * kFigureRangePad, a.x1 = f.xaxisdata[1] + dx * kFigureRangePad;
  a.y0 = f.yaxisdata[0] - dy * kFigureRangePad, a.y1 = f.yaxisdata[1] + dy * kFigureRangePad;
  a.ok = a.width > 2 && a.height > 2 && a.x1 > a.x0 && a.y1 > a.y0;
  return a;
}

/// A rectangle clipped to the plot area (mjr_rectangle itself draws wherever it is told).
void FillClipped(const PlotArea& a, int left, int bottom, int right, int top, const Rgb& rgb,
                 float alpha) {
  left = std::max(left, a.left), right = std::min(right, a.right());
  bottom = std::max(bottom, a.bottom), top = std::min(top, a.top());
  if (right > left && top > bottom)
    mjr_rectangle({left, bottom, right - left, top - bottom}, rgb[0], rgb[1], rgb[2], alpha);
}

/// `text`, shortened with "..." until it fits max_px.
std::string Fit(const mjrContext& con, int font, std::string text, int max_px) {
  if (TextWidthPx(con, font, text) <= max_px) return text;
  while (!text.empty() && TextWidthPx(con, font, text + "...") > max_px) text.pop_back();
  return text + "...";
}

/// Left-aligned text with its bottom-left corner at (left, bottom), on the page colour.
void Text(Canvas& c, int left, int bottom, int height, const std::string& text,
          const Rgb& ink = kInk) {
  if (text.empty()) return;
  const int w = TextWidthPx(c.con(), mjFONT_NORMAL, text) + 2;
  c.Label({left, bottom, w, height}, text, kPage, ink);
}

/// Sizes shared by the whole page, from the font.
struct Metrics {
  int ch = 0;         ///< normal font height
  int pad = 0;        ///< small gap
  int row_h = 0;      ///< a row of normal text
  int swatch_w = 0;   ///< legend swatch
  int entry_gap = 0;  ///< between legend entries
  int line_px = 0;    ///< line width
  int marker_px = 0;  ///< square marker side
  /// mjr_figure's own height around the plot area: x label, x tick labels and padding
  /// (render_gl2.c: PAD = charHeight / 2)
  int chrome_h = 0;
};

Metrics MetricsOf(const mjrContext& con, int width, int height) {
  Metrics m;
  m.ch = con.charHeight;
  m.pad = std::max(3, m.ch / 2);
  m.row_h = m.ch + m.pad / 2;
  m.swatch_w = m.ch * 5 / 4;
  m.entry_gap = m.pad * 3 / 2;
  // the font stops growing at 1.5× (Canvas), lines and markers keep up with the page
  m.line_px = std::max(2, std::min(width, height) / 700);
  m.marker_px = std::max({5, m.ch / 4, 3 * m.line_px}) | 1;  // odd: centred on its point
  const int figure_pad = m.ch / 2;
  m.chrome_h = 2 * m.ch + 7 * figure_pad / 2;
  return m;
}

struct LegendEntry {
  std::string name;
  Rgb rgb;
  int width_px = 0;  ///< swatch, gap and text
};

/// Each variant once, in the order given; unnamed ones by their index.
std::vector<LegendEntry> LegendOf(const mjrContext& con, const Metrics& m, const SweepPanel& panel,
                                  int max_width_px) {
  std::vector<LegendEntry> entries;
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    const SweepSeries& s = panel.series[k];
    const std::string name = s.name.empty() ? "series " + std::to_string(k) : s.name;
    const auto same = [&](const LegendEntry& e) { return e.name == name; };
    if (std::any_of(entries.begin(), entries.end(), same)) continue;
    entries.push_back({name, s.rgb, 0});
  }
  for (LegendEntry& e : entries) {
    e.name = Fit(con, mjFONT_NORMAL, e.name, max_width_px - m.swatch_w - m.pad);
    e.width_px = m.swatch_w + m.pad / 2 + TextWidthPx(con, mjFONT_NORMAL, e.name) + 2;
  }
  return entries;
}

using LegendRows = std::vector<std::vector<std::size_t>>;

/// Entries (indices) in rows, top row first, each filled as far as width_px allows. A positive
/// reserve_px is room the last row must leave on its left (for the y label): when it does not, an
/// empty row is added below, so the result is never empty then.
LegendRows FlowLegend(const std::vector<LegendEntry>& entries, const Metrics& m, int width_px,
                      int reserve_px) {
  LegendRows rows;
  int used = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int w = entries[i].width_px;
    if (rows.empty() || used + m.entry_gap + w > width_px) {
      rows.emplace_back();
      used = -m.entry_gap;
    }
    rows.back().push_back(i);
    used += m.entry_gap + w;
  }
  if (reserve_px > 0 && (rows.empty() || used + reserve_px > width_px)) rows.emplace_back();
  return rows;
}

int RowWidth(const std::vector<LegendEntry>& entries, const Metrics& m,
             const std::vector<std::size_t>& row) {
  int w = row.empty() ? 0 : -m.entry_gap;
  for (std::size_t i : row) w += entries[i].width_px + m.entry_gap;
  return w;
}

/// A legend swatch: the band tint, the line through it and a marker, as drawn in the plot.
void DrawSwatch(const Metrics& m, int left, int bottom, const Rgb& rgb) {
  const int mid = bottom + m.row_h / 2;
  const int band_h = std::max(4, m.ch * 2 / 3);
  mjr_rectangle({left, mid - band_h / 2, m.swatch_w, band_h}, rgb[0], rgb[1], rgb[2], kBandAlpha);
  mjr_rectangle({left, mid - m.line_px / 2, m.swatch_w, m.line_px}, rgb[0], rgb[1], rgb[2], 1.0f);
  mjr_rectangle(
      {left + (m.swatch_w - m.marker_px) / 2, mid - m.marker_px / 2, m.marker_px, m.marker_px},
      rgb[0], rgb[1], rgb[2], 1.0f);
}

/// One legend row from `left`, bottom at `bottom`.
void DrawLegendRow(Canvas& c, const Metrics& m, const std::vector<LegendEntry>& entries,
                   const std::vector<std::size_t>& row, int left, int bottom) {
  for (std::size_t i : row) {
    DrawSwatch(m, left, bottom, entries[i].rgb);
    Text(c, left + m.swatch_w + m.pad / 2, bottom, m.row_h, entries[i].name);
    left += entries[i].width_px + m.entry_gap;
  }
}

/// Calls fn(left, right, bottom, top) for the pixel rectangles (right and top exclusive, not yet
/// clipped) that make up a series' band in the plot area: one per run of pixel columns with the
/// same vertical extent, lo and hi linear between the points as the centre line is.
template <typename Fn>
void ForBandRects(const PlotArea& a, const Prepared& s, int marker_px, Fn fn) {
  const std::vector<double>& x = s.band_x;
  if (x.empty()) return;
  const auto extent = [&](double lo, double hi, int& y_lo, int& y_hi) {
    y_lo = static_cast<int>(std::floor(a.Py(lo)));
    y_hi = std::max(y_lo + 1, static_cast<int>(std::ceil(a.Py(hi))));  // at least 1 px tall
  };
  if (x.front() == x.back()) {  // a single x: a bar one and a half markers wide
    int y_lo = 0, y_hi = 0;
    extent(*std::min_element(s.band_lo.begin(), s.band_lo.end()),
           *std::max_element(s.band_hi.begin(), s.band_hi.end()), y_lo, y_hi);
    const int cx = static_cast<int>(std::lround(a.Px(x.front()))), half = marker_px * 3 / 4;
    fn(cx - half, cx + half + 1, y_lo, y_hi);
    return;
  }
  // the pixel columns whose centres lie within the band's x range
  const int c0 = std::max(a.left, static_cast<int>(std::ceil(a.Px(x.front()) - 0.5)));
  const int c1 = std::min(a.right() - 1, static_cast<int>(std::floor(a.Px(x.back()) - 0.5)));
  int run_start = 0, run_lo = 0, run_hi = 0;
  bool in_run = false;
  std::size_t j = 0;
  for (int c = c0; c <= c1; ++c) {
    const double xv = a.X(c + 0.5);
    while (j + 2 < x.size() && x[j + 1] < xv) ++j;
    const double span = x[j + 1] - x[j];
    const double t = span > 0.0 ? std::clamp((xv - x[j]) / span, 0.0, 1.0) : 0.0;
    int y_lo = 0, y_hi = 0;
    extent(s.band_lo[j] + t * (s.band_lo[j + 1] - s.band_lo[j]),
           s.band_hi[j] + t * (s.band_hi[j + 1] - s.band_hi[j]), y_lo, y_hi);
    if (in_run && y_lo == run_lo && y_hi == run_hi) continue;
    if (in_run) fn(run_start, c, run_lo, run_hi);
    run_start = c, run_lo = y_lo, run_hi = y_hi, in_run = true;
  }
  if (in_run) fn(run_start, c1 + 1, run_lo, run_hi);
}

/// The band as translucent rectangles. mjr_figure fills nothing but its panes, and legacy GL calls
/// beside MuJoCo's own would depend on the GL state it leaves: mjr_rectangle is enough.
void DrawBand(const PlotArea& a, const Prepared& s, const Rgb& rgb, int marker_px) {
  ForBandRects(a, s, marker_px,
               [&](int l, int r, int b, int t) { FillClipped(a, l, b, r, t, rgb, kBandAlpha); });
}

/// Square markers on the sweep's points (a sweep has few; the line alone hides where they are).
void DrawMarkers(const PlotArea& a, const Prepared& s, const Rgb& rgb, int marker_px) {
  // too many to tell apart: the line alone
  if (s.line_x.size() * 2 * marker_px > static_cast<std::size_t>(a.width)) return;
  for (std::size_t i = 0; i < s.line_x.size(); ++i) {
    const int l = static_cast<int>(std::lround(a.Px(s.line_x[i]))) - marker_px / 2;
    const int b = static_cast<int>(std::lround(a.Py(s.line_y[i]))) - marker_px / 2;
    FillClipped(a, l, b, l + marker_px, b + marker_px, rgb, 1.0f);
  }
}

/// Columns for n panels: the grid whose cells are closest to square, a little against empty cells
/// (so three panels side by side on a wide page, 2 × 2 for four).
int ChooseColumns(int n, int grid_w, int grid_h) {
  int best = 1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int cols = 1; cols <= std::min(n, kMaxColumns); ++cols) {
    const int rows = (n + cols - 1) / cols;
    const double aspect =
        (static_cast<double>(grid_w) / cols) / (static_cast<double>(grid_h) / rows);
    const double cost = std::abs(std::log(aspect)) + 0.25 * (rows * cols - n);
    if (cost < best_cost - 1e-9) best = cols, best_cost = cost;
  }
  return best;
}

}  // namespace

Rgb SweepColor(int k) {
  const int n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((k % n) + n) % n)];
}

namespace {

/// Draws one figure onto the whole canvas (cleared first).
void DrawFigure(Canvas& c, const SweepFigure& figure) {
  const int width = c.width(), height = c.height();
  c.Clear();
  const mjrContext& con = c.con();
  const Metrics m = MetricsOf(con, width, height);
  const int digit_w = std::max(1, TextWidthPx(con, mjFONT_NORMAL, "0"));

  // the overall title, in the big font when it fits
  int grid_top = height - m.pad / 2;
  if (!figure.title.empty()) {
    const bool big = TextWidthPx(con, mjFONT_BIG, figure.title) <= width - 2 * m.pad;
    const int font = big ? mjFONT_BIG : mjFONT_NORMAL;
    const int h = (big ? con.charHeightBig : con.charHeight) + m.pad;
    c.Label({0, height - h - m.pad / 2, width, h}, Fit(con, font, figure.title, width - 2 * m.pad),
            kPage, kInk, font);
    grid_top = height - h - m.pad;
  }

  // shared axes (small multiples compare by position), ticks spaced once the plot size is known
  Extent ex, ey;
  AxisMap probe_x, probe_y;  // only their Usable()
  probe_x.log = figure.log_x, probe_y.log = figure.log_y;
  for (const SweepPanel& panel : figure.panels) {
    for (const SweepSeries& s : panel.series) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!probe_x.Usable(s.x[i])) continue;
        const bool line = probe_y.Usable(s.center[i]);
        const bool band = probe_y.Usable(s.lo[i]) && probe_y.Usable(s.hi[i]);
        if (!line && !band) continue;
        ex.Add(s.x[i]);
        if (line) ey.Add(s.center[i]);
        if (band) ey.Add(s.lo[i]), ey.Add(s.hi[i]);
      }
    }
  }

  // the grid of panels
  const int n_panels = static_cast<int>(figure.panels.size());
  const int gap_x = 2 * m.pad, gap_y = m.pad;
  const int grid_left = m.pad, grid_w = width - 2 * m.pad;
  int grid_bottom = m.pad / 2;
  const int cols = ChooseColumns(n_panels, grid_w, grid_top - grid_bottom);
  const int rows = (n_panels + cols - 1) / cols;
  const int cell_w = (grid_w - (cols - 1) * gap_x) / cols;
  const auto cell_height = [&] { return (grid_top - grid_bottom - (rows - 1) * gap_y) / rows; };

  // above each plot its title, then its legend right-aligned, with the y label on the left of the
  // legend's last row in the first column; the x label under each plot. When that leaves the plots
  // too little height, the axis labels go once onto the page (y under the title, x at the bottom)
  // and the panels keep their titles and legends. (An axis' unit suffix does not depend on its
  // ticks.)
  const std::string y_label =
      figure.y_label + MakeAxis(figure.log_y, ey.any, ey.lo, ey.hi, 1).Suffix();
  const std::string x_label =
      figure.x_label + MakeAxis(figure.log_x, ex.any, ex.lo, ex.hi, 1).Suffix();
  const bool titles = std::any_of(figure.panels.begin(), figure.panels.end(),
                                  [](const SweepPanel& p) { return !p.title.empty(); });
  std::vector<std::vector<LegendEntry>> legends;
  for (const SweepPanel& panel : figure.panels) legends.push_back(LegendOf(con, m, panel, cell_w));
  const std::string y_text = Fit(con, mjFONT_NORMAL, y_label, cell_w);
  const int y_text_w = y_text.empty() ? 0 : TextWidthPx(con, mjFONT_NORMAL, y_text) + 2 * m.pad;
  const auto y_reserve = [&](int p, bool panel_labels) {
    return panel_labels && p % cols == 0 ? y_text_w : 0;
  };
  const auto header_rows_for = [&](bool panel_labels) {
    std::size_t n = 0;
    for (int p = 0; p < n_panels; ++p) {
      const auto& legend = legends[static_cast<std::size_t>(p)];
      n = std::max(n, FlowLegend(legend, m, cell_w, y_reserve(p, panel_labels)).size());
    }
    return static_cast<int>(n) + (titles ? 1 : 0);
  };
  int cell_h = cell_height();
  int header_rows = header_rows_for(true);
  const bool panel_labels =
      cell_h - header_rows * m.row_h - m.chrome_h >= std::max(5 * m.ch, cell_h * 2 / 5);
  int chrome_h = m.chrome_h;
  if (!panel_labels) {
    if (!y_label.empty()) {
      Text(c, grid_left, grid_top - m.row_h, m.row_h,
           Fit(con, mjFONT_NORMAL, "y: " + y_label, grid_w));
      grid_top -= m.row_h;
    }
    if (!x_label.empty()) {
      c.Label({0, grid_bottom, width, m.row_h}, Fit(con, mjFONT_NORMAL, x_label, grid_w), kPage);
      grid_bottom += m.row_h;
    }
    cell_h = cell_height();
    header_rows = header_rows_for(false);
    chrome_h -= m.ch + m.ch / 4;  // mjr_figure's x label row: charHeight + PAD / 2
  }
  const int plot_h = cell_h - header_rows * m.row_h - chrome_h;

  const int x_intervals = std::clamp((cell_w - 8 * digit_w) / (7 * digit_w), 2, 6);
  const int y_intervals = std::clamp(plot_h * 5 / (8 * m.ch), 2, 5);
  const AxisMap xa = MakeAxis(figure.log_x, ex.any, ex.lo, ex.hi, x_intervals);
  const AxisMap ya = MakeAxis(figure.log_y, ey.any, ey.lo, ey.hi, y_intervals);
  const std::string panel_x_label = panel_labels ? Fit(con, mjFONT_NORMAL, x_label, cell_w) : "";

  auto f = MakeFigure();
  for (int p = 0; p < n_panels; ++p) {
    const SweepPanel& panel = figure.panels[static_cast<std::size_t>(p)];
    const std::vector<LegendEntry>& legend = legends[static_cast<std::size_t>(p)];
    const int left = grid_left + (p % cols) * (cell_w + gap_x);
    const int top = grid_top - (p / cols) * (cell_h + gap_y);
    const int plot_top = top - header_rows * m.row_h;

    // the header: the values the other axes hold, then the legend (rows align across a row of
    // panels; the y label's row is the header's last)
    if (!panel.title.empty()) {
      c.Label({left, top - m.row_h, cell_w, m.row_h}, Fit(con, mjFONT_NORMAL, panel.title, cell_w),
              kPage);
    }
    int y = top - (titles ? m.row_h : 0);
    for (const auto& row : FlowLegend(legend, m, cell_w, y_reserve(p, panel_labels))) {
      y -= m.row_h;
      DrawLegendRow(c, m, legend, row, left + cell_w - RowWidth(legend, m, row), y);
    }
    if (y_reserve(p, panel_labels) > 0) Text(c, left, plot_top, m.row_h, y_text);

    // the plot: a first mjr_figure draws the frame and says where the plot area is, the bands go
    // onto its pane, and a second one with transparent backgrounds draws the grid, the lines and
    // the tick labels over them
    const mjrRect rect{left, top - cell_h, cell_w, std::max(0, plot_top - (top - cell_h))};
    LightTheme(*f);
    f->flg_legend = 0;  // ours is drawn outside mjr_figure
    f->flg_extend = 0;  // the shared range holds the bands too
    f->linewidth = static_cast<float>(m.line_px);
    ApplyAxis(*f, 0, xa.nice);
    ApplyAxis(*f, 1, ya.nice);
    CopyLabel(f->xformat, xa.format);
    CopyLabel(f->yformat, ya.format);
    CopyLabel(f->title, "");
    CopyLabel(f->xlabel, panel_x_label);
    for (int i = 0; i < mjMAXLINE; ++i) f->linepnt[i] = 0, f->linename[i][0] = '\0';
    // (stays so when the rectangle is too small for a plot area)
    f->xaxispixel[0] = 0, f->xaxispixel[1] = -1;
    f->yaxispixel[0] = 0, f->yaxispixel[1] = -1;
    mjr_figure(rect, f.get(), &con);
    const PlotArea area = AreaOf(*f);

    std::vector<Prepared> data;
    bool any = false;
    for (const SweepSeries& s : panel.series) {
      data.push_back(Prepare(s, xa, ya));
      any = any || !data.back().line_x.empty() || !data.back().band_x.empty();
    }
    if (area.ok) {
      for (std::size_t k = 0; k < data.size(); ++k)
        DrawBand(area, data[k], panel.series[k].rgb, m.marker_px);
    }
    f->figurergba[3] = 0.0f;
    f->panergba[3] = 0.0f;
    // line 0 is drawn last, on top: the first variant is the one never covered
    for (std::size_t k = 0; k < data.size(); ++k) {
      SetFigureLine(*f, static_cast<int>(k), data[k].line_x, data[k].line_y, "",
                    panel.series[k].rgb);
    }
    mjr_figure(rect, f.get(), &con);
    if (!area.ok) continue;
    for (std::size_t k = data.size(); k-- > 0;)
      DrawMarkers(area, data[k], panel.series[k].rgb, m.marker_px);
    if (!any) {
      const std::string note = panel.series.empty() ? "no data" : "no finite values to plot";
      const std::array<float, 4> pane{f->panergba[0], f->panergba[1], f->panergba[2], 1.0f};
      const int w = TextWidthPx(con, mjFONT_NORMAL, note) + 2 * m.pad;
      c.Label(
          {area.left + (area.width - w) / 2, area.bottom + (area.height - m.row_h) / 2, w, m.row_h},
          note, pane, kNoteInk);
    }
  }
}

}  // namespace

void WriteSweepPlot(const std::string& path, const SweepFigure& figure, int width, int height) {
  WriteSweepPlots({{path, figure}}, width, height);
}

void WriteSweepPlots(const std::vector<std::pair<std::string, SweepFigure>>& plots, int width,
                     int height) {
  for (const auto& [path, figure] : plots) Validate(figure, width, height);
  if (plots.empty()) return;
  // nothing to overlap the warm-up with here: the first real figure compiles the shaders
  SweepPlotter(width, height, /*warm_up=*/false).Write(plots);
}

SweepPlotter::SweepPlotter(int width, int height, bool warm_up) {
  ValidateSize(width, height);
  // one canvas for all pages. No multisampling: a sweep draws dozens of pages, and it halves the
  // cost (measured 1.10 -> 0.61 s for 8 pages); lines and bands stay clean at 1400 x 900
  canvas_ = std::make_unique<Canvas>(width, height, /*samples=*/0);
  if (warm_up) {
    // a heavy page (every kind of mark: bands, lines, markers, legends, text, log ticks, six
    // panels) drawn and read back a few times: llvmpipe compiles its shaders on first use and
    // its per-context buffers grow over the first heavy pages (the first real page took 90 ms
    // and the next 40 ms each without this, later pages 5-15 ms)
    SweepFigure f;
    f.title = f.x_label = f.y_label = "warm-up";
    f.log_x = true;
    SweepSeries a, b;
    a.name = "a", b.name = "b";
    for (int i = 0; i < 20; ++i) {
      const double y = 1.0 + std::sin(0.7 * i);
      for (SweepSeries* s : {&a, &b}) {
        s->x.push_back(std::pow(10.0, -3.0 + 0.1 * i));
        s->center.push_back(y);
        s->lo.push_back(y - 0.3 - 0.02 * i);
        s->hi.push_back(y + 0.3 + 0.03 * i);
      }
    }
    for (int i = 0; i < 6; ++i) f.panels.push_back({"warm-up", {a, b}});
    for (int r = 0; r < kWarmUpPages; ++r) {
      DrawFigure(*canvas_, f);
      canvas_->Read(rgb_[r % 2]);
    }
  }
}

SweepPlotter::~SweepPlotter() = default;

void SweepPlotter::Write(const std::vector<std::pair<std::string, SweepFigure>>& plots) {
  for (const auto& [path, figure] : plots) Validate(figure, canvas_->width(), canvas_->height());
  // page k is read back into buffer k % 2 while page k - 1's PNG is written from the other
  auto& rgb = rgb_;
  std::future<void> writing;
  for (std::size_t k = 0; k < plots.size(); ++k) {
    DrawFigure(*canvas_, plots[k].second);
    canvas_->Read(rgb[k % 2]);
    if (writing.valid()) writing.get();  // rethrows that page's OutputError
    writing = std::async(std::launch::async, [&rgb, &plots, k, this] {
      WritePng(plots[k].first, rgb[k % 2].data(), canvas_->width(), canvas_->height());
    });
  }
  if (writing.valid()) writing.get();
}

}  // namespace armsim::render
