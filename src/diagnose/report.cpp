// Report writer: JSON, Markdown and self-contained SVG figures (no renderer needed).
#include "carom/diagnose/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"

namespace carom {
using nlohmann::json;

namespace {
std::string f(const char* spec, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, x);
  return buf;
}

json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

std::string ballColour(const std::string& id, int k) {
  if (id == "white") return "#8a8a8a";
  if (id == "yellow") return "#e0b000";
  if (id == "red") return "#d62728";
  static const char* other[] = {"#1f77b4", "#9467bd", "#2ca02c", "#8c564b", "#17becf"};
  return other[k % 5];
}

json eventJson(const Event& e, const std::vector<std::string>& ids, double offset) {
  json j = {{"t_s", e.t + offset}, {"type", eventTypeName(e.type)}, {"ball", ids[size_t(e.ball)]},
            {"x", e.p.x()}, {"y", e.p.y()}, {"speed_mps", e.speed}};
  if (offset != 0.0) j["t_sim_s"] = e.t;
  if (e.type == EventType::BallCushion) j["cushion"] = cushionName(e.cushion), j["diamond"] = e.diamond;
  if (e.type == EventType::BallBall) j["other"] = ids[size_t(e.other)];
  return j;
}

json readingJson(const ThreeCushionReading& r, const std::vector<std::string>& ids) {
  json cs = json::array();
  for (const auto& c : r.cushions) cs.push_back({{"t_s", c.t}, {"cushion", cushionName(c.cushion)}, {"diamond", c.diamond}});
  json hit = json::array();
  for (int b : r.ballsHit) hit.push_back(ids[size_t(b)]);
  return {{"sequence", r.cushionSequence()}, {"cushions", cs}, {"balls_hit", hit},
          {"cushions_before_second", r.cushionsBeforeSecond}, {"scored", r.scored}};
}

// a time-series-friendly SVG canvas
struct Svg {
  std::ostringstream s;
  Svg(double w, double h) {
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " "
      << h << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  }
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width, const std::string& extra = "") {
    s << "<line x1=\"" << f("%.2f", x1) << "\" y1=\"" << f("%.2f", y1) << "\" x2=\"" << f("%.2f", x2) << "\" y2=\""
      << f("%.2f", y2) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\" " << extra << "/>\n";
  }
  void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& stroke, double width,
                const std::string& extra = "") {
    if (pts.size() < 2) return;
    s << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\" " << extra << " points=\"";
    for (auto& [x, y] : pts) s << f("%.2f", x) << "," << f("%.2f", y) << " ";
    s << "\"/>\n";
  }
  void text(double x, double y, const std::string& t, const std::string& extra = "") {
    std::string esc;
    for (char c : t) esc += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    s << "<text x=\"" << f("%.2f", x) << "\" y=\"" << f("%.2f", y) << "\" " << extra << ">" << esc << "</text>\n";
  }
  std::string done() { s << "</svg>\n"; return s.str(); }
};
}  // namespace

json reportJson(const ReportInput& in) {
  const Comparison& c = *in.comparison;
  const Measurement& m = *in.measurement;
  json j;
  j["scene"] = in.sceneFile;
  j["measured"] = in.measuredFile;
  j["format"] = m.format;
  j["notes"] = m.notes;
  j["time_offset_s"] = c.timeOffset;
  j["samples"] = c.samples;
  j["rmse_m"] = c.rmse;
  j["noise_floor_m"] = c.noiseFloor;
  j["noise_sigma_m"] = c.noiseSigma;
  j["divergence_threshold_m"] = c.threshold;
  j["balls"] = json::object();
  for (const BallErrors& b : c.balls)
    j["balls"][b.ball] = {{"rmse_m", b.rmse}, {"max_m", b.max}, {"max_at_s", b.maxAt}, {"rest_error_m", b.restError},
                          {"samples", b.samples}, {"noise_floor_m", b.noise}};
  json segs = json::array();
  for (const SegmentErrors& s : c.segments)
    segs.push_back({{"ball", c.ids[size_t(s.ball)]}, {"t0_s", s.t0}, {"t1_s", s.t1}, {"from", s.from}, {"to", s.to},
                    {"samples", s.samples}, {"rmse_m", s.rmse}});
  j["segments"] = segs;
  json evs = json::array();
  for (const EventMatch& e : c.events) {
    json x = {{"label", e.label}, {"matched", e.measured && e.simulated}};
    x["measured"] = e.measured ? eventJson(*e.measured, c.ids, 0.0) : json(nullptr);
    x["simulated"] = e.simulated ? eventJson(*e.simulated, c.ids, c.timeOffset) : json(nullptr);
    if (e.measured && e.simulated) {
      x["dt_s"] = e.dt;
      x["d_pos_m"] = e.dPos;
      if (e.measured->type == EventType::BallCushion) x["d_diamond"] = e.dDiamond;
      x["angle_error_deg"] = num(e.angleErrorDeg);
      x["speed_ratio"] = num(e.speedRatio);
    }
    evs.push_back(x);
  }
  j["events"] = evs;
  if (c.firstDivergence) {
    const Divergence& d = *c.firstDivergence;
    j["first_divergence"] = {{"t", d.t}, {"ball", c.ids[size_t(d.ball)]}, {"event", d.event},
                             {"event_t", d.eventTime}, {"sentence", d.sentence}};
  } else {
    j["first_divergence"] = nullptr;
  }
  j["three_cushion"] = {{"cue_ball", c.ids[size_t(c.cueBall)]},
                        {"measured", readingJson(c.measuredReading, c.ids)},
                        {"simulated", readingJson(c.simulatedReading, c.ids)},
                        {"sequence_matches", c.sequenceMatches},
                        {"outcome_matches", c.measuredReading.scored == c.simulatedReading.scored}};
  json init = json::object();
  const State& s = *in.initial;
  for (size_t i = 0; i < s.ids.size(); ++i) {
    const BallState& b = s.balls[i];
    init[s.ids[i]] = {{"pos", {b.p.x(), b.p.y()}}, {"vel", {b.v.x(), b.v.y()}}, {"spin", {b.w.x(), b.w.y(), b.w.z()}}};
  }
  j["initial_state"] = init;
  if (in.fit && in.fit->ok) {
    const InitialFit& ft = *in.fit;
    j["fit"] = {{"ball", c.ids[size_t(ft.ball)]}, {"speed_mps", *ft.strike.speed}, {"aim_deg", ft.strike.aimDeg},
                {"side", ft.strike.side}, {"height", ft.strike.height}, {"elevation_deg", ft.strike.elevationDeg},
                {"time_offset_s", ft.timeOffset}, {"rmse_guess_m", ft.rmseGuess}, {"rmse_m", ft.rmse},
                {"evals", ft.evals}, {"seconds", ft.seconds}};
  } else if (in.fit) {
    j["fit"] = {{"error", in.fit->message}};
  } else {
    j["fit"] = nullptr;
  }
  j["rmse_before_fit_m"] = in.rmseBeforeFit ? json(*in.rmseBeforeFit) : json(nullptr);
  j["summary"] = c.summary;
  return j;
}

std::string pathsSvg(const ReportInput& in) {
  const Model& model = *in.model;
  const Comparison& c = *in.comparison;
  const Shot& shot = *in.shot;
  const double L = model.table.length, W = model.table.width, k = 320.0, pad = 40.0;
  auto X = [&](double x) { return pad + x * k; };
  auto Y = [&](double y) { return pad + (W - y) * k; };
  Svg svg(2 * pad + L * k, 2 * pad + W * k + 40);
  svg.s << "<rect x=\"" << pad - 14 << "\" y=\"" << pad - 14 << "\" width=\"" << L * k + 28 << "\" height=\"" << W * k + 28
        << "\" fill=\"#5b3a1e\"/>\n";
  svg.s << "<rect x=\"" << pad << "\" y=\"" << pad << "\" width=\"" << L * k << "\" height=\"" << W * k
        << "\" fill=\"#2f7d4f\"/>\n";
  // diamonds
  for (int i = 1; i < 8; ++i)
    for (double y : {-7.0, W * k + 7.0})
      svg.s << "<circle cx=\"" << X(i * L / 8) << "\" cy=\"" << pad + y << "\" r=\"2.5\" fill=\"#eee\"/>\n";
  for (int i = 1; i < 4; ++i)
    for (double x : {-7.0, L * k + 7.0})
      svg.s << "<circle cx=\"" << pad + x << "\" cy=\"" << Y(i * W / 4) << "\" r=\"2.5\" fill=\"#eee\"/>\n";
  // paths: simulated dashed (dense), measured solid with dots
  for (size_t bi = 0; bi < c.balls.size(); ++bi) {
    const BallErrors& be = c.balls[bi];
    int b = 0;
    for (size_t i = 0; i < shot.ids.size(); ++i) if (shot.ids[i] == be.ball) b = int(i);
    const std::string col = ballColour(be.ball, b);
    std::vector<std::pair<double, double>> sim, meas;
    const double tEnd = std::max(shot.restTime, be.t.back() - c.timeOffset);
    for (double t = 0.0; t <= tEnd + 1e-9; t += 0.005) {
      const Vec2 p = shot.stateAt(model, b, t).p;
      sim.push_back({X(p.x()), Y(p.y())});
    }
    const Track* tr = in.measurement->find(be.ball);
    for (const TrackSample& s : tr->samples) meas.push_back({X(s.p.x()), Y(s.p.y())});
    svg.polyline(sim, col, 2.0, "stroke-dasharray=\"7,4\" opacity=\"0.9\"");
    svg.polyline(meas, col, 1.2);
    for (auto& [x, y] : meas) svg.s << "<circle cx=\"" << f("%.1f", x) << "\" cy=\"" << f("%.1f", y) << "\" r=\"1.3\" fill=\"" << col << "\"/>\n";
    const Vec2 p0 = tr->samples.front().p;
    svg.s << "<circle cx=\"" << X(p0.x()) << "\" cy=\"" << Y(p0.y()) << "\" r=\"" << model.ball.R * k
          << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"2\"/>\n";
  }
  // divergence
  if (c.firstDivergence) {
    const Divergence& d = *c.firstDivergence;
    const Track* tr = in.measurement->find(c.ids[size_t(d.ball)]);
    if (tr && !tr->empty()) {
      const Vec2 p = tr->positionAt(d.eventTime);
      const double x = X(p.x()), y = Y(p.y()), r = 9;
      svg.line(x - r, y - r, x + r, y + r, "#ff00ff", 3);
      svg.line(x - r, y + r, x + r, y - r, "#ff00ff", 3);
      svg.text(x + 12, y - 10, "divergence: " + d.event, "fill=\"#ff00ff\" font-weight=\"bold\"");
    }
  }
  // legend
  double lx = pad, ly = 2 * pad + W * k + 22;
  svg.line(lx, ly - 4, lx + 30, ly - 4, "#333", 1.2);
  svg.text(lx + 36, ly, "measured");
  svg.line(lx + 120, ly - 4, lx + 150, ly - 4, "#333", 2, "stroke-dasharray=\"7,4\"");
  svg.text(lx + 156, ly, "simulated");
  svg.text(lx + 260, ly, "circles: first measured position; X: event after which the model leaves the data");
  return svg.done();
}

std::string errorSvg(const ReportInput& in) {
  const Comparison& c = *in.comparison;
  const double w = 900, h = 420, left = 70, right = 20, top = 20, bottom = 50;
  double t0 = INFINITY, t1 = -INFINITY, emax = 1e-4;
  for (const BallErrors& b : c.balls) {
    t0 = std::min(t0, b.t.front()), t1 = std::max(t1, b.t.back());
    for (double e : b.err) emax = std::max(emax, e);
  }
  if (!(t1 > t0)) t1 = t0 + 1.0;
  // log scale in mm from below the noise floor to above the largest error
  const double lo = std::log10(std::max(1e-2, std::min(0.1, 0.3 * std::max(c.noiseFloor, 1e-5) * 1e3)));
  const double hi = std::log10(emax * 1e3 * 1.5);
  auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * (w - left - right); };
  auto Y = [&](double e) {
    const double v = std::log10(std::max(e * 1e3, std::pow(10.0, lo)));
    return top + (hi - v) / (hi - lo) * (h - top - bottom);
  };
  Svg svg(w, h);
  svg.s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w - left - right << "\" height=\"" << h - top - bottom
        << "\" fill=\"#fcfcfc\" stroke=\"#999\"/>\n";
  // decades
  for (int d = int(std::ceil(lo)); d <= int(std::floor(hi)); ++d) {
    const double y = Y(std::pow(10.0, d) * 1e-3);
    svg.line(left, y, w - right, y, "#ddd", 1);
    svg.text(left - 8, y + 4, f(d >= 0 ? "%.0f" : d == -1 ? "%.1f" : "%.2f", std::pow(10.0, d)), "text-anchor=\"end\"");
  }
  svg.text(16, top + (h - top - bottom) / 2, "error (mm)", "transform=\"rotate(-90 16 " + f("%.0f", top + (h - top - bottom) / 2) + ")\" text-anchor=\"middle\"");
  const double step = std::pow(10.0, std::floor(std::log10((t1 - t0) / 5.0)));
  for (double t = std::ceil(t0 / step) * step; t <= t1; t += step) {
    svg.line(X(t), h - bottom, X(t), h - bottom + 5, "#666", 1);
    svg.text(X(t), h - bottom + 18, f(step < 1 ? "%.1f" : "%.0f", t), "text-anchor=\"middle\"");
  }
  svg.text(left + (w - left - right) / 2, h - 10, "measurement time (s)", "text-anchor=\"middle\"");
  // measured events
  for (const EventMatch& e : c.events) {
    if (!e.measured) continue;
    const double x = X(e.measured->t);
    svg.line(x, top, x, h - bottom, e.simulated ? "#bbb" : "#f4a", 1, "stroke-dasharray=\"3,3\"");
  }
  // noise floor and threshold
  svg.line(left, Y(c.noiseFloor), w - right, Y(c.noiseFloor), "#2a2", 1.5, "stroke-dasharray=\"8,4\"");
  svg.text(w - right - 4, Y(c.noiseFloor) - 4, "noise floor " + f("%.2f", c.noiseFloor * 1e3) + " mm", "text-anchor=\"end\" fill=\"#2a2\"");
  svg.line(left, Y(c.threshold), w - right, Y(c.threshold), "#c60", 1, "stroke-dasharray=\"2,3\"");
  svg.text(w - right - 4, Y(c.threshold) - 4, "threshold " + f("%.1f", c.threshold * 1e3) + " mm", "text-anchor=\"end\" fill=\"#c60\"");
  // errors per ball
  int k = 0;
  for (const BallErrors& b : c.balls) {
    std::vector<std::pair<double, double>> pts;
    for (size_t i = 0; i < b.t.size(); ++i) pts.push_back({X(b.t[i]), Y(b.err[i])});
    svg.polyline(pts, ballColour(b.ball, k), 1.5);
    svg.line(left + 10 + 110 * k, top + 14, left + 40 + 110 * k, top + 14, ballColour(b.ball, k), 3);
    svg.text(left + 46 + 110 * k, top + 18, b.ball);
    ++k;
  }
  if (c.firstDivergence) {
    const double x = X(c.firstDivergence->eventTime);
    svg.line(x, top, x, h - bottom, "#ff00ff", 2);
    svg.text(x + 4, h - bottom - 6, c.firstDivergence->event, "fill=\"#ff00ff\"");
  }
  svg.text(left + 10, h - bottom - 22, "dashed grey: measured events matched in the model; pink: not matched", "fill=\"#666\" font-size=\"10\"");
  return svg.done();
}

void writeReport(const std::string& dir, const ReportInput& in) {
  std::filesystem::create_directories(dir);
  const Comparison& c = *in.comparison;
  const json j = reportJson(in);
  writeFileAtomic(dir + "/report.json", [&](std::ostream& o) { o << j.dump(2) << "\n"; });
  writeFileAtomic(dir + "/paths.svg", [&](std::ostream& o) { o << pathsSvg(in); });
  writeFileAtomic(dir + "/error.svg", [&](std::ostream& o) { o << errorSvg(in); });
  writeFileAtomic(dir + "/report.md", [&](std::ostream& o) {
    o << "# Model versus measurement\n\n";
    o << "- scene: `" << in.sceneFile << "` (" << in.model->table.preset << " table, " << in.model->physicsPreset
      << " physics)\n";
    o << "- measurement: `" << in.measuredFile << "` (" << in.measurement->format << ", " << c.samples << " samples, "
      << in.measurement->tracks.size() << " balls)\n";
    o << "- clock offset: the strike is at t = " << f("%.3f", c.timeOffset) << " s of the measurement\n\n";
    o << c.summary << "\n\n";
    if (c.firstDivergence) o << "**First divergence:** " << c.firstDivergence->sentence << ".\n\n";
    else o << "**First divergence:** none — the error stays below " << f("%.1f", c.threshold * 1e3) << " mm.\n\n";
    o << "![measured (solid) and simulated (dashed) paths](paths.svg)\n\n";
    o << "![error versus time, log scale](error.svg)\n\n";
    o << "## Errors per ball\n\n| ball | samples | RMSE (mm) | max (mm) | at (s) | rest error (mm) | own noise (mm) |\n"
         "|---|---:|---:|---:|---:|---:|---:|\n";
    for (const BallErrors& b : c.balls)
      o << "| " << b.ball << " | " << b.samples << " | " << f("%.1f", b.rmse * 1e3) << " | " << f("%.1f", b.max * 1e3)
        << " | " << f("%.2f", b.maxAt) << " | " << f("%.1f", b.restError * 1e3) << " | " << f("%.2f", b.noise * 1e3) << " |\n";
    o << "| **all** | " << c.samples << " | **" << f("%.1f", c.rmse * 1e3) << "** | | | | " << f("%.2f", c.noiseFloor * 1e3)
      << " |\n\n";
    if (in.fit) {
      o << "## Initial state (fitted)\n\n";
      if (in.fit->ok) {
        const InitialFit& ft = *in.fit;
        o << "| ball | speed (m/s) | aim (deg) | side (R) | height (R) | elevation (deg) | strike at (s) | RMSE guess (mm) | RMSE fit (mm) | simulations | time (s) |\n"
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        o << "| " << c.ids[size_t(ft.ball)] << " | " << f("%.3f", *ft.strike.speed) << " | " << f("%.2f", ft.strike.aimDeg)
          << " | " << f("%.3f", ft.strike.side) << " | " << f("%.3f", ft.strike.height) << " | "
          << f("%.1f", ft.strike.elevationDeg) << " | " << f("%.3f", ft.timeOffset) << " | " << f("%.1f", ft.rmseGuess * 1e3)
          << " | " << f("%.1f", ft.rmse * 1e3) << " | " << ft.evals << " | " << f("%.3f", ft.seconds) << " |\n\n";
        if (in.rmseBeforeFit)
          o << "RMSE with the scene's own initial state: " << f("%.1f", *in.rmseBeforeFit * 1e3) << " mm.\n\n";
        o << "The side spin sign is only meaningful if the measurement's y axis is not mirrored.\n\n";
      } else {
        o << in.fit->message << "\n\n";
      }
    }
    o << "State right after the strike (what was simulated):\n\n| ball | pos (m) | vel (m/s) | spin (rad/s) |\n|---|---|---|---|\n";
    const State& s = *in.initial;
    for (size_t i = 0; i < s.ids.size(); ++i) {
      const BallState& b = s.balls[i];
      o << "| " << s.ids[i] << " | " << f("%.4f", b.p.x()) << ", " << f("%.4f", b.p.y()) << " | " << f("%.3f", b.v.x())
        << ", " << f("%.3f", b.v.y()) << " | " << f("%.2f", b.w.x()) << ", " << f("%.2f", b.w.y()) << ", "
        << f("%.2f", b.w.z()) << " |\n";
    }
    o << "\n## Three-cushion reading (cue ball " << c.ids[size_t(c.cueBall)] << ")\n\n| | cushions | balls hit | point |\n|---|---|---|---|\n";
    auto row = [&](const char* name, const ThreeCushionReading& r) {
      std::string hit;
      for (int b : r.ballsHit) hit += (hit.empty() ? "" : ", ") + c.ids[size_t(b)];
      o << "| " << name << " | " << (r.cushions.empty() ? "none" : r.cushionSequence()) << " | " << (hit.empty() ? "none" : hit)
        << " | " << (r.scored ? "yes" : "no") << " |\n";
    };
    row("measured", c.measuredReading);
    row("simulated", c.simulatedReading);
    o << "\nCushion sequence " << (c.sequenceMatches ? "matches" : "differs") << "; outcome "
      << (c.measuredReading.scored == c.simulatedReading.scored ? "matches" : "differs") << ".\n\n";
    o << "## Events (measured in the data vs simulated)\n\n| event | measured t (s) | simulated t (s) | dt (ms) | "
         "diamond meas. | diamond sim. | d pos (mm) | angle err (deg) | speed ratio |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const EventMatch& e : c.events) {
      const bool cush = (e.measured ? e.measured->type : e.simulated->type) == EventType::BallCushion;
      o << "| " << e.label << " | " << (e.measured ? f("%.3f", e.measured->t) : "—") << " | "
        << (e.simulated ? f("%.3f", e.simulated->t + c.timeOffset) : "—") << " | "
        << (e.measured && e.simulated ? f("%+.0f", e.dt * 1e3) : "") << " | "
        << (e.measured && cush ? f("%.2f", e.measured->diamond) : "") << " | "
        << (e.simulated && cush ? f("%.2f", e.simulated->diamond) : "") << " | "
        << (e.measured && e.simulated ? f("%.0f", e.dPos * 1e3) : "") << " | "
        << (std::isfinite(e.angleErrorDeg) ? f("%+.1f", e.angleErrorDeg) : "") << " | "
        << (std::isfinite(e.speedRatio) ? f("%.2f", e.speedRatio) : "") << " |\n";
    }
    o << "\nCushion angle error: outgoing angle from the cushion normal, simulated minus measured (+ = the model "
         "rebounds too wide). Ball contact: simulated direction relative to the measured one (+ = counter-clockwise).\n\n";
    o << "## Errors per segment (between each ball's simulated impacts)\n\n| ball | from | to | t0 (s) | t1 (s) | samples | RMSE (mm) |\n|---|---|---|---:|---:|---:|---:|\n";
    for (const SegmentErrors& seg : c.segments)
      o << "| " << c.ids[size_t(seg.ball)] << " | " << seg.from << " | " << seg.to << " | " << f("%.2f", seg.t0) << " | "
        << f("%.2f", seg.t1) << " | " << seg.samples << " | " << (seg.samples ? f("%.1f", seg.rmse * 1e3) : "—") << " |\n";
    if (!in.measurement->notes.empty()) {
      o << "\n## Notes on the data\n\n";
      for (const auto& n : in.measurement->notes) o << "- " << n << "\n";
    }
    o << "\nNoise floor: RMS of the 2-D position noise, estimated from the residuals of local quadratic fits "
         "(docs/measurements.md). Divergence threshold: "
      << f("%.1f", c.threshold * 1e3) << " mm.\n";
  });
}

}  // namespace carom
