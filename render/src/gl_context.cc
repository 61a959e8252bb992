#include "render/gl_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

namespace armsim::render {
namespace {

/// Mesa is opened on the first context, not linked: loading it (with LLVM and Z3 behind it) costs
/// every process ~45 MB of relocated pages, and most commands (run, sweep, track) never render.
/// RTLD_GLOBAL, so that MuJoCo's GL loader finds OSMesaGetProcAddress as if it had been linked.
struct OsMesa {
  decltype(&OSMesaCreateContextExt) create_context_ext;
  decltype(&OSMesaMakeCurrent) make_current;
  decltype(&OSMesaDestroyContext) destroy_context;
  decltype(&glGetString) get_string;
};

const OsMesa& Library() {
  static const OsMesa api = [] {
    void* lib = nullptr;
    std::string why;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
      if ((lib = dlopen(name, RTLD_NOW | RTLD_GLOBAL)) != nullptr) break;
      if (why.empty()) why = dlerror();
    }
    if (lib == nullptr)
      throw RenderError("OSMesa: cannot load libOSMesa.so.8 (install libosmesa6): " + why);
    auto symbol = [&](const char* name) {
      void* f = dlsym(lib, name);
      if (f == nullptr) throw RenderError(std::string("OSMesa: libOSMesa has no ") + name);
      return f;
    };
    OsMesa a;
    a.create_context_ext =
        reinterpret_cast<decltype(a.create_context_ext)>(symbol("OSMesaCreateContextExt"));
    a.make_current = reinterpret_cast<decltype(a.make_current)>(symbol("OSMesaMakeCurrent"));
    a.destroy_context =
        reinterpret_cast<decltype(a.destroy_context)>(symbol("OSMesaDestroyContext"));
    a.get_string = reinterpret_cast<decltype(a.get_string)>(symbol("glGetString"));
    return a;
  }();
  return api;
}

}  // namespace

struct OffscreenContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, width×height
};

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) throw RenderError("OSMesa: frame size must be positive");
  const OsMesa& gl = Library();
  // RGBA, 24-bit depth, 8-bit stencil (MuJoCo's reflections use it), 8-bit accumulation
  impl_->ctx = gl.create_context_ext(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (impl_->ctx == nullptr) throw RenderError("OSMesa: could not create an OpenGL context");
  impl_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  if (!gl.make_current(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    gl.destroy_context(impl_->ctx);
    throw RenderError("OSMesa: could not make the context current");
  }
}

OffscreenContext::~OffscreenContext() {
  if (impl_ && impl_->ctx) Library().destroy_context(impl_->ctx);
}

std::string OffscreenContext::Renderer() const {
  const GLubyte* r = Library().get_string(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "unknown";
}

}  // namespace armsim::render
