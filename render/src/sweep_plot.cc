#include "render/sweep_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>
#include <string>
#include <vector>

#include "render/ffmpeg.h"
#include "render/figure.h"
#include "render/raster.h"
#include "render/renderer.h"
#include "render/theme.h"

namespace armsim::render {
namespace {

constexpr int kMinSizePx = 200, kMaxSizePx = 4096;
constexpr int kMaxPanels = 12;
constexpr int kMaxColumns = 4;
// MuJoCo's mjMAXLINE, the most lines an mjr_figure holds (`armsim plot`'s figures); a legend of
// more would not fit a panel anyway
constexpr int kMaxSeries = 100;
// the band is the line colour at this opacity over the pane: light, and overlaps stay readable
constexpr float kBandAlpha = 0.28f;

// kPage, kInk, kPane and kGrid are render/theme.h's, as `armsim plot` draws its pages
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
      if (figure.x_categories.empty()) continue;
      for (double x : s.x)
        if (!(x >= 0.0 && x <= figure.x_categories.size() - 1.0 && x == std::floor(x)))
          throw OptionError("sweep plot: " + where + "[" + std::to_string(k) +
                            "].x: " + std::to_string(x) + " is not the index of one of the " +
                            std::to_string(figure.x_categories.size()) + " x_categories");
    }
  }
  if (figure.x_categories.size() == 1)
    throw OptionError("sweep plot: x_categories has 1 entry: at least 2 (one is not an axis)");
  if (figure.log_x && !figure.x_categories.empty())
    throw OptionError("sweep plot: log_x and x_categories exclude each other");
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
/// mapped into plotted coordinates, the tick range and the tick labels' printf format.
struct AxisMap {
  bool log = false;
  int exponent = 0;  ///< linear: v · 10^-exponent is plotted, so tick labels stay short (the
                     ///< exponent goes into the axis label)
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
    // whole decades; labelled 1e-3 etc.: the format prints the decade's exponent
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

/// The text size for a page, px per em: it grows with the page up to 18 px (1400 × 900), as
/// `armsim plot`'s MuJoCo font stops growing at 1.5×; never below 11 px, where it stops being
/// readable.
int FontPx(int width, int height) { return std::clamp(std::min(height / 50, width / 75), 11, 18); }

/// The faces a page is drawn with, loaded once per plotter: normal text and the page title.
struct PageFonts {
  PageFonts(int width, int height)
      : normal(FontPx(width, height)), big(FontPx(width, height) * 4 / 3) {}
  Font normal, big;
};

/// Where the plot area lies on the page and which data values its edges show. The range's ends
/// map onto the centres of the edge pixels, so a grid line or a band at an end lies inside it.
struct PlotArea {
  bool ok = false;
  int left = 0, bottom = 0, width = 0, height = 0;
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;

  double Px(double x) const { return left + 0.5 + (x - x0) / (x1 - x0) * (width - 1); }
  double Py(double y) const { return bottom + 0.5 + (y - y0) / (y1 - y0) * (height - 1); }
  double X(double px) const { return x0 + (px - left - 0.5) / (width - 1) * (x1 - x0); }
  int top() const { return bottom + height; }
  int right() const { return left + width; }
};

/// `text`, shortened with "..." until it fits max_px (whole UTF-8 characters are dropped).
std::string Fit(const Font& font, std::string text, int max_px) {
  if (font.TextWidth(text) <= max_px) return text;
  while (!text.empty() && font.TextWidth(text + "...") > max_px) {
    while (text.size() > 1 && (static_cast<unsigned char>(text.back()) & 0xC0) == 0x80)
      text.pop_back();
    text.pop_back();
  }
  return text + "...";
}

/// Left-aligned text from `left`, centred vertically in the row [bottom, bottom + height).
void Text(Raster& r, const Font& font, int left, int bottom, int height, const std::string& text,
          const Rgb& ink = kInk) {
  font.Draw(r, left, bottom + (height - font.height()) / 2, text, ink);
}

/// Text centred in [left, left + width) × [bottom, bottom + height).
void Centred(Raster& r, const Font& font, int left, int bottom, int width, int height,
             const std::string& text, const Rgb& ink = kInk) {
  Text(r, font, left + (width - font.TextWidth(text)) / 2, bottom, height, text, ink);
}

/// Sizes shared by the whole page, from the font.
struct Metrics {
  int ch = 0;          ///< normal text's line height
  int pad = 0;         ///< small gap
  int row_h = 0;       ///< a row of normal text
  int swatch_w = 0;    ///< legend swatch
  int entry_gap = 0;   ///< between legend entries
  int line_px = 0;     ///< line width
  int grid_px = 0;     ///< grid line width
  int marker_px = 0;   ///< square marker side
  int top_margin = 0;  ///< above the plot area: room for half the top y tick label
  int tick_gap = 0;    ///< between the plot area and its tick labels
  int label_h = 0;     ///< the x label's row under the x tick labels, with its gap
  /// the height around the plot area within its rectangle: top margin, x tick labels, x label
  int chrome_h = 0;
};

Metrics MetricsOf(const Font& font, int width, int height) {
  Metrics m;
  m.ch = font.height();
  m.pad = std::max(3, m.ch / 2);
  m.row_h = m.ch + m.pad / 2;
  m.swatch_w = m.ch * 5 / 4;
  m.entry_gap = m.pad * 3 / 2;
  // the font stops growing at 18 px, lines and markers keep up with the page
  m.line_px = std::max(2, std::min(width, height) / 700);
  m.grid_px = std::max(1, m.line_px / 2);
  m.marker_px = std::max({5, m.ch / 4, 3 * m.line_px}) | 1;  // odd: centred on its point
  m.top_margin = m.ch / 2 + 1;
  m.tick_gap = m.pad * 3 / 4;
  m.label_h = m.ch + m.pad / 4;
  m.chrome_h = m.top_margin + m.tick_gap + m.ch + m.label_h + m.pad / 4;
  return m;
}

struct LegendEntry {
  std::string name;
  Rgb rgb;
  int width_px = 0;  ///< swatch, gap and text
};

/// Each variant once, in the order given; unnamed ones by their index.
std::vector<LegendEntry> LegendOf(const Font& font, const Metrics& m, const SweepPanel& panel,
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
    e.name = Fit(font, e.name, max_width_px - m.swatch_w - m.pad);
    e.width_px = m.swatch_w + m.pad / 2 + font.TextWidth(e.name) + 2;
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
void DrawSwatch(Raster& r, const Metrics& m, int left, int bottom, const Rgb& rgb) {
  const int mid = bottom + m.row_h / 2;
  const int band_h = std::max(4, m.ch * 2 / 3);
  const int band_b = mid - band_h / 2, line_b = mid - m.line_px / 2;
  const int marker_l = left + (m.swatch_w - m.marker_px) / 2, marker_b = mid - m.marker_px / 2;
  r.FillRect(left, band_b, left + m.swatch_w, band_b + band_h, rgb, kBandAlpha);
  r.FillRect(left, line_b, left + m.swatch_w, line_b + m.line_px, rgb);
  r.FillRect(marker_l, marker_b, marker_l + m.marker_px, marker_b + m.marker_px, rgb);
}

/// One legend row from `left`, bottom at `bottom`.
void DrawLegendRow(Raster& r, const Font& font, const Metrics& m,
                   const std::vector<LegendEntry>& entries, const std::vector<std::size_t>& row,
                   int left, int bottom) {
  for (std::size_t i : row) {
    DrawSwatch(r, m, left, bottom, entries[i].rgb);
    Text(r, font, left + m.swatch_w + m.pad / 2, bottom, m.row_h, entries[i].name);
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
    const int cx = static_cast<int>(std::floor(a.Px(x.front()))), half = marker_px * 3 / 4;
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

/// The band as translucent rectangles (the caller clips to the plot area).
void DrawBand(Raster& r, const PlotArea& a, const Prepared& s, const Rgb& rgb, int marker_px) {
  ForBandRects(a, s, marker_px, [&](int left, int right, int bottom, int top) {
    r.FillRect(left, bottom, right, top, rgb, kBandAlpha);
  });
}

/// The centre line through the usable points.
void DrawLine(Raster& r, const PlotArea& a, const Prepared& s, const Rgb& rgb, int line_px) {
  std::vector<double> px(s.line_x.size()), py(s.line_y.size());
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = a.Px(s.line_x[i]), py[i] = a.Py(s.line_y[i]);
  r.Polyline(px, py, line_px, rgb);
}

/// Square markers on the sweep's points (a sweep has few; the line alone hides where they are),
/// each centred on the pixel its point falls in.
void DrawMarkers(Raster& r, const PlotArea& a, const Prepared& s, const Rgb& rgb, int marker_px) {
  // too many to tell apart: the line alone
  if (s.line_x.size() * 2 * marker_px > static_cast<std::size_t>(a.width)) return;
  for (std::size_t i = 0; i < s.line_x.size(); ++i) {
    const int l = static_cast<int>(std::floor(a.Px(s.line_x[i]))) - marker_px / 2;
    const int b = static_cast<int>(std::floor(a.Py(s.line_y[i]))) - marker_px / 2;
    r.FillRect(l, b, l + marker_px, b + marker_px, rgb);
  }
}

/// An axis' tick labels as drawn: the plotted value of each grid line and its text.
struct Ticks {
  std::vector<double> at;
  std::vector<std::string> text;
  std::vector<int> width_px;
  int max_width_px = 0;
};

Ticks TicksOf(const AxisMap& a, const Font& font, const std::vector<std::string>& names = {}) {
  Ticks t;
  for (int i = 0; i < a.nice.gridsize; ++i) {
    double v = a.nice.lo + i * a.nice.step;
    if (std::abs(v) < 1e-9 * a.nice.step) v = 0.0;  // a rounding residue would print as "-0.0"
    char text[64];
    if (!names.empty())  // a categorical axis: tick i is category i
      std::snprintf(text, sizeof text, "%s", names[static_cast<std::size_t>(i)].c_str());
    else
      std::snprintf(text, sizeof text, a.format.c_str(), v);
    t.at.push_back(v);
    t.text.emplace_back(text);
    t.width_px.push_back(font.TextWidth(text));
    t.max_width_px = std::max(t.max_width_px, t.width_px.back());
  }
  return t;
}

/// Every how many ticks get a label, so that labels size_px long, spacing_px apart, keep gap_px
/// between them (the ends are always labelled when the stride divides the intervals).
int LabelStride(double spacing_px, int size_px, int gap_px, std::size_t n) {
  int stride = 1;
  while (static_cast<std::size_t>(stride) + 1 < n && spacing_px * stride < size_px + gap_px)
    ++stride;
  return stride;
}

/// The pane, its grid lines at the ticks, and the tick labels left of and under it.
void DrawAxes(Raster& r, const Font& font, const Metrics& m, const PlotArea& a, const Ticks& xt,
              const Ticks& yt) {
  r.FillRect(a.left, a.bottom, a.right(), a.top(), kPane);
  r.SetClip(a.left, a.bottom, a.right(), a.top());
  for (double v : xt.at) {
    const int c = static_cast<int>(std::floor(a.Px(v))) - m.grid_px / 2;
    r.FillRect(c, a.bottom, c + m.grid_px, a.top(), kGrid);
  }
  for (double v : yt.at) {
    const int row = static_cast<int>(std::floor(a.Py(v))) - m.grid_px / 2;
    r.FillRect(a.left, row, a.right(), row + m.grid_px, kGrid);
  }
  r.ResetClip();
  if (xt.at.size() > 1) {
    const double spacing = static_cast<double>(a.width - 1) / (xt.at.size() - 1);
    const int stride = LabelStride(spacing, xt.max_width_px, m.pad, xt.at.size());
    for (std::size_t i = 0; i < xt.at.size(); i += stride) {
      const int left = static_cast<int>(std::lround(a.Px(xt.at[i]) - 0.5 * xt.width_px[i]));
      font.Draw(r, left, a.bottom - m.tick_gap - m.ch, xt.text[i], kInk);
    }
  }
  if (yt.at.size() > 1) {
    const double spacing = static_cast<double>(a.height - 1) / (yt.at.size() - 1);
    const int stride = LabelStride(spacing, m.ch, 0, yt.at.size());
    for (std::size_t i = 0; i < yt.at.size(); i += stride) {
      const int bottom = static_cast<int>(std::lround(a.Py(yt.at[i]) - 0.5 * m.ch));
      font.Draw(r, a.left - m.tick_gap - yt.width_px[i], bottom, yt.text[i], kInk);
    }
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

/// Draws one figure onto the whole page (cleared first).
void DrawFigure(Raster& r, const PageFonts& fonts, const SweepFigure& figure) {
  const int width = r.width(), height = r.height();
  r.ResetClip();
  r.Fill(kPage);
  const Font& font = fonts.normal;
  const Metrics m = MetricsOf(font, width, height);
  const int digit_w = std::max(1, font.TextWidth("0"));

  // the overall title, in the big font when it fits
  int grid_top = height - m.pad / 2;
  if (!figure.title.empty()) {
    const bool big = fonts.big.TextWidth(figure.title) <= width - 2 * m.pad;
    const Font& title_font = big ? fonts.big : font;
    const int h = title_font.height() + m.pad;
    Centred(r, title_font, 0, height - h - m.pad / 2, width, h,
            Fit(title_font, figure.title, width - 2 * m.pad));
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
  for (const SweepPanel& panel : figure.panels) legends.push_back(LegendOf(font, m, panel, cell_w));
  const std::string y_text = Fit(font, y_label, cell_w);
  const int y_text_w = y_text.empty() ? 0 : font.TextWidth(y_text) + 2 * m.pad;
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
      Text(r, font, grid_left, grid_top - m.row_h, m.row_h, Fit(font, "y: " + y_label, grid_w));
      grid_top -= m.row_h;
    }
    if (!x_label.empty()) {
      Centred(r, font, 0, grid_bottom, width, m.row_h, Fit(font, x_label, grid_w));
      grid_bottom += m.row_h;
    }
    cell_h = cell_height();
    header_rows = header_rows_for(false);
    chrome_h -= m.label_h;  // no x label row under the plots
  }
  const int plot_h = cell_h - header_rows * m.row_h - chrome_h;

  const int x_intervals = std::clamp((cell_w - 8 * digit_w) / (7 * digit_w), 2, 6);
  const int y_intervals = std::clamp(plot_h * 5 / (8 * m.ch), 2, 5);
  AxisMap xa = MakeAxis(figure.log_x, ex.any, ex.lo, ex.hi, x_intervals);
  if (!figure.x_categories.empty()) {  // one tick per category, at 0 … n − 1
    const int n = static_cast<int>(figure.x_categories.size());
    xa = AxisMap{};
    xa.nice = {0.0, static_cast<double>(n - 1), 1.0, n};
  }
  const AxisMap ya = MakeAxis(figure.log_y, ey.any, ey.lo, ey.hi, y_intervals);
  const std::string panel_x_label = panel_labels ? Fit(font, x_label, cell_w) : "";

  // the plot area within a panel's rectangle: the y tick labels on its left, half the first and
  // last x tick label on either side of it, the x tick labels and x label under it (the same for
  // every panel: the ticks are shared)
  const Ticks xt = TicksOf(xa, font, figure.x_categories), yt = TicksOf(ya, font);
  const int margin_l = std::max(yt.max_width_px + m.tick_gap, xt.width_px.front() / 2 + 1);
  const int margin_r = std::max(m.pad / 2, xt.width_px.back() / 2 + 1);
  const int margin_b = m.pad / 4 + (panel_labels ? m.label_h : 0) + m.ch + m.tick_gap;

  for (int p = 0; p < n_panels; ++p) {
    const SweepPanel& panel = figure.panels[static_cast<std::size_t>(p)];
    const std::vector<LegendEntry>& legend = legends[static_cast<std::size_t>(p)];
    const int left = grid_left + (p % cols) * (cell_w + gap_x);
    const int top = grid_top - (p / cols) * (cell_h + gap_y);
    const int plot_top = top - header_rows * m.row_h;

    // the header: the values the other axes hold, then the legend (rows align across a row of
    // panels; the y label's row is the header's last)
    if (!panel.title.empty())
      Centred(r, font, left, top - m.row_h, cell_w, m.row_h, Fit(font, panel.title, cell_w));
    int y = top - (titles ? m.row_h : 0);
    for (const auto& row : FlowLegend(legend, m, cell_w, y_reserve(p, panel_labels))) {
      y -= m.row_h;
      DrawLegendRow(r, font, m, legend, row, left + cell_w - RowWidth(legend, m, row), y);
    }
    if (y_reserve(p, panel_labels) > 0) Text(r, font, left, plot_top, m.row_h, y_text);

    const int rect_bottom = top - cell_h;
    PlotArea area;
    area.left = left + margin_l;
    area.width = cell_w - margin_l - margin_r;
    area.bottom = rect_bottom + margin_b;
    area.height = plot_top - m.top_margin - area.bottom;
    area.x0 = xa.nice.lo, area.x1 = xa.nice.hi;
    area.y0 = ya.nice.lo, area.y1 = ya.nice.hi;
    area.ok = area.width > 2 && area.height > 2 && area.x1 > area.x0 && area.y1 > area.y0;
    if (!area.ok) continue;  // a page too small for plots: the headers alone

    DrawAxes(r, font, m, area, xt, yt);
    if (!panel_x_label.empty()) {
      // centred under the plot, kept within the panel
      const int w = font.TextWidth(panel_x_label);
      const int l = std::clamp(area.left + (area.width - w) / 2, left, left + cell_w - w);
      Text(r, font, l, rect_bottom + m.pad / 4, m.ch, panel_x_label);
    }

    std::vector<Prepared> data;
    bool any = false;
    for (const SweepSeries& s : panel.series) {
      data.push_back(Prepare(s, xa, ya));
      any = any || !data.back().line_x.empty() || !data.back().band_x.empty();
    }
    // the bands first, on the pane only, so that every line and marker lies over every band
    r.SetClip(area.left, area.bottom, area.right(), area.top());
    for (std::size_t k = 0; k < data.size(); ++k)
      DrawBand(r, area, data[k], panel.series[k].rgb, m.marker_px);
    // lines and markers may reach past the pane by half a marker: a point at the range's end
    // keeps its whole marker. The first variant is drawn last, on top: it is the one never
    // covered
    const int grow = m.marker_px / 2 + 1;
    r.SetClip(area.left - grow, area.bottom - grow, area.right() + grow, area.top() + grow);
    for (std::size_t k = data.size(); k-- > 0;) {
      DrawLine(r, area, data[k], panel.series[k].rgb, m.line_px);
      DrawMarkers(r, area, data[k], panel.series[k].rgb, m.marker_px);
    }
    r.ResetClip();
    if (!any) {
      const std::string note = panel.series.empty() ? "no data" : "no finite values to plot";
      Centred(r, font, area.left, area.bottom, area.width, area.height, note, kNoteInk);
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
  SweepPlotter(width, height).Write(plots);
}

/// The fonts and two pages: one drawn while the other's PNG is written.
struct SweepPlotter::Impl {
  Impl(int width, int height)
      : fonts(width, height), pages{{Raster(width, height), Raster(width, height)}} {}
  PageFonts fonts;
  std::array<Raster, 2> pages;
};

SweepPlotter::SweepPlotter(int width, int height) {
  ValidateSize(width, height);
  impl_ = std::make_unique<Impl>(width, height);
}

SweepPlotter::~SweepPlotter() = default;

void SweepPlotter::Write(const std::vector<std::pair<std::string, SweepFigure>>& plots) {
  std::array<Raster, 2>& pages = impl_->pages;
  for (const auto& [path, figure] : plots) Validate(figure, pages[0].width(), pages[0].height());
  // page k is drawn into pages[k % 2] while page k - 1's PNG is written from the other
  std::future<void> writing;
  for (std::size_t k = 0; k < plots.size(); ++k) {
    Raster& page = pages[k % 2];
    DrawFigure(page, impl_->fonts, plots[k].second);
    if (writing.valid()) writing.get();  // rethrows that page's OutputError
    writing = std::async(std::launch::async, [&page, &plots, k] {
      WritePng(plots[k].first, page.data(), page.width(), page.height());
    });
  }
  if (writing.valid()) writing.get();
}

}  // namespace armsim::render
