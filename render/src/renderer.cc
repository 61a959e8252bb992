#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <variant>

#include "render/ffmpeg.h"
#include "render/frame_readout.h"
#include "render/gl_context.h"
#include "render/hud.h"
#include "render/world.h"
#include "sim/io/one_line.h"
#include "sim/motion/motion_builder.h"
#include "sim/run/provenance.h"
#include "sim/scenario/data_paths.h"
#include "sim/scenario/scenario.h"

namespace armsim::render {
namespace fs = std::filesystem;
namespace {

constexpr int kMinSidePx = 16, kMaxSidePx = 4096;
constexpr int kMaxGeoms = 6000;  // model (~15) + ghosts + trails (≤ 150 segments each) + target
constexpr int kTargetPoints = 400;
constexpr double kTargetTurn_rad = 0.10;  // merge target segments turning less than this

/// Drops points of a closed polyline where it runs straight on: a point stays when the direction
/// since the last kept point and the direction to the next point differ by more than `turn_rad`.
std::vector<Eigen::Vector3d> SimplifyClosedPath(const std::vector<Eigen::Vector3d>& pts,
                                                double turn_rad) {
  if (pts.size() < 4) return pts;
  std::vector<Eigen::Vector3d> out{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector3d& next = pts[(i + 1) % pts.size()];
    const Eigen::Vector3d a = (pts[i] - out.back()).normalized();
    const Eigen::Vector3d b = (next - pts[i]).normalized();
    if (std::acos(std::clamp(a.dot(b), -1.0, 1.0)) > turn_rad) out.push_back(pts[i]);
  }
  return out;
}

int FontScaleFor(int height) {
  if (height < 300) return mjFONTSCALE_50;
  if (height < 600) return mjFONTSCALE_100;
  if (height < 900) return mjFONTSCALE_150;
  if (height < 1300) return mjFONTSCALE_200;
  return mjFONTSCALE_250;
}

}  // namespace

std::optional<Quality> ParseQuality(const std::string& name) {
  if (name == "fast") return Quality::kFast;
  if (name == "high") return Quality::kHigh;
  return std::nullopt;
}

void RenderOptions::Validate() const {
  const auto side = [this](int v, const char* name) {
    if (v < kMinSidePx || v > kMaxSidePx)
      throw OptionError(std::string(name) + " must be within 16 … 4096 px, not " +
                        std::to_string(v));
    if (v % 2 != 0 && !still)  // a PNG still has no such limit
      throw OptionError(std::string(name) + " must be even for a video (H.264 yuv420p), not " +
                        std::to_string(v));
  };
  side(width, "--width");
  side(height, "--height");
  // below 1 frame a second the encoder refuses the stream (its time base): an option error
  if (!(fps >= 1.0 && fps <= 240.0))
    throw OptionError("--fps must be within [1, 240], not " + sim::FormatNumber(fps, "%.6g"));
  if (!(orbit_period_s > 0.0)) throw OptionError("orbit_period_s must be positive");
  if (!(style.trail_s >= 0.0)) throw OptionError("style.trail_s must be ≥ 0");
  if (style.ghost_rgba.empty()) throw OptionError("style.ghost_rgba must not be empty");
}

ScenarioInfo ResolveScenario(const RunData& run) {
  ScenarioInfo info;
  info.model_path = sim::DefaultModelPath();
  // the scenario as it was run (every --set applied), from the folder it was in, wherever we
  // are; a folder of an older armsim records only the file's name as given
  const nlohmann::json& m = run.metrics;
  const bool recorded = m.contains("scenario_source") && m.contains("scenario_dir");
  if (!recorded && run.scenario_file.empty()) {
    info.note = run.dir + "/metrics.json names no scenario_file";
    return info;
  }
  if (!recorded && !fs::is_regular_file(run.scenario_file)) {
    info.note = "scenario file " + run.scenario_file +
                " not found from here (run armsim render from where the run was made)";
    return info;
  }
  try {
    const sim::Scenario sc = recorded ? sim::RecordedScenario(m, run.dir + "/metrics.json")
                                      : sim::LoadScenario(run.scenario_file);
    info.model_path = sc.model;
    info.upper_imu_position_m = sc.upper.position_m;
    info.fore_imu_position_m = sc.fore.position_m;
    if (const auto* path = std::get_if<sim::WristPathMotionSpec>(&sc.motion)) {
      const double length = sim::SquarePathLength(*path);
      // person frame = MuJoCo axes from the shoulder; the shoulder is placed by the scene
      // sampled finely, then straight runs merged (fewer geoms to draw)
      std::vector<Eigen::Vector3d> fine;
      for (int i = 0; i < kTargetPoints; ++i)
        fine.push_back(sim::SquarePathPoint(*path, length * i / kTargetPoints));
      info.target_from_shoulder_m = SimplifyClosedPath(fine, kTargetTurn_rad);
    }
  } catch (const std::exception& e) {
    info.note = std::string("scenario not usable: ") + e.what();
    info.target_from_shoulder_m.clear();
  }
  return info;
}

struct RunRenderer::Gl {
  explicit Gl(int w, int h) : ctx(w, h) {}
  OffscreenContext ctx;
};

RunRenderer::RunRenderer(const RunData& run, const RenderOptions& options)
    : run_(run), opt_(options) {
  opt_.Validate();
  if (run.size() == 0) throw RunFolderError(run.dir + "/timeseries.csv: no samples");
  info_ = ResolveScenario(run);
  try {
    model_ = sim::LoadModel(info_.model_path);
  } catch (const std::runtime_error& e) {
    throw RunFolderError(std::string("model: ") + e.what());
  }
  mjModel* m = model_.get();
  // an IMU moved along its segment (imu.*.position_m): its site and its box, as in the run
  const auto move_imu = [m](const char* site, const char* box, const std::optional<double>& x) {
    if (!x) return;
    const int s = mj_name2id(m, mjOBJ_SITE, site), g = mj_name2id(m, mjOBJ_GEOM, box);
    if (s >= 0) m->site_pos[3 * s] = *x;
    if (g >= 0) m->geom_pos[3 * g] = *x;
  };
  move_imu("imu_upper", "imu_upper_box", info_.upper_imu_position_m);
  move_imu("imu_fore", "imu_fore_box", info_.fore_imu_position_m);
  // the off-screen buffer must hold the frame, or rows beyond it stay blank silently
  m->vis.global.offwidth = opt_.width;
  m->vis.global.offheight = opt_.height;
  m->vis.quality.offsamples = opt_.quality == Quality::kHigh ? 4 : 0;

  gl_ = std::make_unique<Gl>(opt_.width, opt_.height);
  mjv_defaultScene(&scn_);
  mjv_makeScene(m, &scn_, kMaxGeoms);
  mjr_defaultContext(&con_);
  mjr_makeContext(m, &con_, FontScaleFor(opt_.height));
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN)
    throw RenderError("OSMesa: MuJoCo's off-screen framebuffer is not available");
  if (con_.offWidth < opt_.width || con_.offHeight < opt_.height)
    throw RenderError("OSMesa: off-screen buffer smaller than the frame");

  try {
    scene_ = std::make_unique<ArmScene>(m, run, info_.target_from_shoulder_m, opt_.style);
  } catch (const RunFolderError&) {
    throw;
  } catch (const std::runtime_error& e) {  // a model without the arm's named parts
    throw RunFolderError(info_.model_path + ": " + e.what());
  }
  hud_ = std::make_unique<Hud>(run, opt_.style, !info_.target_from_shoulder_m.empty());
}

RunRenderer::~RunRenderer() {
  // the GL objects go while the OSMesa context is still current
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
}

std::string RunRenderer::gl_renderer() const { return gl_->ctx.Renderer(); }

int RunRenderer::FrameCount() const {
  return std::max(1, static_cast<int>(std::lround(run_.duration_s() * opt_.fps)));
}

double RunRenderer::FrameTime(int k) const { return run_.t_s.front() + k / opt_.fps; }

const std::vector<std::uint8_t>& RunRenderer::RenderFrame(double t_s) {
  t_s = std::clamp(t_s, run_.t_s.front(), run_.t_s.back());
  const SamplePoint p = LocateTime(run_.t_s, t_s);
  const ArmState truth = StateAt(run_.truth, p);
  const Eigen::Vector3d follow =
      MjPointFromNed(scene_->shoulder_mj(), 0.5 * (truth.elbow_m + truth.wrist_m));
  const double orbit_deg = opt_.orbit ? 360.0 * (t_s - run_.t_s.front()) / opt_.orbit_period_s : 0;
  mjvCamera cam = PresetCamera(opt_.camera, scene_->shoulder_mj(), follow, orbit_deg);

  scene_->Build(t_s, &cam, &scn_);
  const bool high = opt_.quality == Quality::kHigh;
  scn_.flags[mjRND_SHADOW] = high;
  scn_.flags[mjRND_REFLECTION] = high;
  scn_.flags[mjRND_SKYBOX] = 0;

  const mjrRect viewport{0, 0, opt_.width, opt_.height};
  mjr_render(viewport, &scn_, &con_);
  if (opt_.hud) hud_->Draw(viewport, t_s, con_);
  ReadFrameTopDown(con_, viewport, rgb_);
  return rgb_;
}

VideoReport RenderVideo(const RunData& run, const RenderOptions& options, const std::string& path,
                        const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  RunRenderer r(run, options);
  const H264Settings h264 =
      options.quality == Quality::kHigh ? H264Settings{"medium", 18} : H264Settings{"veryfast", 23};
  VideoEncoder enc(path, options.width, options.height, options.fps, h264);
  VideoReport report;
  const int n = r.FrameCount();
  double render_s = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto a = std::chrono::steady_clock::now();
    const std::vector<std::uint8_t>& rgb = r.RenderFrame(r.FrameTime(k));
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    enc.AddFrame(rgb.data());
    if (progress) progress(k + 1, n);
  }
  enc.Finish();
  report.frames = n;
  report.render_s = render_s;
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

void RenderStill(const RunData& run, const RenderOptions& options, double t_s,
                 const std::string& path) {
  RunRenderer r(run, options);
  const std::vector<std::uint8_t>& rgb = r.RenderFrame(t_s);
  WritePng(path, rgb.data(), options.width, options.height);
}

}  // namespace armsim::render
