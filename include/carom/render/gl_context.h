// The one class that knows about OSMesa (STYLE §9): a headless OpenGL 3.3 core context.
// Rendering goes to framebuffer objects, so the context's own buffer is a token 16 x 16.
#pragma once
#include <memory>
#include <string>

namespace carom::render {

class GlContext {
 public:
  GlContext();  // creates and makes current; throws std::runtime_error when OSMesa fails
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void makeCurrent();
  const std::string& version() const { return version_; }  // GL_VERSION
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string version_, renderer_;
};

}  // namespace carom::render
