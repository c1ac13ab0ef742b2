// The renderer: GL state, meshes and the drawing order of renderer.h.
#include "carom/render/renderer.h"

#include <algorithm>
#include <cmath>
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
}  // namespace

struct Renderer::Impl {
  GlContext ctx;
  RendererOptions opt;
  GLuint tableProg = 0, ballProg = 0, overlayProg = 0;
  GLuint vao = 0, meshVbo = 0, overlayVbo = 0, sphereVbo = 0, sphereIbo = 0;
  GLsizei sphereCount = 0;
  GLuint msFbo = 0, msColour = 0, fbo = 0, colour = 0;
  int fbW = 0, fbH = 0;
  std::map<int, GLuint> atlasTextures;  // FontAtlas::serial -> texture
  GLuint bgTexture = 0;
  std::shared_ptr<const Image> bgImage;  // held, so its address is never reused
  std::vector<uint8_t> readBuf;

  explicit Impl(const RendererOptions& o) : opt(o) {
    tableProg = buildProgram("table");
    ballProg = buildProgram("ball");
    overlayProg = buildProgram("overlay");
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &meshVbo);
    glGenBuffers(1, &overlayVbo);
    buildSphere();
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  }

  ~Impl() {
    ctx.makeCurrent();
    for (auto& [k, t] : atlasTextures) glDeleteTextures(1, &t);
    if (bgTexture) glDeleteTextures(1, &bgTexture);
    GLuint bufs[] = {meshVbo, overlayVbo, sphereVbo, sphereIbo};
    glDeleteBuffers(4, bufs);
    glDeleteVertexArrays(1, &vao);
    releaseTargets();
    glDeleteProgram(tableProg);
    glDeleteProgram(ballProg);
    glDeleteProgram(overlayProg);
  }

  // the unit sphere, counter-clockwise seen from outside
  void buildSphere() {
    const int nl = 32, nm = 64;
    std::vector<float> v;
    for (int i = 0; i <= nl; ++i) {
      double th = M_PI * i / nl;
      for (int j = 0; j <= nm; ++j) {
        double ph = 2 * M_PI * j / nm;
        v.push_back(float(std::sin(th) * std::cos(ph)));
        v.push_back(float(std::sin(th) * std::sin(ph)));
        v.push_back(float(std::cos(th)));
      }
    }
    std::vector<unsigned> idx;
    auto at = [&](int i, int j) { return unsigned(i * (nm + 1) + j); };
    for (int i = 0; i < nl; ++i)
      for (int j = 0; j < nm; ++j) {
        unsigned a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
        if (i > 0) idx.insert(idx.end(), {a, b, c});
        if (i + 1 < nl) idx.insert(idx.end(), {a, c, d});
      }
    glGenBuffers(1, &sphereVbo);
    glGenBuffers(1, &sphereIbo);
    glBindBuffer(GL_ARRAY_BUFFER, sphereVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphereIbo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(unsigned)), idx.data(),
                 GL_STATIC_DRAW);
    sphereCount = GLsizei(idx.size());
  }

  void releaseTargets() {
    if (msFbo) glDeleteFramebuffers(1, &msFbo), glDeleteRenderbuffers(1, &msColour);
    if (fbo) glDeleteFramebuffers(1, &fbo), glDeleteRenderbuffers(1, &colour);
    msFbo = fbo = msColour = colour = 0;
  }

  void ensureTargets(int w, int h) {
    if (w == fbW && h == fbH) return;
    releaseTargets();
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (w > maxSize || h > maxSize)
      throw std::runtime_error("image " + std::to_string(w) + "x" + std::to_string(h) +
                               " exceeds the GL limit of " + std::to_string(maxSize));
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    if (opt.samples > 1) {
      glGenRenderbuffers(1, &msColour);
      glBindRenderbuffer(GL_RENDERBUFFER, msColour);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, opt.samples, GL_RGBA8, w, h);
      glGenFramebuffers(1, &msFbo);
      glBindFramebuffer(GL_FRAMEBUFFER, msFbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColour);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("GL framebuffer incomplete");
    fbW = w;
    fbH = h;
  }

  GLuint atlasTexture(const FontAtlas& a) {
    auto it = atlasTextures.find(a.serial);
    if (it != atlasTextures.end()) return it->second;
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, a.width, a.height, 0, GL_RED, GL_UNSIGNED_BYTE,
                 a.alpha.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    atlasTextures[a.serial] = t;
    return t;
  }

  void drawOverlay(const std::vector<OverlayBatch>& batches, int w, int h) {
    glUseProgram(overlayProg);
    glUniform2f(glGetUniformLocation(overlayProg, "uSize"), float(w), float(h));
    glUniform1i(glGetUniformLocation(overlayProg, "uTex"), 0);
    const GLint mode = glGetUniformLocation(overlayProg, "uMode");
    glDisable(GL_CULL_FACE);
    glBindBuffer(GL_ARRAY_BUFFER, overlayVbo);
    const GLsizei stride = sizeof(OverlayVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, x));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, s));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, rgba));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, dist));
    for (const OverlayBatch& b : batches) {
      if (b.verts.empty()) continue;
      glUniform1i(mode, b.atlas ? 1 : 0);
      if (b.atlas) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, atlasTexture(*b.atlas));
      }
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(b.verts.size() * sizeof(OverlayVertex)),
                   b.verts.data(), GL_STREAM_DRAW);
      glDrawArrays(GL_TRIANGLES, 0, GLsizei(b.verts.size()));
    }
    for (int k = 0; k < 4; ++k) glDisableVertexAttribArray(GLuint(k));
  }

  void drawBackground(const std::shared_ptr<const Image>& held, int w, int h) {
    const Image& img = *held;
    if (bgImage != held || !bgTexture) {
      if (!bgTexture) glGenTextures(1, &bgTexture);
      glBindTexture(GL_TEXTURE_2D, bgTexture);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                   img.rgb.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      bgImage = held;
    }
    // a quad over the whole image, pixel edges at -0.5 and size - 0.5
    const float x0 = -0.5f, y0 = -0.5f, x1 = float(w) - 0.5f, y1 = float(h) - 0.5f;
    OverlayBatch b;
    auto put = [&](float x, float y, float s, float t) {
      b.verts.push_back({x, y, s, t, {1, 1, 1, 1}, 0, 0, 0});
    };
    put(x0, y0, 0, 0), put(x1, y0, 1, 0), put(x1, y1, 1, 1);
    put(x0, y0, 0, 0), put(x1, y1, 1, 1), put(x0, y1, 0, 1);
    glUseProgram(overlayProg);
    glUniform1i(glGetUniformLocation(overlayProg, "uMode"), 2);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, bgTexture);
    std::vector<OverlayBatch> one(1);
    one[0] = std::move(b);
    // drawOverlay sets the mode per batch; draw this one by hand
    glUniform2f(glGetUniformLocation(overlayProg, "uSize"), float(w), float(h));
    glUniform1i(glGetUniformLocation(overlayProg, "uTex"), 0);
    glBindBuffer(GL_ARRAY_BUFFER, overlayVbo);
    const GLsizei stride = sizeof(OverlayVertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, x));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, s));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, rgba));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, (void*)offsetof(OverlayVertex, dist));
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(one[0].verts.size() * sizeof(OverlayVertex)),
                 one[0].verts.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(one[0].verts.size()));
    for (int k = 0; k < 4; ++k) glDisableVertexAttribArray(GLuint(k));
  }

  // which winding faces the camera: a triangle facing up at the table centre
  GLenum frontFace(const Camera& cam, const float clip[16], const Vec3& at) {
    auto ndc = [&](const Vec3& p) {
      double v[4];
      for (int r = 0; r < 4; ++r)
        v[r] = clip[4 * r] * p.x() + clip[4 * r + 1] * p.y() + clip[4 * r + 2] * p.z() + clip[4 * r + 3];
      return Vec2(v[0] / v[3], v[1] / v[3]);
    };
    (void)cam;
    Vec2 a = ndc(at), b = ndc(at + Vec3(0.1, 0, 0)), c = ndc(at + Vec3(0, 0.1, 0));
    double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    return area >= 0 ? GL_CCW : GL_CW;
  }

  void drawTable(const TableDraw& t, const float clip[16]) {
    std::vector<MeshVertex> mesh = tableMesh(t);
    glUseProgram(tableProg);
    glUniformMatrix4fv(glGetUniformLocation(tableProg, "uClip"), 1, GL_TRUE, clip);
    glUniform3f(glGetUniformLocation(tableProg, "uLight"), float(kLight.x()), float(kLight.y()),
                float(kLight.z()));
    glUniform1f(glGetUniformLocation(tableProg, "uAmbient"), 0.45f);
    glBindBuffer(GL_ARRAY_BUFFER, meshVbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.size() * sizeof(MeshVertex)), mesh.data(),
                 GL_STREAM_DRAW);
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

  void drawBalls(const DrawList& dl, const Camera& cam, const float clip[16]) {
    // far to near, so nearer balls cover farther ones in perspective
    std::vector<const BallDraw*> order;
    for (const BallDraw& b : dl.balls) order.push_back(&b);
    if (cam.perspective) {
      auto depth = [&](const BallDraw* b) {
        return cam.P.row(2).dot(Eigen::Vector4d(b->p.x(), b->p.y(), b->R, 1.0));
      };
      std::stable_sort(order.begin(), order.end(),
                       [&](const BallDraw* a, const BallDraw* b) { return depth(a) > depth(b); });
    }
    glUseProgram(ballProg);
    auto loc = [&](const char* n) { return glGetUniformLocation(ballProg, n); };
    glUniformMatrix4fv(loc("uClip"), 1, GL_TRUE, clip);
    const Eigen::Vector4d eye = cam.eye();
    glUniform4f(loc("uEye"), float(eye(0)), float(eye(1)), float(eye(2)), float(eye(3)));
    glUniform3f(loc("uLight"), float(kLight.x()), float(kLight.y()), float(kLight.z()));
    Rgba bounce = dl.table ? dl.table->style.cloth : Rgba{0.5f, 0.5f, 0.5f, 1};
    glUniform3f(loc("uBounce"), 0.6f * toLinear(bounce.r), 0.6f * toLinear(bounce.g),
                0.6f * toLinear(bounce.b));
    glBindBuffer(GL_ARRAY_BUFFER, sphereVbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphereIbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    for (const BallDraw* b : order) {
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
      glDrawElements(GL_TRIANGLES, sphereCount, GL_UNSIGNED_INT, nullptr);
    }
    glDisableVertexAttribArray(0);
  }

  void render(const DrawList& dl, const Camera& cam, Image& out) {
    ctx.makeCurrent();
    const int w = cam.width, h = cam.height;
    if (w <= 0 || h <= 0) throw std::runtime_error("camera image size must be positive");
    ensureTargets(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, msFbo ? msFbo : fbo);
    glViewport(0, 0, w, h);
    glClearColor(dl.clear.r, dl.clear.g, dl.clear.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(vao);

    float clip[16];
    clipMatrix(cam, clip);
    Vec3 centre = Vec3::Zero();
    if (dl.table) centre = Vec3(0.5 * dl.table->table.length, 0.5 * dl.table->table.width, 0);
    glFrontFace(frontFace(cam, clip, centre));
    glCullFace(GL_BACK);

    if (dl.background) drawBackground(dl.background, w, h);
    if (dl.table && dl.table->visible) {
      glEnable(GL_CULL_FACE);
      drawTable(*dl.table, clip);
    }

    // under the balls: nose line, shadows, paths, markers
    OverlayBuilder under(cam);
    if (dl.table && (dl.table->visible || dl.table->noseOnly)) {
      const TableDraw& t = *dl.table;
      Polyline nose;
      nose.points = {Vec2(0, 0), Vec2(t.table.length, 0), Vec2(t.table.length, t.table.width),
                     Vec2(0, t.table.width), Vec2(0, 0), Vec2(t.table.length, 0)};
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
    drawOverlay(under.batches(), w, h);

    if (!dl.balls.empty()) {
      glEnable(GL_CULL_FACE);
      drawBalls(dl, cam, clip);
      glDisable(GL_CULL_FACE);
    }

    // over everything: overlay decorations, labels
    OverlayBuilder over(cam);
    for (const Polyline& l : dl.overlayLines) over.polyline(l, true);
    for (const Polyline& l : dl.overlayLines) over.polyline(l, false);
    for (const Marker& m : dl.overlayMarkers) over.marker(m);
    for (const Label& l : dl.labels) over.label(l);
    drawOverlay(over.batches(), w, h);

    // resolve the samples, read back, flip rows (GL's first row is the bottom one)
    if (msFbo) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, msFbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glFinish();
    readBuf.resize(size_t(w) * size_t(h) * 3);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, readBuf.data());
    if (out.width != w || out.height != h) out = Image(w, h);
    const size_t row = size_t(w) * 3;
    for (int j = 0; j < h; ++j)
      std::memcpy(out.rgb.data() + size_t(j) * row, readBuf.data() + size_t(h - 1 - j) * row, row);
    if (GLenum e = glGetError(); e != GL_NO_ERROR)
      throw std::runtime_error("OpenGL error " + std::to_string(e) + " while rendering");
  }
};

Renderer::Renderer(const RendererOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}
Renderer::~Renderer() = default;

void Renderer::render(const DrawList& dl, const Camera& cam, Image& out) {
  impl_->render(dl, cam, out);
}

Image Renderer::render(const DrawList& dl, const Camera& cam) {
  Image img;
  impl_->render(dl, cam, img);
  return img;
}

const GlContext& Renderer::context() const { return impl_->ctx; }

}  // namespace carom::render
