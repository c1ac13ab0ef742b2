// The renderer: GL state, the cached table layer, and the drawing order of renderer.h.
//
// Speed on a software rasteriser (llvmpipe) decides the design. Multisampling every frame
// costs more than the rest of the frame together (clearing and resolving four samples per
// pixel), so only the table, which does not change within a sequence, is rendered
// multisampled, once per camera; it is kept resolved and copied under each frame. Everything
// that moves is anti-aliased analytically: balls are ray-cast spheres whose edge coverage
// comes from the ray's distance to the centre, and lines, markers and text fade over their
// outer pixel (overlay.frag). Buffers are kept from frame to frame, so a sequence allocates
// nothing per frame.
#include "carom/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "render/gl.h"
#include "render/overlay_geometry.h"
#include "render/shader.h"
#include "render/table_mesh.h"

namespace carom::render {
namespace {
// towards the key light: above the table, a little towards the upper left of the diagram
const Vec3 kLight = Vec3(-0.30, 0.35, 1.0).normalized();

// clip-space matrix (row-major) from the camera: pixels with the top-left pixel centre at
// (0, 0) to normalised device coordinates; z = 0 (drawing order, not depth, decides)
void clipMatrix(const Camera& cam, float out[16]) {
  const double W = cam.width, H = cam.height;
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.row(0) = (2.0 * cam.P.row(0) + (1.0 - W) * cam.P.row(2)) / W;
  M.row(1) = ((H - 1.0) * cam.P.row(2) - 2.0 * cam.P.row(1)) / H;
  M.row(3) = cam.P.row(2);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = float(M(r, c));
}

float toLinear(float c) { return std::pow(c, 2.2f); }

// everything the table layer depends on, as text (a cache key)
std::string tableKey(const DrawList& dl, const Camera& cam, int samples) {
  std::string k;
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g,", v);
    k += buf;
  };
  auto col = [&](const Rgba& c) { num(c.r), num(c.g), num(c.b), num(c.a); };
  num(cam.width), num(cam.height), num(samples);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) num(cam.P(r, c));
  col(dl.clear);
  std::snprintf(buf, sizeof buf, "%p,", static_cast<const void*>(dl.background.get()));
  k += buf;
  const TableDraw& t = *dl.table;
  const TableStyle& s = t.style;
  num(t.table.length), num(t.table.width), num(t.noseHeight);
  col(s.cloth), col(s.cushion), col(s.rail), col(s.railEdge), col(s.diamond);
  num(s.cushionWidth), num(s.railWidth), num(s.diamondSize);
  return k;
}

// corners of the pixel rectangle that holds the projection of a ball, px
bool ballQuad(const Camera& cam, const BallDraw& b, float q[12]) {
  double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
  for (int k = 0; k < 8; ++k) {
    const Vec3 X(b.p.x() + ((k & 1) ? b.R : -b.R), b.p.y() + ((k & 2) ? b.R : -b.R), b.R + ((k & 4) ? b.R : -b.R));
    const Eigen::Vector3d h = cam.P * X.homogeneous();
    if (!(h.z() > 0)) return false;  // behind the camera
    u0 = std::min(u0, h.x() / h.z()), u1 = std::max(u1, h.x() / h.z());
    v0 = std::min(v0, h.y() / h.z()), v1 = std::max(v1, h.y() / h.z());
  }
  if (u1 < -2 || v1 < -2 || u0 > cam.width + 2 || v0 > cam.height + 2) return false;
  const float a = float(u0 - 2), c = float(u1 + 2), d = float(v0 - 2), e = float(v1 + 2);
  const float pts[12] = {a, d, c, d, c, e, a, d, c, e, a, e};
  std::memcpy(q, pts, sizeof pts);
  return true;
}
}  // namespace

struct Renderer::Impl {
  GlContext ctx;
  RendererOptions opt;
  GLuint tableProg = 0, ballProg = 0, overlayProg = 0;
  GLuint vao = 0, meshVbo = 0, overlayVbo = 0, ballVbo = 0;
  GLsizeiptr overlayCap = 0;
  // the frame (single-sampled), the cached table layer, and the multisampled target it is
  // drawn in
  GLuint fbo = 0, colour = 0, tableFbo = 0, tableColour = 0, msFbo = 0, msColour = 0;
  int fbW = 0, fbH = 0;
  std::string tableLayerKey;
  std::map<int, GLuint> atlasTextures;  // FontAtlas::serial -> texture
  GLuint bgTexture = 0;
  std::shared_ptr<const Image> bgImage;  // held, so its address is never reused
  std::vector<uint8_t> readBuf;
  Camera noCamera;
  OverlayBuilder under{noCamera}, over{noCamera};
  std::vector<OverlayVertex> packed;

  explicit Impl(const RendererOptions& o)
      : ctx(o.useCurrentContext ? GlContext(GlContext::AdoptCurrent{}) : GlContext()), opt(o) {
    tableProg = buildProgram("table");
    ballProg = buildProgram("ball");
    overlayProg = buildProgram("overlay");
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &meshVbo);
    glGenBuffers(1, &overlayVbo);
    glGenBuffers(1, &ballVbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  }

  ~Impl() {
    ctx.makeCurrent();
    for (auto& [k, t] : atlasTextures) glDeleteTextures(1, &t);
    if (bgTexture) glDeleteTextures(1, &bgTexture);
    GLuint bufs[] = {meshVbo, overlayVbo, ballVbo};
    glDeleteBuffers(3, bufs);
    glDeleteVertexArrays(1, &vao);
    releaseTargets();
    glDeleteProgram(tableProg);
    glDeleteProgram(ballProg);
    glDeleteProgram(overlayProg);
  }

  void releaseTargets() {
    GLuint fbs[] = {fbo, tableFbo, msFbo}, rbs[] = {colour, tableColour, msColour};
    for (GLuint f : fbs)
      if (f) glDeleteFramebuffers(1, &f);
    for (GLuint r : rbs)
      if (r) glDeleteRenderbuffers(1, &r);
    fbo = tableFbo = msFbo = colour = tableColour = msColour = 0;
    tableLayerKey.clear();
  }

  static void target(GLuint& fb, GLuint& rb, int samples, int w, int h) {
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    else glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glGenFramebuffers(1, &fb);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("GL framebuffer incomplete");
  }

  void ensureTargets(int w, int h) {
    if (w == fbW && h == fbH) return;
    releaseTargets();
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (w > maxSize || h > maxSize)
      throw std::runtime_error("image " + std::to_string(w) + "x" + std::to_string(h) + " exceeds the GL limit of " +
                               std::to_string(maxSize));
    target(fbo, colour, 1, w, h);
    target(tableFbo, tableColour, 1, w, h);
    fbW = w;
    fbH = h;
  }

  GLuint atlasTexture(const FontAtlas& a) {
    auto it = atlasTextures.find(a.serial);
    if (it != atlasTextures.end()) return it->second;
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, a.width, a.height, 0, GL_RED, GL_UNSIGNED_BYTE, a.alpha.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    atlasTextures[a.serial] = t;
    return t;
  }

  // one upload for all batches of a builder, then one draw per batch
  void drawOverlay(const OverlayBuilder& b, int w, int h, int mode = -1, GLuint tex = 0) {
    const std::vector<OverlayBatch>& batches = b.batches();
    packed.clear();
    for (size_t k = 0; k < b.batchCount(); ++k)
      packed.insert(packed.end(), batches[k].verts.begin(), batches[k].verts.end());
    if (packed.empty()) return;
    glUseProgram(overlayProg);
    glUniform2f(glGetUniformLocation(overlayProg, "uSize"), float(w), float(h));
    glUniform1i(glGetUniformLocation(overlayProg, "uTex"), 0);
    const GLint modeLoc = glGetUniformLocation(overlayProg, "uMode");
    glDisable(GL_CULL_FACE);
    glBindBuffer(GL_ARRAY_BUFFER, overlayVbo);
    const GLsizeiptr bytes = GLsizeiptr(packed.size() * sizeof(OverlayVertex));
    if (bytes > overlayCap) {
      overlayCap = std::max<GLsizeiptr>(2 * overlayCap, bytes);
      glBufferData(GL_ARRAY_BUFFER, overlayCap, nullptr, GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, packed.data());
    const GLsizei stride = sizeof(OverlayVertex);
    auto attrib = [&](GLuint i, GLint n, size_t off) {
      glEnableVertexAttribArray(i);
      glVertexAttribPointer(i, n, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(off));
    };
    attrib(0, 2, offsetof(OverlayVertex, x));
    attrib(1, 2, offsetof(OverlayVertex, s));
    attrib(2, 4, offsetof(OverlayVertex, rgba));
    attrib(3, 3, offsetof(OverlayVertex, dist));
    attrib(4, 2, offsetof(OverlayVertex, edge));
    GLint first = 0;
    for (size_t k = 0; k < b.batchCount(); ++k) {
      const OverlayBatch& bt = batches[k];
      if (bt.verts.empty()) continue;
      if (mode >= 0) {
        glUniform1i(modeLoc, mode);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, tex);
      } else {
        glUniform1i(modeLoc, bt.atlas ? 1 : 0);
        if (bt.atlas) {
          glActiveTexture(GL_TEXTURE0);
          glBindTexture(GL_TEXTURE_2D, atlasTexture(*bt.atlas));
        }
      }
      glDrawArrays(GL_TRIANGLES, first, GLsizei(bt.verts.size()));
      first += GLint(bt.verts.size());
    }
    for (GLuint k = 0; k < 5; ++k) glDisableVertexAttribArray(k);
  }

  void drawBackground(const std::shared_ptr<const Image>& held, int w, int h) {
    const Image& img = *held;
    if (bgImage != held || !bgTexture) {
      if (!bgTexture) glGenTextures(1, &bgTexture);
      glBindTexture(GL_TEXTURE_2D, bgTexture);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_RGB, GL_UNSIGNED_BYTE, img.rgb.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      bgImage = held;
    }
    // a quad over the whole image, pixel edges at -0.5 and size - 0.5
    const float x0 = -0.5f, y0 = -0.5f, x1 = float(w) - 0.5f, y1 = float(h) - 0.5f;
    OverlayBuilder b(noCamera);
    std::vector<OverlayVertex>& v = b.vertices();
    auto put = [&](float x, float y, float s, float t) { v.push_back({x, y, s, t, {1, 1, 1, 1}, 0, 0, 0, 0, 0}); };
    put(x0, y0, 0, 0), put(x1, y0, 1, 0), put(x1, y1, 1, 1);
    put(x0, y0, 0, 0), put(x1, y1, 1, 1), put(x0, y1, 0, 1);
    glDisable(GL_BLEND);
    drawOverlay(b, w, h, 2, bgTexture);
    glEnable(GL_BLEND);
  }

  // which winding faces the camera: a triangle facing up at the table centre
  static GLenum frontFace(const float clip[16], const Vec3& at) {
    auto ndc = [&](const Vec3& p) {
      double v[4];
      for (int r = 0; r < 4; ++r)
        v[r] = clip[4 * r] * p.x() + clip[4 * r + 1] * p.y() + clip[4 * r + 2] * p.z() + clip[4 * r + 3];
      return Vec2(v[0] / v[3], v[1] / v[3]);
    };
    Vec2 a = ndc(at), b = ndc(at + Vec3(0.1, 0, 0)), c = ndc(at + Vec3(0, 0.1, 0));
    double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    return area >= 0 ? GL_CCW : GL_CW;
  }

  void drawTable(const TableDraw& t, const float clip[16]) {
    std::vector<MeshVertex> mesh = tableMesh(t);
    glUseProgram(tableProg);
    glUniformMatrix4fv(glGetUniformLocation(tableProg, "uClip"), 1, GL_TRUE, clip);
    glUniform3f(glGetUniformLocation(tableProg, "uLight"), float(kLight.x()), float(kLight.y()), float(kLight.z()));
    glUniform1f(glGetUniformLocation(tableProg, "uAmbient"), 0.45f);
    glBindBuffer(GL_ARRAY_BUFFER, meshVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.size() * sizeof(MeshVertex)), mesh.data(), GL_STATIC_DRAW);
    const GLsizei stride = sizeof(MeshVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(MeshVertex, pos));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(MeshVertex, normal));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(MeshVertex, colour));
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(mesh.size()));
    for (int k = 0; k < 3; ++k) glDisableVertexAttribArray(GLuint(k));
  }

  // the table (and a background beneath it), multisampled, into tableFbo; once per camera
  void ensureTableLayer(const DrawList& dl, const Camera& cam, int w, int h) {
    const int samples = std::max(1, opt.samples);
    std::string key = tableKey(dl, cam, samples);
    if (key == tableLayerKey) return;
    if (samples > 1 && !msFbo) target(msFbo, msColour, samples, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, samples > 1 ? msFbo : tableFbo);
    glViewport(0, 0, w, h);
    glClearColor(dl.clear.r, dl.clear.g, dl.clear.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (dl.background) drawBackground(dl.background, w, h);
    float clip[16];
    clipMatrix(cam, clip);
    const TableDraw& t = *dl.table;
    glFrontFace(frontFace(clip, Vec3(0.5 * t.table.length, 0.5 * t.table.width, 0)));
    glCullFace(GL_BACK);
    glEnable(GL_CULL_FACE);
    // the table is opaque: no blending, so each sample is written once
    glDisable(GL_BLEND);
    drawTable(t, clip);
    glEnable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    if (samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, msFbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, tableFbo);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      // the multisampled target is only needed again for another camera
      glDeleteFramebuffers(1, &msFbo);
      glDeleteRenderbuffers(1, &msColour);
      msFbo = msColour = 0;
    }
    tableLayerKey = std::move(key);
  }

  void drawBalls(const DrawList& dl, const Camera& cam, int w, int h) {
    // far to near, so nearer balls cover farther ones in perspective
    std::vector<const BallDraw*> order;
    for (const BallDraw& b : dl.balls) order.push_back(&b);
    if (cam.perspective) {
      auto depth = [&](const BallDraw* b) { return cam.P.row(2).dot(Eigen::Vector4d(b->p.x(), b->p.y(), b->R, 1.0)); };
      std::stable_sort(order.begin(), order.end(),
                       [&](const BallDraw* a, const BallDraw* b) { return depth(a) > depth(b); });
    }
    std::vector<float> quads;
    std::vector<const BallDraw*> drawn;
    for (const BallDraw* b : order) {
      float q[12];
      if (!ballQuad(cam, *b, q)) continue;
      quads.insert(quads.end(), q, q + 12);
      drawn.push_back(b);
    }
    if (drawn.empty()) return;
    glUseProgram(ballProg);
    auto loc = [&](const char* n) { return glGetUniformLocation(ballProg, n); };
    glUniform2f(loc("uSize"), float(w), float(h));
    for (int r = 0; r < 3; ++r) {
      const char* names[3] = {"uP0", "uP1", "uP2"};
      glUniform4f(loc(names[r]), float(cam.P(r, 0)), float(cam.P(r, 1)), float(cam.P(r, 2)), float(cam.P(r, 3)));
    }
    glUniform3f(loc("uLight"), float(kLight.x()), float(kLight.y()), float(kLight.z()));
    Rgba bounce = dl.table ? dl.table->style.cloth : Rgba{0.5f, 0.5f, 0.5f, 1};
    glUniform3f(loc("uBounce"), 0.6f * toLinear(bounce.r), 0.6f * toLinear(bounce.g), 0.6f * toLinear(bounce.b));
    glBindBuffer(GL_ARRAY_BUFFER, ballVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(quads.size() * sizeof(float)), quads.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    for (size_t k = 0; k < drawn.size(); ++k) {
      const BallDraw* b = drawn[k];
      Eigen::Matrix3d R = b->q.normalized().toRotationMatrix();
      float rot[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) rot[3 * r + c] = float(R(r, c));
      glUniformMatrix3fv(loc("uRot"), 1, GL_TRUE, rot);
      glUniform3f(loc("uCentre"), float(b->p.x()), float(b->p.y()), float(b->R));
      glUniform1f(loc("uRadius"), float(b->R));
      glUniform4f(loc("uColour"), b->colour.r, b->colour.g, b->colour.b, b->colour.a);
      glUniform4f(loc("uMark"), b->markColour.r, b->markColour.g, b->markColour.b, b->markColour.a);
      glUniform1f(loc("uOutline"), b->outline ? 1.0f : 0.0f);
      glDrawArrays(GL_TRIANGLES, GLint(6 * k), 6);
    }
    glDisableVertexAttribArray(0);
  }

  void render(const DrawList& dl, const Camera& cam, Image& out) {
    ctx.makeCurrent();
    const int w = cam.width, h = cam.height;
    if (w <= 0 || h <= 0) throw std::runtime_error("camera image size must be positive");
    ensureTargets(w, h);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(vao);

    // what does not move: the table layer, copied in; or the ground and a background image
    const bool table = dl.table && dl.table->visible;
    if (table) {
      ensureTableLayer(dl, cam, w, h);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, tableFbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, w, h);
    if (!table) {
      glClearColor(dl.clear.r, dl.clear.g, dl.clear.b, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      if (dl.background) drawBackground(dl.background, w, h);
    }

    // under the balls: nose line, shadows, paths, markers
    under.reset(cam);
    if (dl.table && (dl.table->visible || dl.table->noseOnly)) {
      const TableDraw& t = *dl.table;
      Polyline nose;
      nose.points = {Vec2(0, 0), Vec2(t.table.length, 0), Vec2(t.table.length, t.table.width), Vec2(0, t.table.width),
                     Vec2(0, 0), Vec2(t.table.length, 0)};
      nose.z = t.noseHeight;
      nose.stroke.colour = t.style.noseLine;
      nose.stroke.width = t.style.noseLineWidth;
      under.polyline(nose, false);
    }
    for (const BallDraw& b : dl.balls)
      if (b.shadow) {
        const Vec2 off = -0.35 * b.R * Vec2(kLight.x(), kLight.y()) / kLight.z();
        under.shadow(b.p + off, 0.0005, 1.05 * b.R, 0.55f * b.colour.a);
      }
    for (const Polyline& l : dl.lines) under.polyline(l, true);
    for (const Polyline& l : dl.lines) under.polyline(l, false);
    for (const Marker& m : dl.markers) under.marker(m);
    drawOverlay(under, w, h);

    if (!dl.balls.empty()) drawBalls(dl, cam, w, h);

    // over everything: overlay decorations, labels
    over.reset(cam);
    for (const Polyline& l : dl.overlayLines) over.polyline(l, true);
    for (const Polyline& l : dl.overlayLines) over.polyline(l, false);
    for (const Marker& m : dl.overlayMarkers) over.marker(m);
    for (const Label& l : dl.labels) over.label(l);
    drawOverlay(over, w, h);

    // read back, flip rows (GL's first row is the bottom one)
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glFinish();
    readBuf.resize(size_t(w) * size_t(h) * 3);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, readBuf.data());
    if (out.width != w || out.height != h || out.rgb.size() != readBuf.size()) {
      out.width = w, out.height = h;
      out.rgb.resize(readBuf.size());
    }
    const size_t row = size_t(w) * 3;
    for (int j = 0; j < h; ++j)
      std::memcpy(out.rgb.data() + size_t(j) * row, readBuf.data() + size_t(h - 1 - j) * row, row);
    if (GLenum e = glGetError(); e != GL_NO_ERROR)
      throw std::runtime_error("OpenGL error " + std::to_string(e) + " while rendering");
  }
};

Renderer::Renderer(const RendererOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}
Renderer::~Renderer() = default;

void Renderer::render(const DrawList& dl, const Camera& cam, Image& out) { impl_->render(dl, cam, out); }

Image Renderer::render(const DrawList& dl, const Camera& cam) {
  Image img;
  impl_->render(dl, cam, img);
  return img;
}

const GlContext& Renderer::context() const { return impl_->ctx; }

}  // namespace carom::render
