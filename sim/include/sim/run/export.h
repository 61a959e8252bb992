#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

/// `armsim export RUN_DIR --format F`: a run folder in a standard format for other tools
/// (docs/metrics.md, "Exports").
namespace armsim::sim {

enum class ExportFormat {
  kOpenSim,    ///< OpenSim/OpenSense: orientation .sto files (quaternions) and a .mot of angles
  kJsonLines,  ///< each CSV of the folder as JSON Lines: one object per row, keyed by column
  kCsv,        ///< the folder's CSVs as they are
};
/// "opensim" | "json-lines" | "csv"; none for anything else.
std::optional<ExportFormat> ParseExportFormat(const std::string& name);
/// "opensim, json-lines, csv"
const char* ExportFormatList();

struct ExportResult {
  std::vector<std::string> files;  ///< written, in `out_dir`
  std::size_t rows = 0;            ///< timeseries rows exported
};

/// Writes `run_dir` (metrics.json, timeseries.csv, imu_*.csv) in `format` into `out_dir`, all
/// files published together (sim/io/output_folder.h). Throws InputError naming the file and line
/// of a malformed run folder, OutputError when `out_dir` cannot be written.
ExportResult ExportRun(const std::string& run_dir, ExportFormat format, const std::string& out_dir);

/// The rotation from the tracker's world (NED, the person facing south) into OpenSim's ground
/// frame (x the way the person faces, y up, z to the person's right): q_ground =
/// OpenSimGroundFromNed() · q_ned.
Eigen::Quaterniond OpenSimGroundFromNed();

}  // namespace armsim::sim
