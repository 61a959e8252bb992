#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>

#include "render/camera.h"
#include "render/frame_readout.h"
#include "render/gl_context.h"
#include "sim/model/mujoco_model.h"
#include "test_util.h"

namespace armsim::render {
namespace {

// the overlay check: ghost and truth coincide to 2 px at 320×240 with ideal sensors (the tracker
// lags the 2 s flexion by < 0.5 cm, ~1.5 px)
constexpr double kGhostTol_px = 2.0;
constexpr double kExactTol_px = 1e-3;  // estimate = truth, at sample times: only rounding
// between samples the true arm interpolates joint angles and the ghost positions: the two differ
// by ~1e-5 m on this motion
constexpr double kBetweenSamplesTol_px = 0.05;
constexpr double kMarkerTol_px = 1.0;  // centroid of a rendered 2.4 cm sphere vs projected centre

RenderOptions Small() {
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  return o;
}

struct Stats {
  double stddev = 0.0;
  std::size_t colours = 0;
};
Stats ImageStats(const std::vector<std::uint8_t>& rgb) {
  double sum = 0.0, sum2 = 0.0;
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const double v = (rgb[i] + rgb[i + 1] + rgb[i + 2]) / 3.0;
    sum += v, sum2 += v * v;
    colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
  }
  const double n = rgb.size() / 3.0, mean = sum / n;
  return {std::sqrt(std::max(0.0, sum2 / n - mean * mean)), colours.size()};
}

double ChangedFraction(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t changed = 0;
  for (std::size_t i = 0; i + 2 < a.size(); i += 3) {
    const int d =
        std::abs(a[i] - b[i]) + std::abs(a[i + 1] - b[i + 1]) + std::abs(a[i + 2] - b[i + 2]);
    changed += d > 30;
  }
  return changed / (a.size() / 3.0);
}

TEST(RendererTest, RendersWithoutADisplay) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);  // test_util.h unsets it
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  RunRenderer r(run, Small());
  EXPECT_NE(r.gl_renderer().find("llvmpipe"), std::string::npos) << r.gl_renderer();
  EXPECT_EQ(r.FrameCount(), 60);  // 2 s at 30 fps
  EXPECT_DOUBLE_EQ(r.FrameTime(30), 1.0);
  EXPECT_EQ(r.RenderFrame(0.5).size(), 320u * 240u * 3u);
}

TEST(RendererTest, FramesAreNotBlankAndChangeOverTime) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  RenderOptions o = Small();
  o.hud = false;  // only the arm may make the frames differ
  RunRenderer r(run, o);
  const std::vector<std::uint8_t> first = r.RenderFrame(r.FrameTime(0));
  const std::vector<std::uint8_t> middle = r.RenderFrame(r.FrameTime(30));  // elbow at 40°
  for (const auto* f : {&first, &middle}) {
    const Stats s = ImageStats(*f);
    EXPECT_GT(s.stddev, 20.0);   // a blank or black frame has ~0
    EXPECT_GT(s.colours, 500u);  // shading, not a flat fill
  }
  EXPECT_GT(ChangedFraction(first, middle), 0.002);  // the forearm moved (≥ ~150 px)
  // the same time renders the same frame
  EXPECT_EQ(r.RenderFrame(r.FrameTime(0)), first);
}

TEST(RendererTest, HighQualityRendersToo) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  RenderOptions o = Small();
  o.quality = Quality::kHigh;
  RunRenderer r(run, o);
  EXPECT_GT(ImageStats(r.RenderFrame(1.0)).stddev, 20.0);
}

TEST(RendererTest, GhostCoincidesWithTruthWhenTheEstimateIsExact) {
  const RunData run = ReadRunFolder(testing::ExactCopyOf(testing::TwoSecondRun(), "exact_2s"));
  for (CameraPreset cam : {CameraPreset::kFront, CameraPreset::kTop}) {
    RenderOptions o = Small();
    o.camera = cam;
    RunRenderer r(run, o);
    // at sample times, and halfway between them
    for (std::size_t i = 0; i + 1 < run.size(); i += 5) {
      for (const double w : {0.0, 0.5}) {
        const double t = (1.0 - w) * run.t_s[i] + w * run.t_s[i + 1];
        const double tol = w == 0.0 ? kExactTol_px : kBetweenSamplesTol_px;
        r.RenderFrame(t);
        const mjvGLCamera c = r.gl_camera();
        const auto truth = ProjectToPixel(c, 320, 240, r.scene().true_wrist_mj());
        const auto ghost = ProjectToPixel(c, 320, 240, r.scene().ghost_wrist_mj(0));
        ASSERT_TRUE(truth && ghost);
        EXPECT_LT((*truth - *ghost).norm(), tol) << CameraPresetName(cam) << " t=" << t;
        const auto te = ProjectToPixel(c, 320, 240, r.scene().true_elbow_mj());
        const auto ge = ProjectToPixel(c, 320, 240, r.scene().ghost_elbow_mj(0));
        ASSERT_TRUE(te && ge);
        EXPECT_LT((*te - *ge).norm(), tol) << CameraPresetName(cam) << " t=" << t;
        // and the wrist is in the picture
        EXPECT_GT(truth->x(), 0.0);
        EXPECT_LT(truth->x(), 320.0);
        EXPECT_GT(truth->y(), 0.0);
        EXPECT_LT(truth->y(), 240.0);
      }
    }
  }
}

TEST(RendererTest, GhostWithinTwoPixelsWithIdealSensors) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  RunRenderer r(run, Small());
  double worst = 0.0;
  for (int k = 0; k < r.FrameCount(); ++k) {
    r.RenderFrame(r.FrameTime(k));
    const auto truth = ProjectToPixel(r.gl_camera(), 320, 240, r.scene().true_wrist_mj());
    const auto ghost = ProjectToPixel(r.gl_camera(), 320, 240, r.scene().ghost_wrist_mj(0));
    ASSERT_TRUE(truth && ghost);
    worst = std::max(worst, (*truth - *ghost).norm());
  }
  EXPECT_LT(worst, kGhostTol_px);
  RecordProperty("worst_wrist_px", std::to_string(worst));
}

TEST(RendererTest, ProjectionMatchesWhatMujocoDraws) {
  // one red sphere off the image centre, up and to the left: a wrong row order or a wrong
  // projection puts its pixels elsewhere
  sim::InstallMujocoErrorHandlers();
  const int w = 320, h = 240;
  OffscreenContext gl(w, h);
  const Eigen::Vector3d marker(0.1, 0.15, 1.12);
  char xml[512];
  std::snprintf(xml, sizeof xml,
                "<mujoco><visual><global offwidth='%d' offheight='%d'/></visual><worldbody>"
                "<geom type='sphere' size='0.012' pos='%g %g %g' rgba='1 0 0 1'/>"
                "</worldbody></mujoco>",
                w, h, marker.x(), marker.y(), marker.z());
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "m.xml", static_cast<int>(std::strlen(xml))), 0);
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml, std::strlen(xml));
  sim::ModelPtr m(mj_loadXML("m.xml", vfs.get(), nullptr, 0));
  mj_deleteVFS(vfs.get());
  ASSERT_TRUE(m);
  sim::DataPtr d = sim::MakeData(m.get());
  mj_forward(m.get(), d.get());
  mjvScene scn;
  mjvOption opt;
  mjrContext con;
  mjv_defaultScene(&scn);
  mjv_defaultOption(&opt);
  mjr_defaultContext(&con);
  mjv_makeScene(m.get(), &scn, 100);
  mjr_makeContext(m.get(), &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  mjvCamera cam = PresetCamera(CameraPreset::kFront, {0, 0, 1.0}, {0, 0, 0}, 0.0);
  mjv_updateScene(m.get(), d.get(), &opt, nullptr, &cam, mjCAT_ALL, &scn);
  const mjrRect vp{0, 0, w, h};
  mjr_render(vp, &scn, &con);
  std::vector<std::uint8_t> rgb;
  ReadFrameTopDown(con, vp, rgb);
  const mjvGLCamera glcam = mjv_averageCamera(scn.camera, scn.camera + 1);
  mjr_freeContext(&con);
  mjv_freeScene(&scn);

  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      if (p[0] > 60 && p[1] < 30 && p[2] < 30) sx += x + 0.5, sy += y + 0.5, ++n;
    }
  ASSERT_GT(n, 3.0) << "marker not drawn";
  const auto proj = ProjectToPixel(glcam, w, h, marker);
  ASSERT_TRUE(proj);
  EXPECT_NEAR(sx / n, proj->x(), kMarkerTol_px);
  EXPECT_NEAR(sy / n, proj->y(), kMarkerTol_px);
  EXPECT_LT(proj->y(), h / 2.0);  // above the look-at point: upper half, rows counted down
}

TEST(RendererTest, BadOptionsAreRefused) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  RenderOptions o = Small();
  o.width = 321;
  EXPECT_THROW(RunRenderer(run, o), OptionError);
  o = Small();
  o.fps = 0.0;
  EXPECT_THROW(RunRenderer(run, o), OptionError);
}

TEST(RendererTest, ScenarioGivesModelAndNoTargetForElbowCycles) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  const ScenarioInfo info = ResolveScenario(run);
  EXPECT_TRUE(info.note.empty()) << info.note;
  EXPECT_NE(info.model_path.find("models/arm.xml"), std::string::npos);
  EXPECT_TRUE(info.target_from_shoulder_m.empty());
}

TEST(RendererTest, WristPathScenarioGivesTheSquare) {
  const RunData run =
      ReadRunFolder(testing::RunFolderFor("tests/render/render_square.yaml", "square"));
  const ScenarioInfo info = ResolveScenario(run);
  ASSERT_GE(info.target_from_shoulder_m.size(), 8u);
  Eigen::Vector3d lo = info.target_from_shoulder_m.front(), hi = lo;
  for (const Eigen::Vector3d& p : info.target_from_shoulder_m)
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // tests/render/render_square.yaml: side 0.20 m centred at (0.33, -0.05, -0.25)
  EXPECT_NEAR(hi.x() - lo.x(), 0.20, 1e-3);
  EXPECT_NEAR(hi.y() - lo.y(), 0.20, 1e-3);
  EXPECT_NEAR(0.5 * (hi.x() + lo.x()), 0.33, 1e-3);
  EXPECT_NEAR(lo.z(), -0.25, 1e-9);
  RunRenderer r(run, Small());
  EXPECT_GT(ImageStats(r.RenderFrame(1.0)).stddev, 20.0);
}

TEST(RendererTest, VideoAndStillEndToEnd) {
  const RunData run = ReadRunFolder(testing::TwoSecondRun());
  const std::string mp4 = (testing::ScratchDir() / "v.mp4").string();
  int calls = 0;
  const VideoReport rep = RenderVideo(run, Small(), mp4, [&](int done, int total) {
    ++calls;
    EXPECT_EQ(total, 60);
    EXPECT_EQ(done, calls);
  });
  EXPECT_EQ(rep.frames, 60);
  EXPECT_EQ(calls, 60);
  EXPECT_GT(std::filesystem::file_size(mp4), 1000u);
  const std::string png = (testing::ScratchDir() / "s.png").string();
  RenderStill(run, Small(), 1.0, png);
  EXPECT_GT(std::filesystem::file_size(png), 1000u);

  // a still has no H.264 limit: an odd size is drawn at that size (the PNG's IHDR says so)
  RenderOptions odd = Small();
  odd.still = true;
  odd.width = 321;
  odd.height = 179;
  EXPECT_NO_THROW(odd.Validate());
  const std::string odd_png = (testing::ScratchDir() / "odd.png").string();
  RenderStill(run, odd, 1.0, odd_png);
  std::ifstream in(odd_png, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  const auto be32 = [&](int at) {
    return (unsigned{head[at]} << 24) | (unsigned{head[at + 1]} << 16) |
           (unsigned{head[at + 2]} << 8) | unsigned{head[at + 3]};
  };
  EXPECT_EQ(be32(16), 321u);
  EXPECT_EQ(be32(20), 179u);
  odd.still = false;  // the same size for a video: refused
  EXPECT_THROW(odd.Validate(), OptionError);
}

}  // namespace
}  // namespace armsim::render
