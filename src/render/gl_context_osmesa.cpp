// OSMesa: a 3.3 core profile context asked for through the attribute list (llvmpipe gives a
// newer core version). Rendering goes to framebuffer objects; the context's own buffer is tiny.
#include "carom/render/gl_context.h"

#include <GL/osmesa.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "render/gl.h"

namespace carom::render {

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(16 * 16 * 4);
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core context");
  makeCurrent();
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return std::string(s ? reinterpret_cast<const char*>(s) : "?");
  };
  version_ = str(GL_VERSION);
  renderer_ = str(GL_RENDERER);
  if (const char* v = std::getenv("CAROM_GL_VERBOSE"); v && *v == '1')
    std::fprintf(stderr, "carom: GL_VERSION %s, GL_RENDERER %s\n", version_.c_str(), renderer_.c_str());
}

GlContext::GlContext(AdoptCurrent) : impl_(std::make_unique<Impl>()) {
  // any current context answers glGetString; none current gives a null string
  const GLubyte* v = glGetString(GL_VERSION);
  const GLubyte* r = glGetString(GL_RENDERER);
  if (!v) throw std::runtime_error("no OpenGL context is current on this thread");
  version_ = reinterpret_cast<const char*>(v);
  renderer_ = r ? reinterpret_cast<const char*>(r) : "?";
}

GlContext::~GlContext() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

bool GlContext::owned() const { return impl_->ctx != nullptr; }

void GlContext::makeCurrent() {
  if (!impl_->ctx) return;  // adopted: the caller keeps its context current
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, 16, 16))
    throw std::runtime_error("OSMesa: cannot make the context current");
}

}  // namespace carom::render
