// carom render SCENE.json [--out DIR] [--video shot.mp4] [--fps N] [--size WxH]
//   [--camera top|persp|CAMERA.json] [--background IMG] [--side-by-side] [--labels ...]
//   [--measured FILE [--measured-offset S]]
// carom diagram SCENE.json -o shot.png [--width PX] [--labels ...]
// carom sheet SCENE.json -o sheet.png [--grid 4x3] [--tile-width PX] [--events [--phases]] [--labels ...]
// (compiled only when the renderer is built)
#ifdef CAROM_HAVE_RENDER
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/diagnose/align.h"
#include "carom/diagnose/noise.h"
#include "carom/io/input_limits.h"
#include "carom/io/scene_json.h"
#include "carom/io/simulate_scene.h"
#include "carom/measure/formats.h"
#include "carom/physics/sample.h"
#include "carom/render/camera.h"
#include "carom/render/contact_sheet.h"
#include "carom/render/frame_sequence.h"
#include "carom/render/png.h"
#include "carom/render/renderer.h"
#include "carom/render/shot_drawing.h"
#include "cli/commands.h"

namespace carom::cli {
namespace {
using namespace carom::render;

// "1280x640" -> (1280, 640); throws InputError naming the flag
std::pair<int, int> parsePair(const std::string& s, const char* flag,
                              const char* form = "WxH with positive integers (e.g. 1280x640)") {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X') || a <= 0 || b <= 0 ||
      a > 16384 || b > 16384)
    throw InputError(flag, std::string("expected ") + form + ", got \"" + s + "\"");
  return {a, b};
}

// --labels: which event markers carry text
void applyLabels(const std::string& v, ShotStyle& st) {
  if (v == "none") st.cushionLabels = false, st.timeLabels = false;
  else if (v == "diamonds") st.cushionLabels = true, st.timeLabels = false;
  else if (v == "time") st.cushionLabels = false, st.timeLabels = true;
  else if (v == "both") st.cushionLabels = true, st.timeLabels = true;
  else throw InputError("--labels", "expected none, diamonds, time or both, got \"" + v + "\"");
}
const char* kLabelsHelp =
    "text at the event markers: diamonds (the cue ball's cushion contacts in diamonds, "
    "default), time (s after the strike, at every impact), both, or none";

// diagram and sheet write PNG only: a name that says otherwise is refused, not silently ignored
void requirePng(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png") throw InputError("-o", "writes PNG images only: give a .png file name (got \"" + path + "\")");
}

// the stderr progress line: overwritten in place on a terminal, every 10 % otherwise
class Progress {
 public:
  explicit Progress(size_t total) : total_(total), tty_(isatty(2)), start_(clock::now()) {}
  void update(size_t done) {
    const double el = std::chrono::duration<double>(clock::now() - start_).count();
    const bool last = done == total_;
    if (tty_) {
      if (!last && el - lastShown_ < 0.25) return;
    } else {
      if (!last && done * 10 / total_ == lastDecile_) return;
      lastDecile_ = done * 10 / total_;
    }
    lastShown_ = el;
    std::fprintf(stderr, "%scarom render: %zu/%zu frames, %.1f frames/s%s", tty_ ? "\r" : "", done, total_,
                 el > 0 ? double(done) / el : 0.0, tty_ && !last ? "" : "\n");
    std::fflush(stderr);
  }
  double seconds() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  size_t total_;
  bool tty_;
  clock::time_point start_;
  double lastShown_ = -1;
  size_t lastDecile_ = 0;
};

// ---- render ---------------------------------------------------------------------------------
struct RenderOptions {
  std::string scene, out, size, camera = "top", background, labels = "diamonds";
  std::string video, measured;
  double measuredOffset = NAN;
  double fps = 30.0;
  int threads = 2;
  bool sideBySide = false;
};

// frames piped into ffmpeg as raw RGB, encoded as H.264 into a temporary file that is renamed
// when ffmpeg has finished without error. The temporary is registered for removal on an
// interrupt, and an interrupt first stops ffmpeg (which would otherwise finish the file when its
// input closes), atomic_file.h.
class VideoPipe {
 public:
  VideoPipe(const std::string& path, int w, int h, double fps) : path_(path), tmp_(tempName(path)) {
    if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0)
      throw InputError("--video",
                       "ffmpeg not found on PATH: install it (scripts/setup.sh does, Debian package "
                       "ffmpeg) or write PNG frames with --out");
    // yuv420p (what players expect) needs even sizes: pad by one pixel when odd
    std::string quoted = "'";
    for (char c : tmp_.path().string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    quoted += "'";
    char cmd[4096];
    std::snprintf(cmd, sizeof cmd,
                  "exec ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s %dx%d -r %.6g -i - "
                  "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -movflags +faststart -f mp4 %s",
                  w, h, fps, quoted.c_str());
    // a failing ffmpeg closes the pipe: the write must then fail with a message, not kill carom
    std::signal(SIGPIPE, SIG_IGN);
    // popen, with the child's id kept (the shell execs ffmpeg, so the id is ffmpeg's)
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw InputError("--video", "cannot start ffmpeg");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[0], 0);  // dup2 clears close-on-exec on the copy
      ::execl("/bin/sh", "sh", "-c", cmd, static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[0]);
    if (pid_ < 0) {
      ::close(fds[1]);
      throw InputError("--video", "cannot start ffmpeg");
    }
    pipe_ = ::fdopen(fds[1], "w");
    const pid_t child = pid_;
    stop_.emplace([child] {
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
    });
  }
  ~VideoPipe() {
    if (pipe_) {
      wait();
      std::error_code ec;
      std::filesystem::remove(tmp_.path(), ec);
    }
  }
  void write(const Image& img) {
    if (std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe_) != img.rgb.size())
      throw InputError(path_, "ffmpeg stopped taking frames");
  }
  void finish() {
    const int rc = wait();
    std::error_code ec;
    if (rc != 0) {
      std::filesystem::remove(tmp_.path(), ec);
      throw InputError(path_, "ffmpeg failed to encode the video (exit " + std::to_string(rc) + ")");
    }
    tmp_.renameTo(path_, ec);
    if (ec) {
      std::filesystem::remove(tmp_.path(), ec);
      throw InputError(path_, "cannot write: " + ec.message());
    }
  }

 private:
  static std::string tempName(const std::string& path) {
    const std::filesystem::path p(path);
    return (p.parent_path() / (".tmp-" + std::to_string(getpid()) + "-" + p.filename().string())).string();
  }
  // closes the pipe and waits for ffmpeg: its wait status, as pclose gives it
  int wait() {
    std::fclose(pipe_);
    pipe_ = nullptr;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    stop_.reset();
    return status;
  }
  std::string path_;
  TemporaryPath tmp_;
  pid_t pid_ = -1;
  FILE* pipe_ = nullptr;
  std::optional<InterruptHook> stop_;  // stops ffmpeg on an interrupt
};

// the measurement drawn beside the simulation, and the measurement time of the strike
struct MeasuredOverlay {
  Measurement m;
  double offset = 0.0;
};
std::optional<MeasuredOverlay> loadOverlay(const RenderOptions& o, const Scene& sc, const Simulation& shot) {
  if (o.measured.empty()) return std::nullopt;
  ReadOptions ro;
  ro.tableLength = sc.model.table.length;
  ro.tableWidth = sc.model.table.width;
  MeasuredOverlay ov;
  ov.m = readMeasurement(o.measured, ro);
  checkAgainstScene(ov.m, sc.model, sc.initial.ids);
  if (ov.m.sampleCount() == 0) throw InputError(o.measured, "no usable samples");
  if (std::isfinite(o.measuredOffset)) {
    ov.offset = o.measuredOffset;
  } else {
    // as compare does: the strike found in the data, refined against the simulation
    const StrikeEstimate st = estimateStrike(ov.m, sc.initial.ids, estimateNoise(ov.m).sigma);
    ov.offset = st.found ? st.t : ov.m.t0();
    if (sc.strike) ov.offset = alignTime(sc.model, shot, ov.m, sc.strike->ball, ov.offset);
  }
  return ov;
}

int runRender(const RenderOptions& o) {
  Scene sc = loadScene(o.scene);
  const double zBall = sc.model.ball.R;
  const TableStyle style;

  // the camera; a camera file may name the background, and a background fixes the image
  // size of the top and perspective cameras unless --size is given
  Camera cam;
  const bool sizeGiven = !o.size.empty();
  auto [w, h] = sizeGiven ? parsePair(o.size, "--size") : std::pair<int, int>{1280, 640};
  const bool fileCamera = o.camera != "top" && o.camera != "persp";
  if (fileCamera) {
    cam = loadCamera(o.camera, sc.model.table, zBall);
    if (sizeGiven && (cam.width != w || cam.height != h))
      throw InputError("--size",
                       "conflicts with image_size in " + o.camera + " (the corner pixels belong to that size)");
  }
  const std::string bgPath = !o.background.empty() ? o.background : cam.background;
  if (isFramePattern(bgPath) && !validFramePattern(bgPath))
    throw InputError("--background", "a numbered name takes one %d field (e.g. frame_%06d.png)");
  if (o.sideBySide && bgPath.empty())
    throw InputError("--side-by-side", "needs a background image (--background or the camera file)");
  // one background for every frame, or one per frame from a numbered pattern: the first sets
  // the image size
  std::shared_ptr<const Image> bg;
  if (!bgPath.empty())
    bg = std::make_shared<const Image>(readImage(isFramePattern(bgPath) ? framePatternName(bgPath, 1) : bgPath));
  if (bg && !sizeGiven && !fileCamera) w = bg->width, h = bg->height;
  if (o.camera == "top") cam = topDownCamera(sc.model.table, style.border(), w, h);
  if (o.camera == "persp") cam = perspectiveCamera(sc.model.table, w, h);

  // the shot, its frames counted before any is drawn, the measurement beside it
  if (o.out.empty() && o.video.empty()) throw UsageError("render needs --out DIR (PNG frames) or --video FILE.mp4");
  if (!o.video.empty() && std::filesystem::path(o.video).extension() != ".mp4")
    throw InputError("--video", "expected a .mp4 file name (H.264 through ffmpeg), got \"" + o.video + "\"");
  Simulation shot = simulate(sc);
  const double until = sc.frames.until > 0.0 ? sc.frames.until : shot.restTime - shot.startTime();
  checkFrameBudget(o.fps, until, 1.0, kInputLimits.renderFrames, "frames", "--fps");
  const std::optional<MeasuredOverlay> overlay = loadOverlay(o, sc, shot);
  std::vector<Frame> frames = sampleFrames(sc.model, shot, o.fps, sc.frames.until);
  if (frames.empty()) throw InputError(o.scene, "the shot produced no frames");

  std::unique_ptr<VideoPipe> video;
  if (!o.video.empty())
    video = std::make_unique<VideoPipe>(o.video, o.sideBySide ? 2 * cam.width : cam.width, cam.height, o.fps);
  // the frames' folder appears whole, or not at all
  std::optional<StagedFolder> outDir;
  if (!o.out.empty()) {
    outDir.emplace(o.out);
    writeFileAtomic(outDir->str() + "/camera.json", [&](std::ostream& s) { writeCameraJson(s, cam, zBall); });
  }

  Progress progress(frames.size());
  FrameSequenceOptions fo;
  fo.outDir = outDir ? outDir->str() : "";
  fo.background = bgPath;
  fo.firstBackground = bg;
  fo.sideBySide = o.sideBySide;
  fo.threads = o.threads;
  fo.style.labelSize = std::max(12.0f, float(cam.height) / 42.0f);
  fo.style.markerSize = std::max(9.0f, float(cam.height) / 52.0f);
  fo.style.pathWidth = std::max(2.0f, float(cam.height) / 250.0f);
  applyLabels(o.labels, fo.style);
  fo.progress = [&](size_t written, size_t) { progress.update(written); };
  if (overlay)
    fo.decorate = [&](DrawList& dl, const Frame& f, size_t) {
      addMeasuredTracks(dl, overlay->m, shot.ids, f.t - shot.startTime() + overlay->offset, zBall, fo.style);
    };
  if (video) fo.sink = [&](const Image& img) { video->write(img); };
  writeFrameSequence(sc.model, shot, frames, sc.cueBall, cam, fo);
  if (video) video->finish();
  if (outDir) outDir->commit();
  progress.update(frames.size());
  const int outW = o.sideBySide ? 2 * cam.width : cam.width;
  if (!o.out.empty())
    std::printf("wrote %zu frames (%dx%d, %g fps, %s camera) and camera.json to %s in %.2f s\n", frames.size(), outW,
                cam.height, o.fps, cam.kind.c_str(), o.out.c_str(), progress.seconds());
  if (video)
    std::printf("wrote %s (%zu frames, %dx%d, %g fps, H.264)\n", o.video.c_str(), frames.size(), outW, cam.height,
                o.fps);
  return 0;
}

// ---- diagram --------------------------------------------------------------------------------
struct DiagramOptions {
  std::string scene, out, labels = "diamonds";
  int width = 1600;
  bool noCaption = false;
};

int runDiagram(const DiagramOptions& o) {
  requirePng(o.out);
  Scene sc = loadScene(o.scene);
  Simulation shot = simulate(sc);
  ShotStyle st;
  applyLabels(o.labels, st);
  Renderer r;
  Image img = shotDiagram(r, sc.model, shot, sc.cueBall, o.width,
                          o.noCaption ? "" : shotCaption(o.scene, sc.model, shot, sc.cueBall), st);
  writePng(o.out, img);
  std::printf("wrote %s (%dx%d)\n", o.out.c_str(), img.width, img.height);
  return 0;
}

// ---- sheet ----------------------------------------------------------------------------------
struct SheetCliOptions {
  std::string scene, out, grid = "4x3", labels = "none";
  int tileWidth = 480;
  bool events = false;
  bool phases = false;
};

int runSheet(const SheetCliOptions& o) {
  requirePng(o.out);
  if (o.phases && !o.events) throw InputError("--phases", "needs --events (tiles at events)");
  Scene sc = loadScene(o.scene);
  auto [cols, rows] = parsePair(o.grid, "--grid", "COLSxROWS (e.g. 4x3)");
  if (cols * rows > 400) throw InputError("--grid", "at most 400 tiles");
  Simulation shot = simulate(sc);
  SheetOptions so;
  so.cols = cols;
  so.rows = rows;
  so.tileWidth = o.tileWidth;
  so.eventTimed = o.events;
  so.phaseEvents = o.phases;
  applyLabels(o.labels, so.style);
  Renderer r;
  Image img = contactSheet(r, sc.model, shot, sc.cueBall, so);
  writePng(o.out, img);
  const size_t tiles = sheetTiles(shot, cols * rows, so.eventTimed, so.phaseEvents).size();
  std::printf("wrote %s (%dx%d, %zu tiles)\n", o.out.c_str(), img.width, img.height, tiles);
  return 0;
}
}  // namespace

std::function<int()> setupRender(CLI::App& sub) {
  auto o = std::make_shared<RenderOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON, docs/conventions.md)")->required();
  sub.add_option("--out", o->out, "output folder for frame_000001.png ... and camera.json");
  sub.add_option("--video", o->video,
                 "write the frames as an H.264 video (FILE.mp4) through ffmpeg; "
                 "with or without --out");
  sub.add_option("--measured", o->measured,
                 "measured tracks (any format compare reads) drawn beside the "
                 "simulation: a dotted trail and a ring at the latest sample per ball");
  sub.add_option("--measured-offset", o->measuredOffset,
                 "with --measured: measurement time of the strike, s "
                 "(default: estimated from the data, as compare does)");
  sub.add_option("--fps", o->fps, "frames per second of the sequence (default 30)")->check(CLI::Range(0.1, 10000.0));
  sub.add_option("--size", o->size, "image size WxH in pixels (default 1280x640)");
  sub.add_option("--camera", o->camera,
                 "top (orthographic, default), persp, or a camera file with the four "
                 "cushion-nose corners in pixels (docs/rendering.md)");
  sub.add_option("--background", o->background, "image (e.g. a video frame) to draw onto instead of the table");
  sub.add_option("--threads", o->threads, "PNG encoder threads (default 2)")->check(CLI::Range(1, 16));
  sub.add_flag("--side-by-side", o->sideBySide,
               "with a background: the video frame on the left, the simulation from the same "
               "camera on the right (default: the simulation drawn onto the frame)");
  sub.add_option("--labels", o->labels, kLabelsHelp);
  sub.footer(
      "One frame per sample, paths growing as the shot goes. camera.json gives the image "
      "size and table_to_pixel, the 3x3 matrix from (x, y, 1) in table metres at "
      "ball-centre height to pixels (u right, v down). Files are written under a "
      "temporary name and renamed when complete.");
  return [o] { return runRender(*o); };
}

std::function<int()> setupDiagram(CLI::App& sub) {
  auto o = std::make_shared<DiagramOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON)")->required();
  sub.add_option("-o,--out", o->out, "output PNG (.png)")->required();
  sub.add_option("--width", o->width, "image width in pixels (default 1600)")->check(CLI::Range(400, 8000));
  sub.add_flag("--no-caption", o->noCaption, "leave out the caption line");
  sub.add_option("--labels", o->labels, kLabelsHelp);
  sub.footer(
      "Start positions faded, rest positions solid, full paths (dashed while sliding, "
      "solid while rolling), ball-cushion contacts as rings with the cue ball's diamond "
      "readings, ball-ball contacts as diamonds, labels kept off the paths, a legend and a "
      "metre scale bar.");
  return [o] { return runDiagram(*o); };
}

std::function<int()> setupSheet(CLI::App& sub) {
  auto o = std::make_shared<SheetCliOptions>();
  sub.add_option("scene", o->scene, "scene file (JSON)")->required();
  sub.add_option("-o,--out", o->out, "output PNG (.png)")->required();
  sub.add_option("--grid", o->grid, "columns x rows (default 4x3)");
  sub.add_option("--tile-width", o->tileWidth, "width of one tile in pixels (default 480)")
      ->check(CLI::Range(120, 4000));
  sub.add_flag("--events", o->events,
               "tiles at the strike and the impacts (ball-ball, ball-cushion) instead "
               "of evenly spaced in time; each tile's caption names its event");
  sub.add_flag("--phases", o->phases,
               "with --events: tiles at the phase changes too (slide_to_roll, "
               "roll_to_spin, spin_stop, stop)");
  sub.add_option("--labels", o->labels,
                 "text at the event markers: none (default), diamonds, "
                 "time or both");
  sub.footer(
      "Every tile is captioned with its time since the strike (and with --events the event it "
      "shows, e.g. \"t = 1.39 s  white - bottom cushion\"); an event sheet has as many tiles as "
      "events, at most the grid.");
  return [o] { return runSheet(*o); };
}

}  // namespace carom::cli
#endif  // CAROM_HAVE_RENDER
