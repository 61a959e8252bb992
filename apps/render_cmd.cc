#include "render_cmd.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "exit_codes.h"
#include "render/ffmpeg.h"
#include "render/gl_context.h"
#include "render/plot.h"
#include "render/renderer.h"
#include "render/run_folder.h"

namespace armsim::apps {
namespace {

namespace fs = std::filesystem;

/// Progress on stderr: a rewritten line on a terminal, a line per 10 % otherwise (CI logs).
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}
  void operator()(int done, int total) {
    if (quiet_) return;
    const int pct = static_cast<int>(100.0 * done / total);
    if (tty_) {
      std::fprintf(stderr, "\rarmsim render: frame %d/%d (%d%%)", done, total, pct);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (pct / 10 > last_decile_ || done == total) {
      last_decile_ = pct / 10;
      std::fprintf(stderr, "armsim render: frame %d/%d (%d%%)\n", done, total, pct);
    }
  }

 private:
  bool quiet_, tty_;
  int last_decile_ = 0;
};

/// Runs `body`, turning the library's exceptions into one line on stderr and an exit status.
template <typename F>
int Guarded(const char* cmd, F&& body) {
  try {
    return body();
  } catch (const render::RunFolderError& e) {
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kBadInput;
  } catch (const render::OptionError& e) {
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kBadInput;
  } catch (const render::OutputError& e) {
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kOutputFailed;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kOutputFailed;
  } catch (const std::exception& e) {
    // MuJoCo errors (thrown by sim's handler) while drawing: not the user's input
    std::fprintf(stderr, "armsim %s: error: %s\n", cmd, e.what());
    return kOutputFailed;
  }
}

render::RenderOptions OptionsFrom(const RenderCliState& st) {
  render::RenderOptions o;
  o.width = st.width;
  o.height = st.height;
  o.fps = st.fps;
  o.camera = render::ParseCameraPreset(st.camera).value_or(render::CameraPreset::kFront);
  o.orbit = st.orbit;
  o.quality = render::ParseQuality(st.quality).value_or(render::Quality::kFast);
  o.hud = !st.no_hud;
  o.still = st.still_s.has_value();
  o.Validate();
  return o;
}

void PrintNote(const char* cmd, const render::RunData& run, bool quiet) {
  if (quiet) return;
  const render::ScenarioInfo info = render::ResolveScenario(run);
  if (!info.note.empty())
    std::fprintf(stderr, "armsim %s: note: %s; drawing without a target path\n", cmd,
                 info.note.c_str());
}

int Render(const RenderCliState& st) {
  const render::RenderOptions o = OptionsFrom(st);
  render::RunData run = render::ReadRunFolder(st.run_dir);
  for (const std::string& other : st.compare) render::AddComparison(run, other);
  PrintNote("render", run, st.quiet);

  if (st.still_s) {
    const double t = *st.still_s;
    if (!(t >= 0.0 && t <= run.duration_s() + 1e-9)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "--still %g: outside the run, which lasts %.3f s", t,
                    run.duration_s());
      throw render::OptionError(buf);
    }
    char name[64];
    std::snprintf(name, sizeof name, "still_%.2fs.png", t);
    const std::string out = st.out.empty() ? (fs::path(st.run_dir) / name).string() : st.out;
    render::RenderStill(run, o, run.t_s.front() + t, out);
    std::printf("wrote %s (%dx%d, t = %.2f s, camera %s)\n", out.c_str(), o.width, o.height, t,
                render::CameraPresetName(o.camera));
    return kOk;
  }

  const std::string out = st.out.empty() ? (fs::path(st.run_dir) / "video.mp4").string() : st.out;
  Progress progress(st.quiet);
  const render::VideoReport rep =
      render::RenderVideo(run, o, out, [&](int done, int total) { progress(done, total); });
  std::printf("wrote %s (%d frames, %dx%d at %g fps, %.2f s of video, camera %s%s, %s) in %.2f s\n",
              out.c_str(), rep.frames, o.width, o.height, o.fps, rep.frames / o.fps,
              render::CameraPresetName(o.camera), o.orbit ? " orbiting" : "", st.quality.c_str(),
              rep.wall_s);
  return kOk;
}

int Plot(const RenderCliState& st) {
  render::PlotOptions o;
  o.width = st.plot_width;
  o.height = st.plot_height;
  o.paper = !st.no_paper;
  o.Validate();
  const render::RunData run = render::ReadRunFolder(st.plot_run_dir);
  PrintNote("plot", run, false);
  const std::string out =
      st.plot_out.empty() ? (fs::path(st.plot_run_dir) / "plots").string() : st.plot_out;
  const std::vector<std::string> files = render::WritePlots(run, out, o);
  for (const std::string& f : files) std::printf("wrote %s\n", f.c_str());
  return kOk;
}

}  // namespace

void AddRenderCommands(CLI::App& app, RenderCliState& st) {
  st.render = app.add_subcommand(
      "render",
      "Render a run folder off-screen: an MP4 (H.264) of the true arm with the tracker's estimate "
      "as a translucent ghost, trails, target path, errors and a live error chart; or one PNG "
      "frame with --still");
  CLI::App* r = st.render;
  r->add_option("run_dir", st.run_dir, "Run folder written by `armsim run`")->required();
  r->add_option("-o,--out", st.out,
                "Output file (default: RUN_DIR/video.mp4, or RUN_DIR/still_<T>s.png with --still)");
  r->add_option("--width", st.width, "Frame width in px, even")->capture_default_str();
  r->add_option("--height", st.height, "Frame height in px, even")->capture_default_str();
  r->add_option("--fps", st.fps, "Video frames per second")->capture_default_str();
  r->add_option("--camera", st.camera, "Camera preset")
      ->check(CLI::IsMember({"front", "side", "top", "follow"}))
      ->capture_default_str();
  r->add_flag("--orbit", st.orbit, "Turn the camera about the scene (one turn per 20 s)");
  r->add_option("--quality", st.quality,
                "fast: no anti-aliasing or shadows; high: 4x multisampling, shadows, reflections")
      ->check(CLI::IsMember({"fast", "high"}))
      ->capture_default_str();
  r->add_option("--still", st.still_s,
                "Write only the frame at T seconds from the start, as PNG (use with -o frame.png)");
  r->add_option("--compare", st.compare,
                "Another run folder of the same motion: its estimate becomes a further ghost "
                "(repeatable)");
  r->add_flag("--no-hud", st.no_hud, "No text, legend or chart over the picture");
  r->add_flag("-q,--quiet", st.quiet, "No progress on stderr");

  st.plot = app.add_subcommand(
      "plot",
      "Write PNG plots of a run folder: position error per axis, orientation error per segment, "
      "the paper's Table 2, and the wrist path from above");
  CLI::App* p = st.plot;
  p->add_option("run_dir", st.plot_run_dir, "Run folder written by `armsim run`")->required();
  p->add_option("-o,--out", st.plot_out, "Folder for the PNGs (default: RUN_DIR/plots)");
  p->add_option("--width", st.plot_width, "Image width in px")->capture_default_str();
  p->add_option("--height", st.plot_height, "Image height in px")->capture_default_str();
  p->add_flag("--no-paper", st.no_paper, "Leave the paper's Table 2 values out");
}

std::optional<int> RunRenderCommands(const RenderCliState& st) {
  if (st.render && st.render->parsed()) return Guarded("render", [&] { return Render(st); });
  if (st.plot && st.plot->parsed()) return Guarded("plot", [&] { return Plot(st); });
  return std::nullopt;
}

int RenderRunVideo(const std::string& run_dir, bool quiet) {
  RenderCliState st;
  st.run_dir = run_dir;
  st.quiet = quiet;
  return Guarded("run --video", [&] { return Render(st); });
}

}  // namespace armsim::apps
