#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

/// The `armsim render` and `armsim plot` subcommands (and `armsim run --video`), on top of
/// armsim::render. Exit status: 0 ok, 2 bad input (run folder, option), 3 an output could not be
/// written (ffmpeg missing or failed, folder not writable, no OpenGL context).
namespace armsim::apps {

struct RenderCliState {
  CLI::App* render = nullptr;
  CLI::App* plot = nullptr;
  // armsim render
  std::string run_dir;
  std::string out;  ///< default RUN_DIR/video.mp4, or RUN_DIR/still_<T>s.png with --still
  int width = 1280, height = 720;
  double fps = 30.0;
  std::string camera = "front";
  bool orbit = false;
  std::string quality = "fast";
  std::optional<double> still_s;
  std::vector<std::string> compare;
  bool no_hud = false;
  bool quiet = false;
  // armsim plot
  std::string plot_run_dir;
  std::string plot_out;  ///< default RUN_DIR/plots
  int plot_width = 1200, plot_height = 800;
  bool no_paper = false;
};

/// Adds the `render` and `plot` subcommands to `app`, bound to `st` (which must outlive parsing).
void AddRenderCommands(CLI::App& app, RenderCliState& st);

/// After parsing: runs whichever of the two was given and returns its exit status, or
/// std::nullopt when neither was.
std::optional<int> RunRenderCommands(const RenderCliState& st);

/// `armsim run --video`: renders RUN_DIR/video.mp4 with the default options. Returns the exit
/// status (0, 2 or 3) and prints errors on stderr.
int RenderRunVideo(const std::string& run_dir, bool quiet);

}  // namespace armsim::apps
