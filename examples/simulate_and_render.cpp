// carom used as a library: load a scene, simulate it, sample it at a frame rate, render one
// frame to PNG and hold the simulation against a measurement.
//
//   simulate_and_render SCENE.json OUT_DIR [MEASURED.csv]
//
// Without MEASURED.csv the program makes its own: the same shot on a bed tilted by 0.6 mrad
// towards +y (an effect the comparison is not told about), seen by a 50 Hz tracker with 1 mm
// noise. It writes OUT_DIR/frame.png (the frame half-way to rest) and prints the comparison's
// RMSE and its one-paragraph summary. Exit code 0 on success, 1 on bad input.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "carom/core/error.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/formats.h"
#include "carom/physics/evolve.h"
#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: %s SCENE.json OUT_DIR [MEASURED.csv]\n", argv[0]);
    return 2;
  }
  try {
    // load and simulate: the exact evolver for the baseline, the general one when effects need it
    const carom::Scene scene = carom::loadScene(argv[1]);
    const carom::Simulation shot = carom::simulate(scene);

    // ball states at 30 frames/s, as a video would show them
    const auto frames = carom::sampleFrames(scene.model, shot, 30.0, scene.frames.until);
    std::printf("simulated %zu events, rest at %.3f s, %zu frames at 30 fps\n", shot.events.size(), shot.restTime,
                frames.size());

    // one frame, half-way to rest, seen from above
    namespace render = carom::render;
    const carom::Frame& frame = frames[frames.size() / 2];
    const render::DrawList dl = render::frameDrawList(scene.model, shot, frame, scene.cueBall);
    const render::Camera cam = render::topDownCamera(scene.model.table, render::TableStyle{}.border(), 800, 420);
    render::Renderer renderer;
    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    render::writePng((out / "frame.png").string(), renderer.render(dl, cam));
    std::printf("frame at t = %.3f s: %s\n", frame.t, (out / "frame.png").string().c_str());

    // the measurement: read, or made from the shot on a tilted bed
    carom::Measurement measured;
    if (argc == 4) {
      measured = carom::readMeasurement(argv[3]);
    } else {
      carom::Model tilted = scene.model;
      carom::applyHiddenEffects(tilted, {carom::parseHiddenEffect("table_slope:slope_y=6e-4")});
      const carom::Simulation truth = carom::simulate(scene, tilted);
      carom::SynthOptions so;
      so.noise = 0.001;
      so.fps = 50.0;
      measured = carom::synthesize(tilted, truth, so);
    }
    carom::checkAgainstScene(measured, scene.model, shot.ids);

    // the comparison, as `carom compare` runs it (clock aligned, scene's own strike)
    const carom::CompareRun run = carom::compareScene(scene, measured);
    std::printf("RMSE %.1f mm over %d samples (noise floor %.1f mm)\n", 1e3 * run.comparison.rmse,
                run.comparison.samples, 1e3 * run.comparison.noiseFloor);
    std::printf("%s\n", run.comparison.summary.c_str());
    return 0;
  } catch (const carom::InputError& e) {
    std::fprintf(stderr, "simulate_and_render: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simulate_and_render: %s\n", e.what());
    return 1;
  }
}
