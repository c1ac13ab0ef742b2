// A shot as a numbered PNG sequence (what `carom render` writes): one picture per sampled frame,
// paths growing as the shot goes, drawn on the table or onto video frames (one background
// for all, or one per frame from a numbered file name), or a video frame and the simulation
// side by side. PNGs are encoded on worker threads while the next frame renders.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "carom/physics/evolve.h"
#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/image.h"
#include "carom/render/shot_drawing.h"

namespace carom::render {

// A background name with one printf field (frame_%06d.png) names one image per frame.
bool isFramePattern(const std::string& path);
// The pattern has exactly one field, of the form %d or %0Nd.
bool validFramePattern(const std::string& pattern);
// The name of frame `frame` (counted from 1).
std::string framePatternName(const std::string& pattern, size_t frame);

struct FrameSequenceOptions {
  std::string outDir;                            // frame_000001.png, ... are written here (empty: none)
  std::string background;                        // image or numbered pattern (empty: the table)
  std::shared_ptr<const Image> firstBackground;  // frame 1's background when already read
  bool sideBySide = false;                       // video frame left, simulation right (needs a background)
  int threads = 2;                               // PNG encoder threads
  ShotStyle style;
  std::function<void(size_t written, size_t total)> progress;  // after each frame (may be empty)
  // adds to frame k's draw list before it is rendered (measured tracks, say; may be empty)
  std::function<void(DrawList& dl, const Frame& frame, size_t k)> decorate;
  // receives every finished picture in order (a video encoder, say; may be empty)
  std::function<void(const Image& img)> sink;
};

struct FrameSequenceResult {
  size_t frames = 0;
  int width = 0, height = 0;  // px of each PNG
};

// Renders and writes every frame. Throws InputError naming the background when one does not
// have the camera's image size or cannot be read.
FrameSequenceResult writeFrameSequence(const Model& model, const Simulation& shot, const std::vector<Frame>& frames,
                                       int cueBall, const Camera& cam, const FrameSequenceOptions& opt);

}  // namespace carom::render
