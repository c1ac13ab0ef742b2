// Speed of the renderer: 1280 x 640 frames of the bundled three-cushion shot (table, three
// balls, growing paths and event markers), rendered, encoded as PNG and written, the way
// `carom render` does it: the PNG encoder runs on worker threads beside the renderer.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"

using namespace carom;
using namespace carom::render;

namespace {
struct Fixture {
  Scene sc = loadScene(std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json");
  Simulation shot;
  std::vector<Frame> frames;
  Camera cam;
  ShotStyle style;
  Fixture() {
    shot = simulate(sc);
    frames = sampleFrames(sc.model, shot, 30.0);
    cam = topDownCamera(sc.model.table, style.table.border(), 1280, 640);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

Renderer& renderer() {
  static Renderer r;
  return r;
}
}  // namespace

// draw list and pixels of one frame (a late one: long paths, every marker), read back
static void BM_RenderFrame(benchmark::State& st) {
  Fixture& f = fixture();
  const Frame& fr = f.frames[f.frames.size() * 3 / 4];
  Image img;
  renderer().render(frameDrawList(f.sc.model, f.shot, fr, f.sc.cueBall, f.style), f.cam, img);
  for (auto _ : st) {
    DrawList dl = frameDrawList(f.sc.model, f.shot, fr, f.sc.cueBall, f.style);
    renderer().render(dl, f.cam, img);
    benchmark::DoNotOptimize(img.rgb.data());
  }
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// PNG encoding of that frame on one thread
static void BM_EncodePng(benchmark::State& st) {
  Fixture& f = fixture();
  const Frame& fr = f.frames[f.frames.size() * 3 / 4];
  Image img = renderer().render(frameDrawList(f.sc.model, f.shot, fr, f.sc.cueBall, f.style), f.cam);
  size_t bytes = 0;
  for (auto _ : st) {
    std::vector<uint8_t> png = encodePng(img);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  st.counters["kB"] = double(bytes) / 1024.0;
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond)->UseRealTime();

// end to end: every frame of the shot rendered and written as PNG files (2 encoder threads)
static void BM_RenderShotToPngs(benchmark::State& st) {
  Fixture& f = fixture();
  const auto dir = std::filesystem::temp_directory_path() / "carom_render_bench";
  std::filesystem::create_directories(dir);
  size_t frames = 0;
  for (auto _ : st) {
    PngWriterPool pool(int(st.range(0)), size_t(2 * st.range(0) + 2));
    for (size_t k = 0; k < f.frames.size(); ++k) {
      DrawList dl = frameDrawList(f.sc.model, f.shot, f.frames[k], f.sc.cueBall, f.style);
      Image img = pool.recycled();
      renderer().render(dl, f.cam, img);
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%06zu.png", k + 1);
      pool.submit(dir.string() + name, std::move(img));
    }
    pool.finish();
    frames += f.frames.size();
  }
  std::filesystem::remove_all(dir);
  st.counters["frames_per_s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  st.counters["frames"] = double(f.frames.size());
}
BENCHMARK(BM_RenderShotToPngs)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
