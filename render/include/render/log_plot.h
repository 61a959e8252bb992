#pragma once

#include <string>
#include <vector>

#include "render/canvas.h"

/// Log–log line plots (Allan deviation curves) as PNG, drawn with mjr_figure off-screen.
/// mjr_figure has linear axes only: the plot shows log₁₀ of both coordinates, and the axis labels
/// say so; tick steps fall on whole decades where the range allows.
namespace armsim::render {

struct LogSeries {
  std::vector<double> x, y;  ///< positive values; others are skipped
  std::string name;          ///< legend entry
  Rgb rgb{0.0f, 0.0f, 0.0f};
};

struct LogPanel {
  std::string title, x_label, y_label;
  std::vector<LogSeries> series;  ///< at most mjMAXLINE
};

/// Writes the panels side by side into one PNG of width × height px. Throws RenderError /
/// OutputError (render/renderer.h).
void WriteLogLogPlot(const std::string& path, const std::vector<LogPanel>& panels, int width = 1400,
                     int height = 620);

}  // namespace armsim::render
