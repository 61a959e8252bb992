#pragma once

#include <array>
#include <string>
#include <vector>

#include "render/run_folder.h"

/// `armsim plot`: PNG plots of a run, drawn with MuJoCo's own 2-D figure renderer (mjr_figure)
/// off-screen — no plotting dependency beyond what rendering already needs.
namespace armsim::render {

struct PlotOptions {
  int width = 1200;   ///< px, 200 … 4096
  int height = 800;   ///< px, 200 … 4096
  bool paper = true;  ///< show the paper's Table 2 beside the run's values
  /// Throws OptionError (render/renderer.h) naming the field.
  void Validate() const;
};

/// One row of the paper's Table 2 (joint position error, cm).
struct Table2Row {
  const char* joint;  ///< "elbow" | "wrist"
  const char* axis;   ///< "x" | "y" | "z" (the paper's G frame = the tracker's NED)
  double mean_cm, std_cm, rms_cm;
};
/// The paper's Table 2: elbow X, Y, Z, then wrist X, Y, Z.
extern const std::array<Table2Row, 6> kPaperTable2;

/// Writes into `out_dir` (created if missing): position_error.png (elbow and wrist error per axis
/// over time), orientation_error.png (per segment over time), table2.png (mean / std / RMS per
/// axis, beside the paper's) and wrist_path.png (the wrist seen from above, true and estimated,
/// with the target path when the scenario has one). Returns the paths written. Throws
/// RunFolderError (metrics.json lacks a position entry), OptionError, RenderError, OutputError.
std::vector<std::string> WritePlots(const RunData& run, const std::string& out_dir,
                                    const PlotOptions& options = {});

}  // namespace armsim::render
