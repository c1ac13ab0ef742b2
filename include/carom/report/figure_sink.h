// The one door figures leave by. Every report describes its figures without GL (charts as
// plot::Figure or plot::FigureGrid, pictures as draw lists: render/picture.h) and hands them to a
// FigureSink, which writes them: a chart as SVG, and as PNG beside it when carom is built with
// the renderer; a picture as PNG, only with the renderer. The sink owns the one Renderer (a GL
// context, made on the first PNG) that draws every PNG of a run.
//
// This is the only file of the reports that knows whether the renderer is there
// (figure_sink.cpp); the picture builders that measure text with the renderer's font
// (compare_figures.h's paths, empirical_field_map.h) are compiled with it only.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "carom/plot/figure.h"

namespace carom {
namespace render {
struct Picture;
}

// Which files a chart becomes.
enum class ChartFiles {
  SvgAndPng,  // the SVG always, the PNG beside it when the renderer is there
  PngOrSvg,   // the PNG when the renderer is there, else the SVG (the figures of `carom
              // empirical`: thousands of dots with error bars make SVGs of megabytes)
};

class FigureSink {
 public:
  FigureSink();
  ~FigureSink();
  FigureSink(const FigureSink&) = delete;
  FigureSink& operator=(const FigureSink&) = delete;

  // True when carom is built with the renderer: charts get their PNG, pictures are drawn.
  static bool drawsPng();

  // Writes the chart to `svgPath` and/or to the same path with the extension .png, as `files`
  // says, each under a temporary name renamed when complete. Returns the paths written, the
  // SVG first.
  std::vector<std::string> chart(const plot::Figure& fig, const std::string& svgPath,
                                 ChartFiles files = ChartFiles::SvgAndPng);
  std::vector<std::string> chart(const plot::FigureGrid& grid, const std::string& svgPath,
                                 ChartFiles files = ChartFiles::SvgAndPng);

  // Writes the picture as the PNG `pngPath`; false, and nothing written, without the renderer.
  bool picture(const render::Picture& p, const std::string& pngPath);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace carom
