// The frame sequence of `carom render` as the library offers it: one PNG per frame, onto the
// table or onto backgrounds (one per frame from a numbered name), side by side doubling the
// width, and a background of the wrong size refused with its name.
#include <catch2/catch.hpp>

#include <filesystem>

#include "carom/core/error.h"
#include "carom/physics/sample.h"
#include "carom/render/frame_sequence.h"
#include "carom/render/png.h"
#include "fixtures.h"

using namespace carom;
using namespace carom::render;

TEST_CASE("a frame sequence writes one PNG per frame, onto backgrounds when given", "[gl][render]") {
  const Scene sc = test::scene(R"({"table":{"preset":"han2005"},
    "balls":[{"id":"white","pos":[0.6,0.4],"vel":[0.6,0.2]},{"id":"yellow","pos":[1.9,0.95]}],
    "frames":{"fps":10,"until":0.3}})");
  const Simulation shot = test::run(sc);
  const std::vector<Frame> frames = sampleFrames(sc.model, shot, 10.0, 0.3);
  REQUIRE(frames.size() == 4);
  const Camera cam = topDownCamera(sc.model.table, 0.16, 160, 90);
  const auto dir = test::tempDir("frame_sequence");
  FrameSequenceOptions o;
  o.outDir = dir.string();
  const FrameSequenceResult r = writeFrameSequence(sc.model, shot, frames, 0, cam, o);
  CHECK(r.frames == 4);
  CHECK(readImage((dir / "frame_000004.png").string()).width == 160);
  // numbered backgrounds, side by side
  CHECK(isFramePattern("bg_%03d.png"));
  CHECK(validFramePattern("bg_%03d.png"));
  CHECK_FALSE(validFramePattern("bg_%s.png"));
  CHECK(framePatternName("bg_%03d.png", 7) == "bg_007.png");
  for (int k = 1; k <= 4; ++k)
    writePng((dir / framePatternName("bg_%03d.png", size_t(k))).string(), Image(160, 90, 40));
  const auto out = test::tempDir("frame_sequence_sbs");
  o.outDir = out.string();
  o.background = (dir / "bg_%03d.png").string();
  o.sideBySide = true;
  CHECK(writeFrameSequence(sc.model, shot, frames, 0, cam, o).width == 320);
  const Image sbs = readImage((out / "frame_000002.png").string());
  CHECK(sbs.width == 320);
  CHECK(int(sbs.at(5, 5)[0]) == 40);  // the video frame, untouched, on the left
  // a background of another size is refused, naming it
  writePng((dir / "small.png").string(), Image(80, 45, 0));
  o.background = (dir / "small.png").string();
  o.sideBySide = false;
  CHECK_THROWS_AS(writeFrameSequence(sc.model, shot, frames, 0, cam, o), InputError);
}
