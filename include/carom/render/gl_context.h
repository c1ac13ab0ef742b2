// The one class that knows about OSMesa (STYLE §9): a headless OpenGL 3.3 core context, or the
// context a caller made current (AdoptCurrent).
// Rendering goes to framebuffer objects, so the context's own buffer is a token 16 x 16.
#pragma once
#include <memory>
#include <string>

namespace carom::render {

class GlContext {
 public:
  GlContext();  // creates and makes current; throws std::runtime_error when OSMesa fails
  // Tag: wrap the context that is current on this thread (made by the caller: a window toolkit,
  // EGL, the caller's own OSMesa) instead of creating one. It is never made current or destroyed
  // here: the caller keeps it current while carom draws and alive as long as this object.
  struct AdoptCurrent {};
  explicit GlContext(AdoptCurrent);  // throws std::runtime_error when no context is current
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void makeCurrent();                                        // no-op for an adopted context
  bool owned() const;                                        // false for an adopted context
  const std::string& version() const { return version_; }    // GL_VERSION
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string version_, renderer_;
};

}  // namespace carom::render
