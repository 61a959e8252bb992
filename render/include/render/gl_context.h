#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

/// The off-screen OpenGL context: Mesa's OSMesa, software rendering, no display or GPU needed
/// (DISPLAY may be unset). MuJoCo then renders into its own framebuffer object
/// (mjr_setBuffer(mjFB_OFFSCREEN)); the OSMesa buffer only has to exist.
namespace armsim::render {

/// Rendering could not start or failed (no OpenGL context, framebuffer incomplete…).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One OSMesa context, current on the creating thread for its lifetime. Only one per thread.
class OffscreenContext {
 public:
  /// Creates an RGBA context with 24-bit depth and 8-bit stencil and makes it current with a
  /// width×height buffer. Throws RenderError.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// "Mesa ... (llvmpipe ...)", for reports.
  std::string Renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armsim::render
