// Turns a DrawList and a Camera into an anti-aliased RGB image (OpenGL 3.3 core, offscreen).
//
// Order of drawing: background image, table (cloth, cushions, rails, diamonds), ball shadows,
// lines and markers, balls (depth-tested spheres), nose line... labels and overlays last.
// Table geometry and balls are real 3-D meshes seen through the camera's 3 x 4 projection;
// lines, markers and text are expanded into triangles in pixel space so their widths are in
// pixels whatever the camera. Anti-aliasing: 4x multisampling, resolved before reading back.
#pragma once
#include <memory>

#include "carom/render/camera.h"
#include "carom/render/draw_list.h"
#include "carom/render/gl_context.h"

namespace carom::render {

struct RendererOptions {
  int samples = 4;  // multisampling (1 = off)
  // draw into the OpenGL (3.3 core or newer) context the caller made current on this thread
  // instead of creating an OSMesa one; the caller keeps it current whenever it calls the
  // renderer, its destructor included, and alive until the renderer is destroyed
  bool useCurrentContext = false;
};

class Renderer {
 public:
  // creates its own GL context, or with opt.useCurrentContext uses the caller's
  explicit Renderer(const RendererOptions& opt = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders into `out` (resized to the camera's image size).
  void render(const DrawList& dl, const Camera& cam, Image& out);
  Image render(const DrawList& dl, const Camera& cam);

  const GlContext& context() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace carom::render
