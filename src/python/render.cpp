// Rendering a shot to pixels (frame, diagram, contact sheet) as the CLI's render, diagram and
// sheet commands draw them, returned as (height, width, 3) uint8 arrays; PNG encoding.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "python/bindings.h"
#ifdef CAROM_HAVE_RENDER
#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/contact_sheet.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"
#endif

namespace carom::python {
namespace {
#ifdef CAROM_HAVE_RENDER
using namespace carom::render;

// one GL context for the process, created on first use and never torn down (the GIL
// serialises its users; destroying a context during interpreter exit is not safe)
Renderer& renderer() {
  static Renderer* r = new Renderer;
  return *r;
}

py::array_t<uint8_t> toArray(const Image& img) {
  py::array_t<uint8_t> a({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(3)});
  std::memcpy(a.mutable_data(), img.rgb.data(), img.rgb.size());
  return a;
}

Image fromArray(const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
    throw InputError("image", "expected an (height, width, 3) or (height, width, 4) uint8 array");
  const int h = int(a.shape(0)), w = int(a.shape(1)), c = int(a.shape(2));
  Image img(w, h);
  const uint8_t* src = a.data();
  for (size_t k = 0; k < size_t(w) * size_t(h); ++k)
    for (int j = 0; j < 3; ++j) img.rgb[3 * k + size_t(j)] = src[size_t(c) * k + size_t(j)];
  return img;
}

// --labels of the CLI: which event markers carry text
void applyLabels(const std::string& v, ShotStyle& st) {
  if (v == "none") st.cushionLabels = false, st.timeLabels = false;
  else if (v == "diamonds") st.cushionLabels = true, st.timeLabels = false;
  else if (v == "time") st.cushionLabels = false, st.timeLabels = true;
  else if (v == "both") st.cushionLabels = true, st.timeLabels = true;
  else throw InputError("labels", "expected none, diamonds, time or both, got \"" + v + "\"");
}

py::array_t<uint8_t> diagram(const SimulationHandle& h, int width, const std::string& caption,
                             const std::string& labels) {
  if (width < 64 || width > 16384) throw InputError("width", "expected 64 to 16384 pixels");
  ShotStyle st;
  applyLabels(labels, st);
  return toArray(shotDiagram(renderer(), h.scene->model, *h.shot, h.scene->cueBall, width, caption, st));
}

py::array_t<uint8_t> sheet(const SimulationHandle& h, int cols, int rows, int tileWidth, bool events, bool phases,
                           const std::string& labels) {
  if (cols < 1 || rows < 1 || cols * rows > 400) throw InputError("grid", "1 to 400 tiles");
  if (phases && !events) throw InputError("phases", "needs events=True (tiles at events)");
  if (tileWidth < 32 || tileWidth > 8192) throw InputError("tile_width", "expected 32 to 8192 pixels");
  SheetOptions so;
  so.cols = cols;
  so.rows = rows;
  so.tileWidth = tileWidth;
  so.eventTimed = events;
  so.phaseEvents = phases;
  applyLabels(labels, so.style);
  return toArray(contactSheet(renderer(), h.scene->model, *h.shot, h.scene->cueBall, so));
}

// one frame of `carom render` (its styles for the image height): the shot at shot time t. The
// balls' markings turn frame by frame: with fps > 0 as in a render at that rate (t is taken to
// the nearest frame), else in one stretch from the strike.
py::array_t<uint8_t> frame(const SimulationHandle& h, double t, double fps, int width, int height,
                           const std::string& camera, const std::string& labels) {
  if (width < 16 || height < 16 || width > 16384 || height > 16384)
    throw InputError("size", "expected 16 to 16384 pixels each way");
  const Model& model = h.scene->model;
  Camera cam;
  if (camera == "top") cam = topDownCamera(model.table, TableStyle{}.border(), width, height);
  else if (camera == "persp") cam = perspectiveCamera(model.table, width, height);
  else throw InputError("camera", "expected top or persp, got \"" + camera + "\"");
  ShotStyle st;
  st.labelSize = std::max(12.0f, float(cam.height) / 42.0f);
  st.markerSize = std::max(9.0f, float(cam.height) / 52.0f);
  st.pathWidth = std::max(2.0f, float(cam.height) / 250.0f);
  applyLabels(labels, st);
  if (!(t >= 0.0) || !std::isfinite(t)) throw InputError("t", "expected a time from the strike on, s");
  if (!(fps >= 0.0) || !std::isfinite(fps)) throw InputError("fps", "expected a positive frame rate");
  std::vector<Frame> frames;
  if (fps > 0.0) {
    const double k = std::round(t * fps);
    frames = sampleFrames(model, *h.shot, fps, k / fps);
  } else {
    frames = sampleFrames(model, *h.shot, t > 0.0 ? 1.0 / t : 1.0, t);
  }
  Frame f = frames.back();
  if (fps <= 0.0) f.t = t;
  return toArray(renderer().render(frameDrawList(model, *h.shot, f, h.scene->cueBall, st), cam));
}
#else
[[noreturn]] void noRenderer() {
  throw InputError("render", "carom was built without the renderer (OSMesa missing): no images");
}
#endif
}  // namespace

void bindRender(py::module_& m) {
#ifdef CAROM_HAVE_RENDER
  m.def("render_diagram", &diagram, py::arg("sim"), py::arg("width"), py::arg("caption"), py::arg("labels"));
  m.def("render_sheet", &sheet, py::arg("sim"), py::arg("cols"), py::arg("rows"), py::arg("tile_width"),
        py::arg("events"), py::arg("phases"), py::arg("labels"));
  m.def("render_frame", &frame, py::arg("sim"), py::arg("t"), py::arg("fps"), py::arg("width"), py::arg("height"),
        py::arg("camera"), py::arg("labels"));
  m.def("shot_caption", [](const SimulationHandle& h, const std::string& scenePath) {
    return shotCaption(scenePath, h.scene->model, *h.shot, h.scene->cueBall);
  });
  m.def("encode_png", [](const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& a) {
    const std::vector<uint8_t> bytes = encodePng(fromArray(a));
    return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  });
  m.def("write_png",
        [](const std::string& path, const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& a) {
          writePng(path, fromArray(a));
        });
#else
  for (const char* name : {"render_diagram", "render_sheet", "render_frame", "shot_caption", "encode_png", "write_png"})
    m.def(name, [](py::args, py::kwargs) { noRenderer(); });
#endif
}

}  // namespace carom::python
