#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/raster.h"

/// `armsim sweep` plots: one metric against one sweep axis, a line per tracker variant with the
/// spread over the repeats drawn as a shaded band, small multiples for the other axes' values.
/// Drawn on the CPU (render/raster.h: rectangles, antialiased lines, FreeType text in DejaVu
/// Sans), with no OpenGL context: a sweep draws dozens of pages at the end of its runs, and a page
/// costs about a millisecond this way (its PNG file costs more). The look follows `armsim plot`'s
/// mjr_figure pages (render/canvas.h's light theme): a pane with grey grid lines at the ticks, tick
/// labels left of and under it, bands under the lines.
namespace armsim::render {

/// One line of a panel: `center` (e.g. the median over repeats) with a band from `lo` to `hi`
/// (e.g. the 25th…75th or min…max percentile), all at the same `x`; x, center, lo and hi have
/// the same length, and need not be sorted by x. Points whose values are not finite (or not
/// positive on a log axis) are skipped: the line where `center` is unusable, the band where `lo`
/// or `hi` is; both are drawn straight across the gap. lo > hi is taken as hi…lo. Points are
/// marked unless there are too many to tell apart; lines of any length are drawn whole.
struct SweepSeries {
  std::string name;           ///< legend entry (the variant); "series k" when empty
  Rgb rgb{0.0f, 0.0f, 0.0f};  ///< line colour; the band is it at 28 % over the pane (SweepColor)
  std::vector<double> x, center, lo, hi;
};

/// One panel: the other axes held at one combination of values (its title says which).
struct SweepPanel {
  std::string title;  ///< e.g. "imu.fore.gyro.bias = 0.01"; shortened with "..." to fit
  std::vector<SweepSeries> series;  ///< at most 100; the legend lists each name once
};

/// All panels share one x and one y range, so they compare by position.
struct SweepFigure {
  std::string title;    ///< e.g. "position.wrist.rmse_3d_cm against imu.upper.accel.noise_density"
  std::string x_label;  ///< the axis key
  std::string y_label;  ///< the metric
  bool log_x = false;   ///< the axis is a logspace: whole-decade ticks labelled 1e-3 etc.
  /// a categorical axis (e.g. motion families): value i is drawn at x = i, its tick labelled
  /// x_categories[i]; x values must be indices into it. Empty: a numeric axis.
  std::vector<std::string> x_categories;
  bool log_y = false;              ///< y likewise
  std::vector<SweepPanel> panels;  ///< 1 … 12, laid out in a grid of up to 4 columns
};

/// Writes the figure as a PNG of width × height px (each 200 … 4096). Layout: the title on top,
/// then each panel with its title, its legend right-aligned above the plot and (first column)
/// the y label; the x label under each plot. When that leaves the plots too little height (many
/// panels on a small page), the axis labels are drawn once for the page instead. A panel without
/// any usable value is drawn empty with a note. Throws OptionError naming the field for a size
/// out of range, no panels or more than 12, more than 100 series in a panel, or a series whose
/// center, lo or hi length differs from its x (OptionError: render/renderer.h); RenderError
/// (render/gl_context.h) when the font is missing, OutputError (render/ffmpeg.h) when writing
/// fails.
void WriteSweepPlot(const std::string& path, const SweepFigure& figure, int width = 1400,
                    int height = 900);

/// Several figures of one size, each to its path, through one SweepPlotter (the fonts are loaded
/// once). Validates every figure before drawing any.
void WriteSweepPlots(const std::vector<std::pair<std::string, SweepFigure>>& plots,
                     int width = 1400, int height = 900);

/// Draws sweep plots of one size: the fonts (loaded once, their ASCII glyphs rendered then: ~2 ms)
/// and two page buffers (~15 ms each at 1400 × 900, nearly all first page faults on a VM).
/// `armsim sweep` makes it while its runs go. Write overlaps drawing with writing: one page's
/// PNG is compressed and written in a second thread while the next is drawn. Use it from one thread
/// at a time. Throws RenderError when the font is missing (render/raster.h: Font), and OptionError
/// for a size out of 200...4096 px.
class SweepPlotter {
 public:
  SweepPlotter(int width = 1400, int height = 900);
  ~SweepPlotter();
  SweepPlotter(const SweepPlotter&) = delete;
  SweepPlotter& operator=(const SweepPlotter&) = delete;

  /// Validates every figure (as WriteSweepPlots), then draws and writes each to its path.
  void Write(const std::vector<std::pair<std::string, SweepFigure>>& plots);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The colour of variant k in every sweep plot: Okabe–Ito's colour-blind-safe palette without
/// its yellow (blue, vermillion, bluish green, reddish purple, orange, sky blue, black), cycling
/// after 7; any int, negative ones too.
Rgb SweepColor(int k);

}  // namespace armsim::render
