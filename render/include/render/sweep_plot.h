#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/canvas.h"

/// `armsim sweep` plots: one metric against one sweep axis, a line per tracker variant with the
/// spread over the repeats drawn as a shaded band, small multiples for the other axes' values.
/// Drawn with mjr_figure off-screen like `armsim plot` (render/canvas.h); the bands and point
/// markers are mjr_rectangle fills placed with the plot area's own data-to-pixel mapping, under
/// the lines.
namespace armsim::render {

/// One line of a panel: `center` (e.g. the median over repeats) with a band from `lo` to `hi`
/// (e.g. the 25th…75th or min…max percentile), all at the same `x`; x, center, lo and hi have
/// the same length, and need not be sorted by x. Points whose values are not finite (or not
/// positive on a log axis) are skipped: the line where `center` is unusable, the band where `lo`
/// or `hi` is; both are drawn straight across the gap. lo > hi is taken as hi…lo. Points are
/// marked unless there are too many to tell apart; a line of more than mjMAXLINEPNT (1000)
/// points is thinned to each bucket's extremes (SetFigureLine), its band is not.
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
  bool log_y = false;   ///< y likewise
  std::vector<SweepPanel> panels;  ///< 1 … 12, laid out in a grid of up to 4 columns
};

/// Writes the figure as a PNG of width × height px (each 200 … 4096). Layout: the title on top,
/// then each panel with its title, its legend right-aligned above the plot and (first column)
/// the y label; the x label under each plot. When that leaves the plots too little height (many
/// panels on a small page), the axis labels are drawn once for the page instead. A panel without
/// any usable value is drawn empty with a note. Throws OptionError naming the field for a size
/// out of range, no panels or more than 12, more than 100 series in a panel, or a series whose
/// center, lo or hi length differs from its x; RenderError / OutputError (render/renderer.h,
/// render/ffmpeg.h) when drawing or writing fails.
void WriteSweepPlot(const std::string& path, const SweepFigure& figure, int width = 1400,
                    int height = 900);

/// Several figures of one size, each to its path, drawn on one canvas (the off-screen context is
/// made once: it costs far more than a figure). Validates every figure before drawing any.
void WriteSweepPlots(const std::vector<std::pair<std::string, SweepFigure>>& plots,
                     int width = 1400, int height = 900);

/// A canvas for sweep plots made ahead of the figures, so that a sweep can pay for it while its
/// runs still go (`armsim sweep` makes it in its main thread while the workers run). Making the
/// OSMesa and MuJoCo contexts costs ~0.1 s, and llvmpipe compiles its shaders and grows its
/// buffers over the first heavy pages (the first page took ~90 ms, the next few ~40 ms, later
/// ones 5-15 ms): `warm_up` draws a few throwaway pages. Write overlaps drawing with writing: one
/// page's PNG is compressed and written in a second thread while the next is drawn. Use it only
/// on the thread that made it (its OpenGL context is current there). Throws RenderError, and
/// OptionError for a size out of 200...4096 px.
class SweepPlotter {
 public:
  SweepPlotter(int width = 1400, int height = 900, bool warm_up = true);
  ~SweepPlotter();
  SweepPlotter(const SweepPlotter&) = delete;
  SweepPlotter& operator=(const SweepPlotter&) = delete;

  /// Validates every figure (as WriteSweepPlots), then draws and writes each to its path.
  void Write(const std::vector<std::pair<std::string, SweepFigure>>& plots);

 private:
  std::unique_ptr<Canvas> canvas_;
  std::vector<std::uint8_t> rgb_[2];
};

/// The colour of variant k in every sweep plot: Okabe–Ito's colour-blind-safe palette without
/// its yellow (blue, vermillion, bluish green, reddish purple, orange, sky blue, black), cycling
/// after 7; any int, negative ones too.
Rgb SweepColor(int k);

}  // namespace armsim::render
