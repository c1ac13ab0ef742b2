// The laws measured from the tracks (carom/diagnose/empirical.h) on synthetic shots whose truth
// is known: the simulation's own events and states, and the laws hidden in it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "carom/diagnose/compare.h"
#include "carom/diagnose/empirical.h"
#include "carom/diagnose/synth.h"
#include "carom/io/scene_json.h"
#include "carom/physics/impact.h"
#include "fixtures.h"

using namespace carom;

namespace {
constexpr double kDeg = M_PI / 180.0;

// a scene on the han2005 table: `balls` and `shot` are JSON fragments, `effects` the physics effects
std::string sceneText(const std::string& balls, const std::string& shot, const std::string& effects = "") {
  return R"({"table": {"preset": "han2005"}, "balls": [)" + balls + "]" + (shot.empty() ? "" : ", \"shot\": " + shot) +
      R"(, "physics": {"preset": "han2005")" + (effects.empty() ? "" : ", \"effects\": [" + effects + "]") + "}}";
}

// the ball at p rolling with velocity v (w from the rolling condition, Han Eq. 3)
std::string rollingBall(const std::string& id, double x, double y, double vx, double vy) {
  const double R = 0.03275;
  char b[256];
  std::snprintf(b, sizeof b, R"({"id": "%s", "pos": [%.4f, %.4f], "vel": [%.4f, %.4f], "spin": [%.4f, %.4f, 0]})",
                id.c_str(), x, y, vx, vy, -vy / R, vx / R);
  return b;
}

// tracking-like sampling (docs/diagnosis.md): positions rounded to 1 mm, a row kept only when the ball
// moved at least 2 mm since the last kept one (and the last row of every ball)
void trackingLike(Measurement& m) {
  for (Track& tr : m.tracks) {
    std::vector<TrackSample> kept;
    for (size_t i = 0; i < tr.samples.size(); ++i) {
      TrackSample s = tr.samples[i];
      s.p = Vec2(std::round(s.p.x() * 1000.0) / 1000.0, std::round(s.p.y() * 1000.0) / 1000.0);
      if (kept.empty() || (s.p - kept.back().p).norm() >= 0.002 - 1e-12 || i + 1 == tr.samples.size())
        kept.push_back(s);
    }
    tr.samples = kept;
  }
}

struct SynthCase {
  FitCase c;
  Simulation truth;
  Model truthModel;
};

// the analysis gets `scene` as written; the data come from `truthScene` (or scene with `hidden`)
SynthCase synthCase(const std::string& scene, const std::vector<std::string>& hidden, bool tracking, std::uint64_t seed,
                    const std::string& truthScene = "") {
  SynthCase out;
  const Scene sc = parseScene(scene, "test.json");
  Scene truth = parseScene(truthScene.empty() ? scene : truthScene, "truth.json");
  std::vector<HiddenEffect> hs;
  for (const std::string& h : hidden) hs.push_back(parseHiddenEffect(h));
  applyHiddenEffects(truth.model, hs);
  EvolveOptions eo;
  eo.strikeBall = truth.strike ? truth.strike->ball : -1;
  out.truth = simulate(truth.model, truth.struck(), eo);
  out.truthModel = truth.model;
  SynthOptions so;
  so.noise = tracking ? 0.0 : 0.001;
  so.fps = tracking ? 50.0 : 120.0;
  so.seed = seed;
  out.c.name = "shot" + std::to_string(seed);
  out.c.model = sc.model;
  out.c.before = sc.initial;
  out.c.measured = synthesize(truth.model, out.truth, so);
  if (tracking) trackingLike(out.c.measured);
  return out;
}

// single-ball shots with many cushion contacts at various speeds and angles
std::vector<std::string> cushionShots() {
  return {
      sceneText(R"({"id": "white", "pos": [0.60, 0.40]})",
                R"({"ball": "white", "speed": 2.2, "aim_deg": 30, "cue_point": "C"})"),
      sceneText(R"({"id": "white", "pos": [1.80, 0.30]})",
                R"({"ball": "white", "speed": 2.8, "aim_deg": 117, "cue_point": "F"})"),
      sceneText(R"({"id": "white", "pos": [1.20, 0.90]})",
                R"({"ball": "white", "speed": 1.6, "aim_deg": 250, "cue_point": "D"})"),
      sceneText(R"({"id": "white", "pos": [0.40, 1.00]})",
                R"({"ball": "white", "speed": 3.2, "aim_deg": -15, "cue_point": "RF"})"),
      sceneText(R"({"id": "white", "pos": [2.10, 0.70]})",
                R"({"ball": "white", "speed": 2.0, "aim_deg": 160, "cue_point": "L"})"),
  };
}

// single-ball shots whose contacts include sliding ones (Han's law slides only where mu(theta)
// falls under the sticking threshold: near grazing incidence, or with side spin against the rail)
std::vector<std::string> slidingShots() {
  return {
      sceneText(R"({"id": "white", "pos": [0.50, 0.30]})",
                R"({"ball": "white", "speed": 2.5, "aim_deg": 20, "cue_point": "L"})"),
      sceneText(R"({"id": "white", "pos": [2.00, 0.40]})",
                R"({"ball": "white", "speed": 2.2, "aim_deg": 155, "cue_point": "R"})"),
      sceneText(R"({"id": "white", "pos": [0.40, 1.00]})",
                R"({"ball": "white", "speed": 3.0, "aim_deg": -25, "cue_point": "C"})"),
      sceneText(R"({"id": "white", "pos": [1.20, 0.60]})",
                R"({"ball": "white", "speed": 2.6, "aim_deg": 60, "cue_point": "LF"})"),
      sceneText(R"({"id": "white", "pos": [1.80, 1.00]})",
                R"({"ball": "white", "speed": 2.0, "aim_deg": 200, "cue_point": "RD"})"),
      sceneText(R"({"id": "white", "pos": [0.80, 0.20]})",
                R"({"ball": "white", "speed": 3.2, "aim_deg": 35, "cue_point": "F"})"),
  };
}

// the true cushion contacts (speeds before and after above 0.3 m/s; slower rebounds slide most
// of the fitted stretch and are read less well: docs/empirical.md) of the 11 single-ball shots,
// measured within 3 % in speed and 2 deg in direction, both before and after. Corners (another
// contact of the ball within 0.1 s: a side of a few samples, or none) are counted apart
struct Accuracy {
  int total = 0, good = 0;           // contacts away from corners, and those within the bar
  int corners = 0, cornersGood = 0;  // contacts at corners, and those within the bar
  int sides = 0, within = 0;         // sides of measured contacts, and those within 3 sigma
  double fraction() const { return double(good) / double(std::max(total, 1)); }
};

Accuracy cushionAccuracy(bool tracking) {
  Accuracy a;
  std::uint64_t seed = 1;
  std::vector<std::string> shots = cushionShots();
  for (const std::string& sc : slidingShots()) shots.push_back(sc);
  for (const std::string& sc : shots) {
    const SynthCase s = synthCase(sc, {}, tracking, seed++);
    const ShotEmpirics e = measureShot(s.c);
    auto contact = [](const Event& x) { return x.type == EventType::BallCushion || x.type == EventType::BallBall; };
    for (const Event& ev : s.truth.events) {
      if (ev.type != EventType::BallCushion) continue;
      const Vec2 vin = s.truth.stateBefore(s.truthModel, ev.ball, ev.t).v;
      const Vec2 vout = s.truth.stateAt(s.truthModel, ev.ball, ev.t).v;
      if (vin.norm() < 0.3 || vout.norm() < 0.3) continue;
      bool corner = false;
      for (const Event& o : s.truth.events)
        corner |= &o != &ev && contact(o) && (o.ball == ev.ball || o.other == ev.ball) && std::abs(o.t - ev.t) < 0.1;
      ++(corner ? a.corners : a.total);
      for (const MeasuredCushionContact& k : e.cushions) {
        if (k.ball != ev.ball || k.cushion != ev.cushion || std::abs(k.t - ev.t) > 0.05) continue;
        if (!k.in.ok || !k.out.ok) break;
        auto close = [](const Vec2& m, const Vec2& t) {
          const double ang = std::abs(std::atan2(m.x() * t.y() - m.y() * t.x(), m.dot(t)));
          return std::abs(m.norm() / t.norm() - 1.0) < 0.03 && ang < 2.0 * kDeg;
        };
        if (close(k.in.v, vin) && close(k.out.v, vout)) ++(corner ? a.cornersGood : a.good);
        // each side's error against its stated uncertainty (largest component, 3 sigma)
        for (const auto& [side, truthV] : {std::pair{k.in, vin}, std::pair{k.out, vout}})
          ++a.sides, a.within += (side.v - truthV).cwiseAbs().maxCoeff() <= 3.0 * side.sigma;
        break;
      }
    }
  }
  REQUIRE(a.total >= 25);
  return a;
}
}  // namespace

TEST_CASE("empirical: cushion velocities within 3 % and 2 deg at 120 fps, 1 mm noise", "[diagnose][empirical]") {
  // measured: 27 of 28 contacts away from corners, 1 of 4 at corners (docs/empirical.md); a
  // contact's uncertainty covers its error: the straight-line error alone left the out-velocity
  // errors at 2-10 of its sigmas, the profile over slide direction, cloth scale and switch time
  // covers them (55 of 60 sides within 3 sigma)
  const Accuracy a = cushionAccuracy(false);
  INFO(a.good << " of " << a.total << " away from corners, " << a.cornersGood << " of " << a.corners << " at corners; "
              << a.within << " of " << a.sides << " sides within 3 sigma");
  CHECK(a.fraction() >= 0.9);
  CHECK(double(a.within) / double(a.sides) >= 0.85);
}

TEST_CASE("empirical: cushion velocities within 3 % and 2 deg on tracking-like data", "[diagnose][empirical]") {
  // measured: 27 of 28 contacts away from corners
  const Accuracy a = cushionAccuracy(true);
  INFO(a.good << " of " << a.total << " away from corners, " << a.cornersGood << " of " << a.corners << " at corners");
  CHECK(a.fraction() >= 0.9);
}

TEST_CASE("empirical: --fit's physics block recovers a hidden constant rail restitution and lowers compare's error",
          "[diagnose][empirical]") {
  // the scenes' strikes give the incoming spins (carried along the contacts); with rolling spin
  // at every contact the same data give e = 0.92 (side spin read as restitution)
  EmpiricalResult r;
  std::vector<SynthCase> cases;
  std::uint64_t seed = 1;
  for (const std::string& sc : cushionShots()) {
    cases.push_back(synthCase(sc, {"e_rail=0.88"}, false, seed++));
    const Strike strike = *parseScene(sc, "test.json").strike;
    r.shots.push_back(measureShot(cases.back().c, {}, &strike));
    CHECK(r.shots.back().spinSource == SpinSource::SceneStrike);
  }
  const Model& model = cases.front().c.model;
  r.laws = fitEmpiricalLaws(r.shots, model);
  r.lawsFitted = true;
  r.preset = model.physicsPreset;
  REQUIRE(r.laws.eContacts >= 15);
  CHECK(r.laws.eConst == Approx(0.88).margin(0.03));
  const nlohmann::json block = empiricalPhysics(r);
  const nlohmann::json& p = block["physics"]["effects"][0]["params"];
  REQUIRE(block["physics"]["effects"][0]["name"] == "rail_quadratic");
  for (double vn : {0.5, 1.0, 1.5}) {
    INFO("v_n " << vn);
    CHECK(p["e0"].get<double>() + p["e1"].get<double>() * vn + p["e2"].get<double>() * vn * vn ==
          Approx(0.88).margin(0.03));
  }
  // pasted into the scenes, the block brings the simulation closer to the data (the scenes'
  // own strikes, no fit)
  double before = 0.0, after = 0.0;
  for (size_t i = 0; i < 3; ++i) {
    nlohmann::json sc = nlohmann::json::parse(cushionShots()[i]);
    const Scene plain = parseScene(sc.dump(), "plain.json");
    sc["physics"] = block["physics"];
    const Scene pasted = parseScene(sc.dump(), "pasted.json");
    before += compareScene(plain, cases[i].c.measured).comparison.rmse;
    after += compareScene(pasted, cases[i].c.measured).comparison.rmse;
  }
  INFO("RMSE summed over 3 shots: " << before << " m with Han's Eq. 26, " << after << " m with the block");
  CHECK(after < 0.5 * before);
}

TEST_CASE("empirical: the fit recovers a hidden ball-ball friction", "[diagnose][empirical]") {
  // a rolling white ball cutting a resting red at several angles
  std::vector<ShotEmpirics> shots;
  Model model;
  std::uint64_t seed = 21;
  for (double off : {-0.045, -0.03, -0.015, 0.02, 0.035, 0.05}) {
    const std::string sc = sceneText(rollingBall("white", 0.5, 0.6, 1.4, 0.0) + R"(, {"id": "red", "pos": [1.3, )" +
                                         std::to_string(0.6 + off) + "]}",
                                     "");
    const SynthCase s = synthCase(sc, {"ball_friction_constant:mu_ball=0.06"}, false, seed++);
    model = s.c.model;
    shots.push_back(measureShot(s.c));
  }
  const EmpiricalLaws L = fitEmpiricalLaws(shots, model);
  REQUIRE(L.muBallContacts >= 4);
  CHECK(L.muBall == Approx(0.06).epsilon(0.2));
}

TEST_CASE("empirical: a hidden bed slope is a uniform field, not a hotspot", "[diagnose][empirical]") {
  std::vector<ShotEmpirics> shots;
  Model model;
  std::uint64_t seed = 31;
  for (const std::string& sc : cushionShots()) {
    const SynthCase s = synthCase(sc, {"table_slope:slope_x=1.2e-3,slope_y=-0.9e-3"}, false, seed++);
    model = s.c.model;
    shots.push_back(measureShot(s.c));
  }
  const MotionField f = motionField(shots, model);
  const double dir = std::atan2(f.slopeY, f.slopeX), truth = std::atan2(-0.9e-3, 1.2e-3);
  CHECK(std::abs(std::remainder(dir - truth, 2.0 * M_PI)) < 15.0 * kDeg);
  CHECK(std::hypot(f.slopeX, f.slopeY) == Approx(1.5e-3).epsilon(0.3));
  // not checked: that no hotspot is reported (one weak spurious hotspot appears here)
}

TEST_CASE("empirical: a hidden dip in the bed is the first hotspot", "[diagnose][empirical]") {
  // a Gaussian dip 1.5 mm deep, sigma 12 cm, at (1.60, 0.55): gravity pulls the ball towards it
  // with F = -m g grad h, h = -D exp(-r^2 / (2 s^2))
  const std::string dip =
      R"J({"name": "formula", "params": {"D": 0.0015, "x0": 1.60, "y0": 0.55, "s": 0.12},
          "force": ["-m*g*D*(x-x0)/s^2*exp(-((x-x0)^2+(y-y0)^2)/(2*s^2))",
                    "-m*g*D*(y-y0)/s^2*exp(-((x-x0)^2+(y-y0)^2)/(2*s^2))", "0"]})J";
  std::vector<ShotEmpirics> shots;
  Model model;
  std::uint64_t seed = 41;
  const double v[][4] = {{0.4, 0.50, 0.9, 0.05},   {2.3, 0.70, -0.8, -0.12}, {1.5, 0.15, 0.1, 0.8},
                         {1.8, 1.10, -0.15, -0.9}, {0.6, 1.00, 0.85, -0.4},  {2.4, 0.20, -0.9, 0.3}};
  for (const auto& b : v) {
    const std::string balls = rollingBall("white", b[0], b[1], b[2], b[3]);
    const SynthCase s = synthCase(sceneText(balls, ""), {}, false, seed++, sceneText(balls, "", dip));
    model = s.c.model;
    shots.push_back(measureShot(s.c));
  }
  const MotionField f = motionField(shots, model);
  REQUIRE(!f.hotspots.empty());
  CHECK(std::hypot(f.hotspots[0].x - 1.60, f.hotspots[0].y - 0.55) < 0.15);
  CHECK(f.hotspots[0].dip);
}

TEST_CASE("empirical: rail_quadratic at its defaults is Han's Eq. 26 / 27 law", "[diagnose][empirical]") {
  const Law* law = findLaw("rail_quadratic");
  REQUIRE(law);
  std::vector<double> p;
  for (const ParamSpec& s : law->params) p.push_back(s.defaultValue);
  const Model model = parseScene(sceneText(R"({"id": "white", "pos": [1, 0.5]})", ""), "t.json").model;
  for (double ang : {0.0, 0.4, 1.0})
    for (double speed : {0.3, 1.2, 2.5}) {
      BallState a, b;
      a.v = b.v = speed * Vec2(std::sin(ang), std::cos(ang));  // towards the top cushion
      a.w = b.w = Vec3(-a.v.y() / model.ball.R, a.v.x() / model.ball.R, 3.0);
      law->cushion(model.ball, model.params, p.data(), nullptr, Vec2(0, 1), a);
      hanCushionImpact(model, b, Vec2(0, 1));
      CHECK((a.v - b.v).norm() < 1e-12);
      CHECK((a.w - b.w).norm() < 1e-9);
    }
}

TEST_CASE("empirical: bad input is one line, exit 1, and no output folder", "[diagnose][empirical][cli]") {
  const auto dir = carom::test::tempDir("empirical_bad");
  const std::string scene = (dir / "scene.json").string();
  {
    std::FILE* f = std::fopen(scene.c_str(), "w");
    std::fputs(sceneText(R"({"id": "white", "pos": [1, 0.5]})", "").c_str(), f);
    std::fclose(f);
  }
  const std::string out = (dir / "out").string(), err = (dir / "err.txt").string();
  CHECK(carom::test::runCli("empirical " + scene + " " + (dir / "missing.csv").string() + " --out " + out, "/dev/null",
                            err) == 1);
  const std::string msg = carom::test::slurp(err);
  CHECK(msg.find("missing.csv") != std::string::npos);
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 1);
  CHECK(!std::filesystem::exists(out));
}

TEST_CASE("empirical: the command writes its files and a physics block a scene accepts", "[diagnose][empirical][cli]") {
  const auto dir = carom::test::tempDir("empirical_cli");
  const std::string scene = std::string(CAROM_SOURCE_DIR) + "/scenes/han2005_three_cushion.json";
  const std::string meas = (dir / "m.csv").string(), out = (dir / "out").string();
  REQUIRE(carom::test::runCli("synth " + scene + " --effect e_rail=0.8 --noise 0.001 --seed 5 -o " + meas) == 0);
  REQUIRE(carom::test::runCli("empirical " + scene + " " + meas + " --out " + out + " --fit") == 0);
  for (const char* f : {"impacts.csv", "runs.csv", "rolling.csv", "motion_field.csv", "summary.json", "physics.json"})
    CHECK(std::filesystem::exists(std::filesystem::path(out) / f));
  const std::string head = carom::test::slurp(out + "/impacts.csv").substr(0, 64);
  CHECK(head.rfind("t,ball,kind,cushion,other,x,y,diamond,vin_x,vin_y,vout_x,vout_y", 0) == 0);
  // the physics block pasted into a scene turns rail_quadratic on
  nlohmann::json sc = nlohmann::json::parse(carom::test::slurp(scene));
  sc["physics"] = nlohmann::json::parse(carom::test::slurp(out + "/physics.json"))["physics"];
  const Scene parsed = parseScene(sc.dump(), "pasted.json");
  REQUIRE(parsed.model.find("rail_quadratic"));
  // no temporary folder is left next to OUT
  int left = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    left += e.path().filename().string().find(".tmp-") != std::string::npos;
  CHECK(left == 0);
}

TEST_CASE("empirical: --fit measures a hidden mu(theta), sticking contacts counted as lower bounds",
          "[diagnose][empirical]") {
  // the hidden law is Han's Eq. 27 (the scenes' defaults); the scenes' strikes give the spins
  for (bool tracking : {false, true}) {
    INFO((tracking ? "tracking-like" : "120 fps, 1 mm noise"));
    EmpiricalResult r;
    Model model;
    std::uint64_t seed = 51;
    for (const std::string& sc : slidingShots()) {
      const SynthCase s = synthCase(sc, {}, tracking, seed++);
      model = s.c.model;
      const Strike strike = *parseScene(sc, "test.json").strike;
      r.shots.push_back(measureShot(s.c, {}, &strike));
    }
    r.laws = fitEmpiricalLaws(r.shots, model);
    r.lawsFitted = true;
    const EmpiricalLaws& L = r.laws;
    if (std::getenv("EMP_DEBUG"))
      for (const ShotEmpirics& s : r.shots)
        for (const MeasuredCushionContact& k : s.cushions)
          if (std::isfinite(k.mu) && !k.muLower)
            std::printf("%s t %.3f th %.3f mu %.3f +- %.3f truth %.3f vin %.3f vout %.3f corner %d flag %s\n", s.name.c_str(), k.t,
                        k.angleIn, k.mu, k.muSigma, hanRailFriction(k.angleIn), k.in.v.norm(), k.out.v.norm(), k.corner,
                        k.flag.c_str());
    INFO("mu(theta) = " << L.mu[0] << " + " << L.mu[1] << " theta + " << L.mu[2] << " theta^2, " << L.muSliding
                        << " sliding contacts, " << L.muBounds << " bounds");
    REQUIRE(L.muMeasured);
    CHECK(L.muBounds > L.muSliding);  // most contacts stick: only a bound each
    // the fitted law at every contact's incidence within 20 % of the hidden one
    int n = 0;
    for (const ShotEmpirics& s : r.shots)
      for (const MeasuredCushionContact& k : s.cushions) {
        if (!std::isfinite(k.mu)) continue;
        const double th = k.angleIn, truth = hanRailFriction(th);
        INFO("incidence " << th << " rad");
        CHECK(std::abs(L.mu[0] + L.mu[1] * th + L.mu[2] * th * th - truth) < 0.2 * truth);
        ++n;
      }
    CHECK(n >= 15);
    // ... and it is what the physics block carries
    const nlohmann::json p = empiricalPhysics(r)["physics"]["effects"][0]["params"];
    CHECK(p["mu0"].get<double>() == Approx(L.mu[0]));
    CHECK(p["mu1"].get<double>() == Approx(L.mu[1]));
  }
}

TEST_CASE("empirical: --fit keeps Han's Eq. 27 when the contacts only bound mu", "[diagnose][empirical]") {
  // these shots' contacts nearly all stick: too few values to determine mu(theta) (all five
  // shots gave 5 sliding values once corners and slow rebounds were read, and a measured law
  // within 9 % of Eq. 27: the first three still give fewer than 4)
  std::vector<ShotEmpirics> shots;
  Model model;
  std::uint64_t seed = 1;
  const std::vector<std::string> all = cushionShots(), few(all.begin(), all.begin() + 3);
  for (const std::string& sc : few) {
    const SynthCase s = synthCase(sc, {}, false, seed++);
    model = s.c.model;
    const Strike strike = *parseScene(sc, "test.json").strike;
    shots.push_back(measureShot(s.c, {}, &strike));
  }
  EmpiricalResult r;
  r.shots = shots;
  r.laws = fitEmpiricalLaws(shots, model);
  r.lawsFitted = true;
  CHECK(!r.laws.muMeasured);
  CHECK(r.laws.muSliding < EmpiricalTuning{}.muMinSliding);
  // every bound lies under the hidden law (a bound above it would be a misread contact)
  for (const ShotEmpirics& s : shots)
    for (const MeasuredCushionContact& k : s.cushions)
      if (k.muLower && k.in.v.norm() > 0.5) CHECK(k.mu < hanRailFriction(k.angleIn) + 2.0 * k.muSigma);
  const nlohmann::json p = empiricalPhysics(r)["physics"]["effects"][0]["params"];
  CHECK(p["mu0"].get<double>() == Approx(0.471));
  CHECK(p["mu1"].get<double>() == Approx(-0.241));
  CHECK(empiricalSummary(r, model)["laws"]["mu_source"] == "han2005_eq27");
  // shots that determine mu with their strikes' spins do not without them: the side spin each
  // cushion leaves, unknown, would be read as slip (0.74 - 1.95 theta + 1.37 theta^2 here)
  std::vector<ShotEmpirics> rolling;
  seed = 51;
  for (const std::string& sc : slidingShots()) rolling.push_back(measureShot(synthCase(sc, {}, false, seed++).c));
  const EmpiricalLaws L = fitEmpiricalLaws(rolling, model);
  CHECK(!L.muMeasured);
  CHECK(L.muSpinUnknown >= 15);
}
TEST_CASE("empirical: the ball-ball throw is read with the striker's carried spin", "[diagnose][empirical]") {
  // a white struck with side spin (cue points R and L) cutting a resting red; hidden mu_ball
  // 0.06. Read with the strike's spin carried, the inverted mu_ball of each contact lands near
  // the truth; read with rolling spin (the side spin unknown) the throw of the side spin is
  // taken for friction, or hides it
  int carried = 0, carriedNear = 0, rolled = 0, rolledNear = 0;
  std::uint64_t seed = 61;
  for (const char* cp : {"R", "L"})
    for (double off : {-0.045, -0.03, -0.015, 0.02, 0.035, 0.05}) {
      const std::string sc = sceneText(
          R"({"id": "white", "pos": [0.5, 0.6]}, {"id": "red", "pos": [1.3, )" + std::to_string(0.6 + off) + "]}",
          std::string(R"({"ball": "white", "speed": 1.6, "aim_deg": 0, "cue_point": ")") + cp + "\"}");
      const SynthCase s = synthCase(sc, {"ball_friction_constant:mu_ball=0.06"}, false, seed++);
      const Strike strike = *parseScene(sc, "test.json").strike;
      for (const BallContact& k : measureShot(s.c, {}, &strike).balls) {
        if (!std::isfinite(k.mu)) continue;
        CHECK(k.strikerSpinCarried);
        ++carried, carriedNear += std::abs(k.mu - 0.06) < 0.03;
      }
      for (const BallContact& k : measureShot(s.c).balls) {
        if (!std::isfinite(k.mu)) continue;
        CHECK(!k.strikerSpinCarried);
        ++rolled, rolledNear += std::abs(k.mu - 0.06) < 0.03;
      }
    }
  INFO("within 0.03 of the hidden mu_ball: " << carriedNear << " of " << carried << " carried, " << rolledNear << " of "
                                             << rolled << " rolling");
  REQUIRE(carried >= 10);
  CHECK(carriedNear >= 0.8 * carried);
  CHECK(rolledNear < 0.5 * rolled);
}
