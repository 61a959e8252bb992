#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/run_folder.h"
#include "render/scene.h"

/// Rendering a run folder: frames, MP4 videos and PNG stills, all off-screen (OSMesa).
namespace armsim::render {

enum class Quality {
  kFast,  ///< no anti-aliasing, no shadows or reflections: ≥ 60 frames/s at 640×480 on 2 cores
  kHigh,  ///< 4× multisampling, shadows, floor reflection: ~5× slower
};

/// "fast" | "high"; std::nullopt otherwise.
std::optional<Quality> ParseQuality(const std::string& name);

/// Bad render options (a size or rate out of range); what() names the option.
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct RenderOptions {
  int width = 1280;    ///< px, 16 … 4096; even for a video (H.264 yuv420p), any for a still
  int height = 720;    ///< px, as width
  double fps = 30.0;   ///< video frames per second, [1, 240]
  bool still = false;  ///< one PNG frame (RenderStill): no video constraint on the size
  CameraPreset camera = CameraPreset::kFront;
  bool orbit = false;            ///< turn the camera about the scene
  double orbit_period_s = 20.0;  ///< one turn takes this long (video time)
  Quality quality = Quality::kFast;
  bool hud = true;  ///< text, legend and live chart
  SceneStyle style;
  /// Throws OptionError naming the field.
  void Validate() const;
};

/// What the renderer found out about the run's scenario (for the target path and the model).
struct ScenarioInfo {
  std::string model_path;  ///< the MJCF the arm is drawn from
  /// Target path points relative to the shoulder, MuJoCo world axes (the person frame), m;
  /// empty: none.
  std::vector<Eigen::Vector3d> target_from_shoulder_m;
  /// IMU sites moved along their segments by the scenario (imu.*.position_m), m.
  std::optional<double> upper_imu_position_m, fore_imu_position_m;
  std::string note;  ///< non-empty: why the scenario could not be used
};

/// Loads the run's scenario (metrics.json "scenario_file", relative to the working directory as
/// `armsim run` was given it) for its model and target path. When it cannot be read, the default
/// model is used, no target is drawn, and `note` says why.
ScenarioInfo ResolveScenario(const RunData& run);

class Hud;

/// Renders frames of one run with one set of options. Owns the OSMesa context, the MuJoCo
/// model, scene and render context: one RunRenderer per thread at a time.
class RunRenderer {
 public:
  /// Throws OptionError, RunFolderError (run and model disagree), RenderError (no GL context).
  RunRenderer(const RunData& run, const RenderOptions& options);
  ~RunRenderer();
  RunRenderer(const RunRenderer&) = delete;
  RunRenderer& operator=(const RunRenderer&) = delete;

  /// Video frames for the run's duration at options.fps: round(duration · fps), at least 1.
  int FrameCount() const;
  /// Time of frame k: t_s.front() + k / fps.
  double FrameTime(int k) const;

  /// Renders time t and returns its RGB, width·height·3 bytes, top row first. The reference stays
  /// valid until the next call.
  const std::vector<std::uint8_t>& RenderFrame(double t_s);

  /// After RenderFrame: the camera it used (the mono average of the scene's two eyes, as
  /// mjr_render draws with; for ProjectToPixel) and the scene it drew.
  mjvGLCamera gl_camera() const { return mjv_averageCamera(scn_.camera, scn_.camera + 1); }
  const ArmScene& scene() const { return *scene_; }
  const mjvScene& mjv_scene() const { return scn_; }
  const ScenarioInfo& scenario() const { return info_; }
  const RenderOptions& options() const { return opt_; }
  std::string gl_renderer() const;

 private:
  struct Gl;
  const RunData& run_;
  RenderOptions opt_;
  ScenarioInfo info_;
  sim::ModelPtr model_;
  std::unique_ptr<Gl> gl_;
  mjvScene scn_{};
  mjrContext con_{};
  std::unique_ptr<ArmScene> scene_;
  std::unique_ptr<Hud> hud_;
  std::vector<std::uint8_t> rgb_;
};

/// Progress of a long render: frames done of total.
using ProgressFn = std::function<void(int done, int total)>;

struct VideoReport {
  int frames = 0;
  double wall_s = 0.0;    ///< render + encode, end to end
  double render_s = 0.0;  ///< of which scene building, drawing and readback
};

/// Renders the whole run into an MP4 at `path` (H.264, yuv420p). Throws OptionError,
/// RunFolderError, RenderError, OutputError (ffmpeg missing or failed, folder not writable).
VideoReport RenderVideo(const RunData& run, const RenderOptions& options, const std::string& path,
                        const ProgressFn& progress = {});

/// Renders the frame at time t (clamped to the run) into a PNG at `path`. Throws like
/// RenderVideo.
void RenderStill(const RunData& run, const RenderOptions& options, double t_s,
                 const std::string& path);

}  // namespace armsim::render
