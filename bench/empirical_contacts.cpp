// The contact table of `carom empirical` (docs/empirical.md, "How well contacts are read"):
// synthetic shots whose truth is the simulator's own events, read back by measureShot, every
// true cushion contact matched to the reading of the same ball and cushion nearest in time.
//
// Shots: one ball (and, with --balls 2, a second at rest to be hit), random place, aim, cue
// point and speed (0.6 to 3.5 m/s), on the han2005 table, each run until rest, so every shot
// ends in slow rebounds and rolling-in contacts. Conditions: the frame rate and noise of
// `carom synth`, and tracking-like sampling (50 Hz, rounded to 1 mm, a row kept only when the
// ball moved 2 mm). Per condition: the share of true contacts read within 3 % and 2 deg on both
// sides with the time within 5 ms, by incoming speed; and the RMS of the pulls
// (estimate - truth) / sigma of vin, vout (per component), e and mu (sliding readings).
//
//   empirical_contacts [--shots N] [--seed S] [--balls 1|2] [--csv FILE] [--effect SPEC]...
//                      [--cloth-penalty X] [--window S] [--no-locate] [--only COND] [--misses]
// (--only: one condition, by its name in the table; --misses: every true contact not read
// "good", with its reading, on stderr)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "carom/diagnose/empirical.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/physics/impact.h"

using namespace carom;

namespace {
constexpr double kDeg = M_PI / 180.0;

struct Condition {
  const char* name;
  double fps, noise;
  bool tracking;
};

struct Row {
  std::string cond;
  int shot = 0;
  double t = 0, speedIn = 0, speedOut = 0, vnIn = 0;
  bool found = false, complete = false, good = false, timeOk = false, flagged = false;
  double dt = NAN, errIn = NAN, errOut = NAN, angIn = NAN, angOut = NAN;
  double pullIn[2] = {NAN, NAN}, pullOut[2] = {NAN, NAN}, pullE = NAN, pullMu = NAN;
  bool corner = false;
};

std::string scene(std::mt19937_64& rng, int balls) {
  std::uniform_real_distribution<double> ux(0.2, 2.34), uy(0.2, 1.07), ua(0.0, 360.0), us(0.6, 3.5);
  const char* cps[] = {"C", "L", "R", "F", "D", "LF", "LD", "RF", "RD"};
  const double x = ux(rng), y = uy(rng), aim = ua(rng), speed = us(rng);
  const char* cp = cps[rng() % 9];
  char b[768];
  std::string extra;
  if (balls > 1) {
    // the object ball somewhere along the aim line, 0.4 to 1.0 m ahead, a little off
    std::uniform_real_distribution<double> ud(0.4, 1.0), uo(-0.05, 0.05);
    const double d = ud(rng), o = uo(rng);
    double ox = x + d * std::cos(aim * kDeg) - o * std::sin(aim * kDeg);
    double oy = y + d * std::sin(aim * kDeg) + o * std::cos(aim * kDeg);
    ox = std::clamp(ox, 0.1, 2.44), oy = std::clamp(oy, 0.1, 1.17);
    std::snprintf(b, sizeof b, R"(, {"id": "red", "pos": [%.4f, %.4f]})", ox, oy);
    extra = b;
  }
  std::snprintf(b, sizeof b,
                R"({"table": {"preset": "han2005"}, "balls": [{"id": "white", "pos": [%.4f, %.4f]}%s],
  "shot": {"ball": "white", "speed": %.3f, "aim_deg": %.2f, "cue_point": "%s"},
  "physics": {"preset": "han2005"}})",
                x, y, extra.c_str(), speed, aim, cp);
  return b;
}

double angleBetween(const Vec2& m, const Vec2& t) {
  return std::abs(std::atan2(m.x() * t.y() - m.y() * t.x(), m.dot(t)));
}
}  // namespace

int main(int argc, char** argv) {
  int shots = 40, balls = 1;
  std::uint64_t seed = 1;
  std::string csv;
  EmpiricalTuning tune;
  std::vector<HiddenEffect> hidden;  // switched on in the data only (the analysis keeps the preset)
  std::string only;
  bool misses = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--shots") && i + 1 < argc) shots = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--balls") && i + 1 < argc) balls = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--no-locate")) tune.locateSpan = 0.0;
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--misses")) misses = true;
    else if (!std::strcmp(argv[i], "--window") && i + 1 < argc) tune.contactWindow = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--line-sigma") && i + 1 < argc) tune.contactLineSigma = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--cloth-penalty") && i + 1 < argc) tune.clothScalePenalty = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--effect") && i + 1 < argc) hidden.push_back(parseHiddenEffect(argv[++i]));
    else {
      std::fprintf(stderr, "usage: empirical_contacts [--shots N] [--seed S] [--balls 1|2] [--csv FILE]\n");
      return 2;
    }
  }
  const Condition conds[] = {{"600fps_1mm", 600, 0.001, false},
                             {"120fps_1mm", 120, 0.001, false},
                             {"600fps_0.5mm", 600, 0.0005, false},
                             {"50Hz_tracking", 50, 0.0, true}};
  std::vector<Row> rows;
  std::map<std::string, int> spurious;
  std::mt19937_64 rng(seed);
  for (int s = 0; s < shots; ++s) {
    const std::string text = scene(rng, balls);
    if (std::getenv("EMP_SCENES")) std::printf("shot %d: %s\n", s, text.c_str());
    const Scene sc = parseScene(text, "bench.json");
    Scene tsc = sc;
    applyHiddenEffects(tsc.model, hidden);
    EvolveOptions eo;
    eo.strikeBall = sc.strike ? sc.strike->ball : -1;
    const Simulation truth = simulate(tsc.model, tsc.struck(), eo);
    for (const Condition& cd : conds) {
      if (!only.empty() && only != cd.name) continue;
      SynthOptions so;
      so.fps = cd.fps, so.noise = cd.noise, so.seed = seed * 1000 + std::uint64_t(s);
      if (cd.tracking) so.round = 0.001, so.minMove = 0.002;
      FitCase c;
      c.name = "shot" + std::to_string(s);
      c.model = sc.model;
      c.before = sc.initial;
      c.measured = synthesize(tsc.model, truth, so);
      const ShotEmpirics e = measureShot(c, tune, &*sc.strike);
      // readings no true contact explains
      for (const MeasuredCushionContact& k : e.cushions) {
        bool real = false;
        for (const Event& ev : truth.events)
          real |= ev.type == EventType::BallCushion && ev.ball == k.ball && ev.cushion == k.cushion &&
              std::abs(ev.t - k.t) < 0.1;
        spurious[cd.name] += !real;
      }
      for (const Event& ev : truth.events) {
        if (ev.type != EventType::BallCushion) continue;
        Row r;
        r.cond = cd.name, r.shot = s, r.t = ev.t;
        const BallState b0 = truth.stateBefore(tsc.model, ev.ball, ev.t), b1 = truth.stateAt(tsc.model, ev.ball, ev.t);
        const Vec2 vin = b0.v, vout = b1.v;
        r.speedIn = vin.norm(), r.speedOut = vout.norm();
        r.vnIn = vin.dot(cushionNormal(ev.cushion));
        for (const Event& o : truth.events)
          r.corner |= &o != &ev && (o.type == EventType::BallCushion || o.type == EventType::BallBall) &&
              (o.ball == ev.ball || o.other == ev.ball) && std::abs(o.t - ev.t) < 0.1;
        const MeasuredCushionContact* best = nullptr;
        for (const MeasuredCushionContact& k : e.cushions)
          if (k.ball == ev.ball && k.cushion == ev.cushion && std::abs(k.t - ev.t) < 0.1 &&
              (!best || std::abs(k.t - ev.t) < std::abs(best->t - ev.t)))
            best = &k;
        if (!best && std::getenv("EMP_DEBUG")) {
          std::fprintf(stderr, "missed %s shot %d t %.4f cushion %d:", cd.name, s, ev.t, int(ev.cushion));
          for (const MeasuredCushionContact& k : e.cushions)
            if (std::abs(k.t - ev.t) < 0.5) std::fprintf(stderr, " [%.4f c%d b%d]", k.t, int(k.cushion), k.ball);
          std::fprintf(stderr, "\n%s\n", text.c_str());
        }
        if (best) {
          const MeasuredCushionContact& k = *best;
          r.found = true;
          r.dt = k.t - ev.t;
          r.timeOk = std::abs(r.dt) < 0.005;
          r.flagged = k.flagged();
          r.complete = k.in.ok && k.out.ok;
          if (r.complete) {
            r.errIn = k.in.v.norm() / vin.norm() - 1.0, r.errOut = k.out.v.norm() / vout.norm() - 1.0;
            r.angIn = angleBetween(k.in.v, vin) / kDeg, r.angOut = angleBetween(k.out.v, vout) / kDeg;
            r.good = std::abs(r.errIn) < 0.03 && std::abs(r.errOut) < 0.03 && r.angIn < 2 && r.angOut < 2 && r.timeOk;
            for (int a = 0; a < 2; ++a) {
              r.pullIn[a] = (k.in.v[a] - vin[a]) / k.in.sigma;
              r.pullOut[a] = (k.out.v[a] - vout[a]) / k.out.sigma;
            }
            // the truth's e and mu: Han's Eq. 26 (normal approach speed) and Eq. 27 (incidence)
            const Vec2 n = cushionNormal(ev.cushion);
            const double vn = vin.dot(n);
            const double eTrue = hanRailRestitution(vn),
                         muTrue = hanRailFriction(std::acos(std::clamp(vn / vin.norm(), -1.0, 1.0)));
            if (std::isfinite(k.e) && k.eSigma > 0) r.pullE = (k.e - eTrue) / k.eSigma;
            // mu only where the truth slid through the contact (a sticking one has no mu to read)
            Vec2 v = vin;
            Vec3 w = b0.w;
            const bool truthSticks =
                hanCushionImpact(sc.model.ball, sc.model.params.eps, eTrue, muTrue, v, w, n).sticking;
            if (!truthSticks && std::isfinite(k.mu) && !k.muLower && k.muSigma > 0)
              r.pullMu = (k.mu - muTrue) / k.muSigma;
          }
        }
        if (misses && (!r.good || std::abs(r.pullE) > 5.0) && r.speedIn >= 0.2) {
          std::fprintf(stderr, "miss %s shot %d t %.4f cushion %d vn %.3f: in (%.4f %.4f) out (%.4f %.4f) w (%.1f %.1f %.1f) slip in %.4f",
                       cd.name, s, ev.t, int(ev.cushion), r.vnIn, vin.x(), vin.y(), vout.x(), vout.y(), b0.w.x(),
                       b0.w.y(), b0.w.z(), std::hypot(vin.x() - sc.model.ball.R * b0.w.y(), vin.y() + sc.model.ball.R * b0.w.x()));
          if (best)
            std::fprintf(stderr,
                         "\n   read t %+.4f in (%.4f %.4f) s %.4f n %d out (%.4f %.4f) s %.4f n %d corner %d flag '%s' "
                         "cloth %.1f e %.3f (%.3f) win (%.1f %.1f %.1f)",
                         best->t - ev.t, best->in.v.x(), best->in.v.y(), best->in.sigma, best->in.samples,
                         best->out.v.x(), best->out.v.y(), best->out.sigma, best->out.samples, best->corner,
                         best->flag.c_str(), e.clothScale, best->e, best->eSigma, best->wIn.x(), best->wIn.y(),
                         best->wIn.z());
          std::fprintf(stderr, "\n   events:");
          for (const Event& o : truth.events)
            if ((o.ball == ev.ball || o.other == ev.ball) && std::abs(o.t - ev.t) < 0.6)
              std::fprintf(stderr, " %s@%+.3f", eventTypeName(o.type), o.t - ev.t);
          std::fprintf(stderr, "\n");
        }
        rows.push_back(r);
      }
    }
    std::fprintf(stderr, "shot %d/%d\r", s + 1, shots);
  }
  std::fprintf(stderr, "\n");

  // the table: per condition and incoming-speed band
  const double bands[][2] = {{0.0, 0.2}, {0.2, 0.5}, {0.5, 1.0}, {1.0, 2.0}, {2.0, 10.0}, {0.2, 10.0}};
  std::printf("%-14s %-10s %5s %7s %7s %7s %7s | %6s %6s %6s %6s %6s %6s\n", "condition", "v_in m/s", "n", "found",
              "time", "good", "corner", "pullIn", "pullOu", "pullE", "nE", "pullMu", "nMu");
  for (const Condition& cd : conds)
    for (const auto& bd : bands) {
      int n = 0, found = 0, time = 0, good = 0, corners = 0, nE = 0, nMu = 0, nV = 0;
      double sIn = 0, sOut = 0, sE = 0, sMu = 0;
      for (const Row& r : rows) {
        if (r.cond != cd.name || r.speedIn < bd[0] || r.speedIn >= bd[1]) continue;
        ++n, found += r.found, time += r.timeOk, good += r.good, corners += r.corner;
        if (r.complete) {
          ++nV;
          sIn += 0.5 * (r.pullIn[0] * r.pullIn[0] + r.pullIn[1] * r.pullIn[1]);
          sOut += 0.5 * (r.pullOut[0] * r.pullOut[0] + r.pullOut[1] * r.pullOut[1]);
        }
        if (std::isfinite(r.pullE)) ++nE, sE += r.pullE * r.pullE;
        if (std::isfinite(r.pullMu)) ++nMu, sMu += r.pullMu * r.pullMu;
      }
      if (!n) continue;
      char band[32];
      std::snprintf(band, sizeof band, bd[1] > 5 ? "%.1f+" : "%.1f-%.1f", bd[0], bd[1]);
      auto pct = [&](int k) { return 100.0 * k / n; };
      std::printf("%-14s %-10s %5d %6.1f%% %6.1f%% %6.1f%% %7d | %6.2f %6.2f %6.2f %6d %6.2f %6d\n", cd.name, band, n,
                  pct(found), pct(time), pct(good), corners, std::sqrt(sIn / std::max(nV, 1)),
                  std::sqrt(sOut / std::max(nV, 1)), std::sqrt(sE / std::max(nE, 1)), nE,
                  std::sqrt(sMu / std::max(nMu, 1)), nMu);
    }
  for (const Condition& cd : conds)
    std::printf("%-14s readings no true contact explains: %d\n", cd.name, spurious[cd.name]);
  if (!csv.empty()) {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    std::fprintf(
        f,
        "cond,shot,t,vn_in,speed_in,speed_out,corner,found,complete,flagged,good,dt,err_in,err_out,ang_in,ang_out,"
        "pull_in_x,pull_in_y,pull_out_x,pull_out_y,pull_e,pull_mu\n");
    for (const Row& r : rows)
      std::fprintf(f,
                   "%s,%d,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.3f,%.3f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f\n",
                   r.cond.c_str(), r.shot, r.t, r.vnIn, r.speedIn, r.speedOut, r.corner, r.found, r.complete, r.flagged,
                   r.good, r.dt, r.errIn, r.errOut, r.angIn, r.angOut, r.pullIn[0], r.pullIn[1], r.pullOut[0],
                   r.pullOut[1], r.pullE, r.pullMu);
    std::fclose(f);
  }
  return 0;
}
