// The figure sink: SVG through plot/, PNG through the renderer's figure and picture drawing when
// carom is built with it (CAROM_HAVE_RENDER), one Renderer for every PNG of the sink.
#include "carom/report/figure_sink.h"

#include <filesystem>

#ifdef CAROM_HAVE_RENDER
#include "carom/render/figure_png.h"
#include "carom/render/picture.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#endif

namespace carom {
namespace {
std::string pngPathOf(const std::string& svgPath) {
  return std::filesystem::path(svgPath).replace_extension(".png").string();
}

// the SVG and PNG halves of a chart, in the order of `files`
template <class Chart, class Png>
std::vector<std::string> writeChart(const Chart& chart, const std::string& svgPath, ChartFiles files, Png png) {
  std::vector<std::string> written;
  const bool drawn = FigureSink::drawsPng();
  if (files == ChartFiles::SvgAndPng || (files == ChartFiles::PngOrSvg && !drawn)) {
    plot::writeSvg(chart, svgPath);
    written.push_back(svgPath);
  }
  if (drawn) {
    const std::string pngPath = pngPathOf(svgPath);
    png(chart, pngPath);
    written.push_back(pngPath);
  }
  return written;
}
}  // namespace

struct FigureSink::Impl {
#ifdef CAROM_HAVE_RENDER
  std::unique_ptr<render::Renderer> renderer;  // made on the first PNG
  render::Renderer& r() {
    if (!renderer) renderer = std::make_unique<render::Renderer>();
    return *renderer;
  }
#endif
};

FigureSink::FigureSink() : impl_(std::make_unique<Impl>()) {}
FigureSink::~FigureSink() = default;

bool FigureSink::drawsPng() {
#ifdef CAROM_HAVE_RENDER
  return true;
#else
  return false;
#endif
}

std::vector<std::string> FigureSink::chart(const plot::Figure& fig, const std::string& svgPath, ChartFiles files) {
  return writeChart(fig, svgPath, files, [this](const plot::Figure& f, const std::string& path) {
#ifdef CAROM_HAVE_RENDER
    render::writeFigurePng(impl_->r(), f, path);
#else
    (void)f, (void)path, (void)this;
#endif
  });
}

std::vector<std::string> FigureSink::chart(const plot::FigureGrid& grid, const std::string& svgPath,
                                           ChartFiles files) {
  return writeChart(grid, svgPath, files, [this](const plot::FigureGrid& g, const std::string& path) {
#ifdef CAROM_HAVE_RENDER
    render::writeFigurePng(impl_->r(), g, path);
#else
    (void)g, (void)path, (void)this;
#endif
  });
}

bool FigureSink::picture(const render::Picture& p, const std::string& pngPath) {
#ifdef CAROM_HAVE_RENDER
  render::writePng(pngPath, render::renderPicture(impl_->r(), p));
  return true;
#else
  (void)p, (void)pngPath;
  return false;
#endif
}

}  // namespace carom
