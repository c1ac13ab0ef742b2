// The comparison report: JSON and Markdown; the figures come from a FigureWriter, or from the
// comparison figures through a figure sink (compare_report.h).
#include "carom/report/compare_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/core/format.h"
#include "carom/diagnose/json_report.h"
#include "carom/report/compare_figures.h"

namespace carom {
using nlohmann::json;

namespace {
json eventJson(const Event& e, const std::vector<std::string>& ids, double offset) {
  json j = {{"t_s", e.t + offset}, {"type", eventTypeName(e.type)}, {"ball", ids[size_t(e.ball)]}, {"x", e.p.x()},
            {"y", e.p.y()},        {"speed_mps", e.speed}};
  if (offset != 0.0) j["t_sim_s"] = e.t;
  if (e.type == EventType::BallCushion) j["cushion"] = cushionName(e.cushion), j["diamond"] = e.diamond;
  if (e.type == EventType::BallBall) j["other"] = ids[size_t(e.other)];
  return j;
}

// times on the measurement clock (`offset` = measurement time of simulated t = 0)
json readingJson(const ThreeCushionReading& r, const std::vector<std::string>& ids, double offset) {
  json cs = json::array();
  for (const auto& c : r.cushions)
    cs.push_back({{"t_s", c.t + offset}, {"cushion", cushionName(c.cushion)}, {"diamond", c.diamond}});
  json hit = json::array();
  for (int b : r.ballsHit) hit.push_back(ids[size_t(b)]);
  return {{"sequence", r.cushionSequence()},
          {"cushions", cs},
          {"balls_hit", hit},
          {"cushions_before_second", r.cushionsBeforeSecond},
          {"scored", r.scored}};
}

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
    j["balls"][b.ball] = {{"rmse_m", b.rmse},     {"max_m", b.max},
                          {"max_at_s", b.maxAt},  {"rest_error_m", b.restError},
                          {"samples", b.samples}, {"noise_floor_m", b.noise}};
  json segs = json::array();
  for (const SegmentErrors& s : c.segments)
    segs.push_back({{"ball", c.ids[size_t(s.ball)]},
                    {"t0_s", s.t0},
                    {"t1_s", s.t1},
                    {"from", s.from},
                    {"to", s.to},
                    {"samples", s.samples},
                    {"rmse_m", s.rmse}});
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
      x["angle_error_deg"] = jsonNumber(e.angleErrorDeg);
      x["speed_ratio"] = jsonNumber(e.speedRatio);
    }
    evs.push_back(x);
  }
  j["events"] = evs;
  if (c.firstDivergence) {
    const Divergence& d = *c.firstDivergence;
    j["first_divergence"] = {{"t", d.t},
                             {"ball", c.ids[size_t(d.ball)]},
                             {"event", d.event},
                             {"event_t", d.eventTime},
                             {"sentence", d.sentence}};
  } else {
    j["first_divergence"] = nullptr;
  }
  j["three_cushion"] = {{"cue_ball", c.ids[size_t(c.cueBall)]},
                        {"measured", readingJson(c.measuredReading, c.ids, 0.0)},
                        {"simulated", readingJson(c.simulatedReading, c.ids, c.timeOffset)},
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
    j["fit"] = {{"ball", c.ids[size_t(ft.ball)]},
                {"speed_mps", *ft.strike.speed},
                {"aim_deg", ft.strike.aimDeg},
                {"side", ft.strike.side},
                {"height", ft.strike.height},
                {"elevation_deg", ft.strike.elevationDeg},
                {"time_offset_s", ft.timeOffset},
                {"rmse_guess_m", ft.rmseGuess},
                {"rmse_m", ft.rmse},
                {"evals", ft.evals},
                {"seconds", ft.seconds},
                {"used", in.usedFit}};
  } else if (in.fit) {
    j["fit"] = {{"error", in.fit->message}};
  } else {
    j["fit"] = nullptr;
  }
  j["rmse_before_fit_m"] = in.rmseBeforeFit ? json(*in.rmseBeforeFit) : json(nullptr);
  j["summary"] = c.summary;
  return j;
}

void writeReport(const std::string& dir, const ReportInput& in, const FigureWriter& figures,
                 const std::string& noFigures) {
  std::filesystem::create_directories(dir);
  const Comparison& c = *in.comparison;
  std::vector<Figure> figs;
  std::string why = noFigures;
  if (figures) {
    try {
      figs = figures(dir, in);
    } catch (const std::exception& e) {
      why = std::string("drawing them failed: ") + e.what();
    }
  }
  json j = reportJson(in);
  j["figures"] = json::array();
  for (const Figure& fg : figs) j["figures"].push_back(fg.file);
  writeJsonFile(dir + "/report.json", j);
  writeFileAtomic(dir + "/report.md", [&](std::ostream& o) {
    o << "# Model versus measurement\n\n";
    o << "- scene: `" << in.sceneFile << "` (" << in.model->table.preset << " table, " << in.model->physicsPreset
      << " physics)\n";
    o << "- measurement: `" << in.measuredFile << "` (" << in.measurement->format << ", " << c.samples << " samples, "
      << in.measurement->tracks.size() << " balls)\n";
    o << "- clock offset: the strike is at t = " << fmt("%.3f", c.timeOffset) << " s of the measurement\n\n";
    o << c.summary << "\n\n";
    if (c.firstDivergence) o << "**First divergence:** " << c.firstDivergence->sentence << ".\n\n";
    else o << "**First divergence:** none — the error stays below " << fmt("%.1f", c.threshold * 1e3) << " mm.\n\n";
    if (figs.empty()) o << "*No figures: " << why << ".*\n\n";
    for (const Figure& fg : figs) o << "![" << fg.caption << "](" << fg.file << ")\n\n";
    o << "## Errors per ball\n\n| ball | samples | RMSE (mm) | max (mm) | at (s) | rest error (mm) | own noise (mm) |\n"
         "|---|---:|---:|---:|---:|---:|---:|\n";
    for (const BallErrors& b : c.balls)
      o << "| " << b.ball << " | " << b.samples << " | " << fmt("%.1f", b.rmse * 1e3) << " | "
        << fmt("%.1f", b.max * 1e3) << " | " << fmt("%.2f", b.maxAt) << " | " << fmt("%.1f", b.restError * 1e3) << " | "
        << fmt("%.2f", b.noise * 1e3) << " |\n";
    o << "| **all** | " << c.samples << " | **" << fmt("%.1f", c.rmse * 1e3) << "** | | | | "
      << fmt("%.2f", c.noiseFloor * 1e3) << " |\n\n";
    if (in.fit) {
      o << "## Initial state (fitted)\n\n";
      if (in.fit->ok) {
        const InitialFit& ft = *in.fit;
        o << "| ball | speed (m/s) | aim (deg) | side (R) | height (R) | elevation (deg) | strike at (s) | RMSE guess "
             "(mm) | RMSE fit (mm) | simulations | time (s) |\n"
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        o << "| " << c.ids[size_t(ft.ball)] << " | " << fmt("%.3f", *ft.strike.speed) << " | "
          << fmt("%.2f", ft.strike.aimDeg) << " | " << fmt("%.3f", ft.strike.side) << " | "
          << fmt("%.3f", ft.strike.height) << " | " << fmt("%.1f", ft.strike.elevationDeg) << " | "
          << fmt("%.3f", ft.timeOffset) << " | " << fmt("%.1f", ft.rmseGuess * 1e3) << " | "
          << fmt("%.1f", ft.rmse * 1e3) << " | " << ft.evals << " | " << fmt("%.3f", ft.seconds) << " |\n\n";
        if (in.rmseBeforeFit)
          o << "RMSE with the scene's own initial state: " << fmt("%.1f", *in.rmseBeforeFit * 1e3) << " mm.\n\n";
        o << "The side spin sign is only meaningful if the measurement's y axis is not mirrored.\n\n";
      } else {
        o << in.fit->message << "\n\n";
      }
    }
    o << "State right after the strike (what was simulated):\n\n| ball | pos (m) | vel (m/s) | spin (rad/s) "
         "|\n|---|---|---|---|\n";
    const State& s = *in.initial;
    for (size_t i = 0; i < s.ids.size(); ++i) {
      const BallState& b = s.balls[i];
      o << "| " << s.ids[i] << " | " << fmt("%.4f", b.p.x()) << ", " << fmt("%.4f", b.p.y()) << " | "
        << fmt("%.3f", b.v.x()) << ", " << fmt("%.3f", b.v.y()) << " | " << fmt("%.2f", b.w.x()) << ", "
        << fmt("%.2f", b.w.y()) << ", " << fmt("%.2f", b.w.z()) << " |\n";
    }
    o << "\n## Three-cushion reading (cue ball " << c.ids[size_t(c.cueBall)]
      << ")\n\n| | cushions | balls hit | point |\n|---|---|---|---|\n";
    auto row = [&](const char* name, const ThreeCushionReading& r) {
      std::string hit;
      for (int b : r.ballsHit) hit += (hit.empty() ? "" : ", ") + c.ids[size_t(b)];
      o << "| " << name << " | " << (r.cushions.empty() ? "none" : r.cushionSequence()) << " | "
        << (hit.empty() ? "none" : hit) << " | " << (r.scored ? "yes" : "no") << " |\n";
    };
    row("measured", c.measuredReading);
    row("simulated", c.simulatedReading);
    o << "\nCushion sequence " << (c.sequenceMatches ? "matches" : "differs") << "; outcome "
      << (c.measuredReading.scored == c.simulatedReading.scored ? "matches" : "differs") << ".\n\n";
    o << "## Events (measured in the data vs simulated)\n\n| event | measured t (s) | simulated t (s) | dt (ms) | "
         "diamond meas. | diamond sim. | d pos (mm) | angle err (deg) | speed ratio "
         "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const EventMatch& e : c.events) {
      const bool cush = (e.measured ? e.measured->type : e.simulated->type) == EventType::BallCushion;
      o << "| " << e.label << " | " << (e.measured ? fmt("%.3f", e.measured->t) : "—") << " | "
        << (e.simulated ? fmt("%.3f", e.simulated->t + c.timeOffset) : "—") << " | "
        << (e.measured && e.simulated ? fmt("%+.0f", e.dt * 1e3) : "") << " | "
        << (e.measured && cush ? fmt("%.2f", e.measured->diamond) : "") << " | "
        << (e.simulated && cush ? fmt("%.2f", e.simulated->diamond) : "") << " | "
        << (e.measured && e.simulated ? fmt("%.0f", e.dPos * 1e3) : "") << " | "
        << (std::isfinite(e.angleErrorDeg) ? fmt("%+.1f", e.angleErrorDeg) : "") << " | "
        << (std::isfinite(e.speedRatio) ? fmt("%.2f", e.speedRatio) : "") << " |\n";
    }
    o << "\nCushion angle error: outgoing angle from the cushion normal, simulated minus measured (+ = the model "
         "rebounds too wide). Ball contact: simulated direction relative to the measured one (+ = "
         "counter-clockwise).\n\n";
    o << "## Errors per segment (between each ball's simulated impacts)\n\n| ball | from | to | t0 (s) | t1 (s) | "
         "samples | RMSE (mm) |\n|---|---|---|---:|---:|---:|---:|\n";
    for (const SegmentErrors& seg : c.segments)
      o << "| " << c.ids[size_t(seg.ball)] << " | " << seg.from << " | " << seg.to << " | " << fmt("%.2f", seg.t0)
        << " | " << fmt("%.2f", seg.t1) << " | " << seg.samples << " | "
        << (seg.samples ? fmt("%.1f", seg.rmse * 1e3) : "—") << " |\n";
    if (!in.measurement->notes.empty()) {
      o << "\n## Notes on the data\n\n";
      for (const auto& n : in.measurement->notes) o << "- " << n << "\n";
    }
    o << "\nNoise floor: RMS of the 2-D position noise, estimated from the residuals of local quadratic fits "
         "(docs/measurements.md). Divergence threshold: "
      << fmt("%.1f", c.threshold * 1e3) << " mm.\n";
  });
}

void writeReport(const std::string& dir, const ReportInput& in, FigureSink& sink) {
  writeReport(dir, in, comparisonFigures(sink));
}

}  // namespace carom
