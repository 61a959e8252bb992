#include "render/gl_context.h"

#include <GL/osmesa.h>

namespace armsim::render {

struct OffscreenContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, width×height
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) throw RenderError("OSMesa: frame size must be positive");
  // RGBA, 24-bit depth, 8-bit stencil (MuJoCo's reflections use it), 8-bit accumulation
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (impl_->ctx == nullptr) throw RenderError("OSMesa: could not create an OpenGL context");
  impl_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(impl_->ctx);
    throw RenderError("OSMesa: could not make the context current");
  }
}

OffscreenContext::~OffscreenContext() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

std::string OffscreenContext::Renderer() const {
  const GLubyte* r = glGetString(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "unknown";
}

}  // namespace armsim::render
