#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "render/ffmpeg.h"
#include "render/figure.h"
#include "render/frame_readout.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "render/theme.h"
#include "sim/model/mujoco_model.h"

/// A 2-D drawing surface for PNG figures (armsim plot, armsim allan): an OSMesa context with a
/// model-less MuJoCo render context for mjr_figure and text, saved through render/ffmpeg.h.
namespace armsim::render {

/// A light 2-D canvas: OSMesa + a model-less MuJoCo render context (fonts only).
class Canvas {
 public:
  /// `samples`: multisampling of the off-screen buffer (MuJoCo's default 4 smooths the lines;
  /// 0 makes the context ~0.15 s faster to create and each page's readout cheaper, for callers
  /// that draw many pages and whose lines are one colour over flat fills).
  Canvas(int width, int height, int samples = 4)
      : width_(width), height_(height), gl_(width, height) {
    sim::InstallMujocoErrorHandlers();
    // mjr_makeContext wants a model: the smallest one, with an off-screen buffer of our size
    char xml[320];
    std::snprintf(xml, sizeof xml,
                  "<mujoco><visual><global offwidth=\"%d\" offheight=\"%d\"/><quality "
                  "offsamples=\"%d\" shadowsize=\"0\"/></visual></mujoco>",
                  width, height, samples);
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const std::size_t n = std::char_traits<char>::length(xml);
    if (mj_makeEmptyFileVFS(vfs.get(), "canvas.xml", static_cast<int>(n)) != 0)
      throw RenderError("MuJoCo: cannot make the plot canvas model");
    std::copy(xml, xml + n, static_cast<char*>(vfs->filedata[vfs->nfile - 1]));
    char err[500] = "";
    model_.reset(mj_loadXML("canvas.xml", vfs.get(), err, sizeof err));
    mj_deleteVFS(vfs.get());
    if (!model_) throw RenderError(std::string("MuJoCo: plot canvas model: ") + err);
    mjr_defaultContext(&con_);
    mjr_makeContext(model_.get(), &con_, height >= 700 ? mjFONTSCALE_150 : mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    if (con_.currentBuffer != mjFB_OFFSCREEN)
      throw RenderError("OSMesa: MuJoCo's off-screen framebuffer is not available");
  }
  ~Canvas() { mjr_freeContext(&con_); }

  const mjrContext& con() const { return con_; }
  int width() const { return width_; }
  int height() const { return height_; }
  mjrRect full() const { return {0, 0, width_, height_}; }

  void Clear() { mjr_rectangle(full(), 1.0f, 1.0f, 1.0f, 1.0f); }

  /// Text centred in r (pixels from the bottom left), on a background (alpha 0: none).
  void Label(const mjrRect& r, const std::string& text, const std::array<float, 4>& bg,
             const Rgb& ink = kInk, int font = mjFONT_NORMAL) {
    if (bg[3] <= 0.0f) {
      // mjr_label always paints its rectangle: paint it in white, the page colour
      mjr_label(r, font, text.c_str(), 1, 1, 1, 1, ink[0], ink[1], ink[2], &con_);
    } else {
      mjr_label(r, font, text.c_str(), bg[0], bg[1], bg[2], bg[3], ink[0], ink[1], ink[2], &con_);
    }
  }

  void Save(const std::string& path) {
    Read(rgb_);
    WritePng(path, rgb_.data(), width_, height_);
  }

  /// The page as RGB rows from the top (as WritePng takes them).
  void Read(std::vector<std::uint8_t>& rgb) { ReadFrameTopDown(con_, full(), rgb); }

 private:
  int width_, height_;
  OffscreenContext gl_;
  sim::ModelPtr model_;
  mjrContext con_{};
  std::vector<std::uint8_t> rgb_;
};

inline void LightTheme(mjvFigure& f) {
  const float legend[4] = {1.0f, 1.0f, 1.0f, 0.85f};
  for (int i = 0; i < 3; ++i) f.figurergba[i] = kPage[i], f.panergba[i] = kPane[i];
  f.figurergba[3] = f.panergba[3] = 1.0f;
  for (int i = 0; i < 4; ++i) f.legendrgba[i] = legend[i];
  for (int i = 0; i < 3; ++i) f.textrgb[i] = kInk[i], f.gridrgb[i] = kGrid[i];
  f.gridwidth = 1.0f;
  f.linewidth = 2.0f;
  f.flg_legend = 1;
  f.flg_ticklabel[0] = 1;
  f.flg_ticklabel[1] = 1;
  f.gridsize[0] = 7;
  f.gridsize[1] = 5;
  f.flg_extend = 1;
  CopyLabel(f.minwidth, "-0.000");
}

}  // namespace armsim::render
