#include "carom/render/frame_sequence.h"

#include <cctype>
#include <cstdio>

#include "carom/core/error.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"

namespace carom::render {

bool isFramePattern(const std::string& path) { return path.find('%') != std::string::npos; }

bool validFramePattern(const std::string& p) {
  const size_t a = p.find('%');
  if (a == std::string::npos) return false;
  size_t b = a + 1;
  while (b < p.size() && std::isdigit(static_cast<unsigned char>(p[b]))) ++b;
  return b < p.size() && p[b] == 'd' && p.find('%', b) == std::string::npos;
}

std::string framePatternName(const std::string& pattern, size_t frame) {
  char buf[4096];
  std::snprintf(buf, sizeof buf, pattern.c_str(), int(frame));
  return buf;
}

FrameSequenceResult writeFrameSequence(const Model& model, const Simulation& shot, const std::vector<Frame>& frames,
                                       int cueBall, const Camera& cam, const FrameSequenceOptions& opt) {
  const std::string& bgPath = opt.background;
  const bool numbered = isFramePattern(bgPath);
  std::shared_ptr<const Image> bg = opt.firstBackground;
  auto loadBackground = [&](size_t frame) {
    bg = std::make_shared<const Image>(readImage(numbered ? framePatternName(bgPath, frame) : bgPath));
  };
  if (!bgPath.empty() && !bg) loadBackground(1);
  if (opt.sideBySide && !bg) throw InputError("--side-by-side", "needs a background image");

  Renderer r;
  PngWriterPool pool(opt.threads, size_t(2 * opt.threads + 2));
  Image sim, last;
  FrameSequenceResult res;
  res.width = opt.sideBySide ? 2 * cam.width : cam.width;
  res.height = cam.height;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (numbered && k > 0) loadBackground(k + 1);
    DrawList dl = frameDrawList(model, shot, frames[k], cueBall, opt.style);
    if (opt.decorate) opt.decorate(dl, frames[k], k);
    Image img = opt.outDir.empty() ? std::move(last) : pool.recycled();
    if (bg) {
      if (bg->width != cam.width || bg->height != cam.height)
        throw InputError(numbered ? framePatternName(bgPath, k + 1) : bgPath,
                         "the background is " + std::to_string(bg->width) + "x" + std::to_string(bg->height) +
                             ", the camera's image " + std::to_string(cam.width) + "x" + std::to_string(cam.height));
      if (opt.sideBySide) {
        // left: the video frame as it is; right: the simulation seen by the same camera
        r.render(dl, cam, sim);
        if (img.width != 2 * cam.width || img.height != cam.height) img = Image(2 * cam.width, cam.height);
        blit(*bg, img, 0, 0);
        blit(sim, img, cam.width, 0);
      } else {
        // the simulated balls, paths and nose line drawn onto the video frame
        dl.background = bg;
        dl.table->visible = false;
        dl.table->noseOnly = true;
        r.render(dl, cam, img);
      }
    } else {
      r.render(dl, cam, img);
    }
    if (opt.sink) opt.sink(img);
    if (opt.outDir.empty()) {
      last = std::move(img);
      if (opt.progress) opt.progress(k + 1, frames.size());
      continue;
    }
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06zu.png", k + 1);
    pool.submit(opt.outDir + name, std::move(img));
    if (opt.progress) opt.progress(pool.written(), frames.size());
  }
  pool.finish();
  res.frames = frames.size();
  return res;
}

}  // namespace carom::render
