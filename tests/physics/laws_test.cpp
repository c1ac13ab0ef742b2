// Built-in laws against their closed forms, and properties over the whole registry: impacts never
// add energy and are mirror symmetric, motion laws with zero parameters do nothing, dissipative
// motion laws never have positive power.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "carom/physics/impact.h"
#include "carom/physics/law.h"
#include "carom/physics/law_table.h"
#include "carom/physics/model.h"
#include "fixtures.h"

using namespace carom;

namespace {
const BallSpec kBall{};       // han2005 balls
const PhysicsParams kBase{};  // han2005 baseline values
constexpr double kDeg = M_PI / 180.0;

std::vector<const Law*> lawsOfKind(LawKind kind) {
  std::vector<const Law*> out;
  for (const Law* l : registeredLaws())
    if (l->kind == kind) out.push_back(l);
  return out;
}

std::vector<double> defaults(const Law& l) {
  std::vector<double> p;
  for (const ParamSpec& s : l.params) p.push_back(s.defaultValue);
  return p;
}

double energy(const BallState& b) { return kineticEnergy(b, kBall.m, kBall.inertia()); }

// reflection in the vertical plane through the origin containing `axis` (a horizontal unit
// vector): velocities reflect, angular velocities (pseudovectors) reflect and change sign
Vec3 reflect(const Vec3& x, const Vec3& across) { return x - 2.0 * x.dot(across) * across; }
void mirror(BallState& b, const Vec3& across) {
  b.v = xy(reflect(lift(b.v), across));
  b.w = -reflect(b.w, across);
}

// ball 1 at v = V (cos cut, sin cut) into ball 2 at rest on the +x side; top spin in units of
// V/R (1 = rolling), wz in rad/s
std::pair<BallState, BallState> cutShot(double V, double cutDeg, double top = 0.0, double wz = 0.0) {
  BallState b1, b2;
  b1.p = Vec2(1.0, 0.6);
  b2.p = b1.p + Vec2(2.0 * kBall.R, 0.0);
  b1.v = V * Vec2(std::cos(cutDeg * kDeg), std::sin(cutDeg * kDeg));
  b1.w = top * Vec3(-b1.v.y(), b1.v.x(), 0.0) / kBall.R + Vec3(0, 0, wz);
  return {b1, b2};
}
}  // namespace

TEST_CASE("the registry holds the built-in impact laws", "[physics][laws]") {
  for (const char* name : {"mathavan2010", "ball_friction_constant", "ball_friction_alciatore"})
    REQUIRE(findLaw(name) != nullptr);
  CHECK(findLaw("mathavan2010")->kind == LawKind::CushionImpact);
  CHECK(findLaw("ball_friction_constant")->kind == LawKind::BallImpact);
  CHECK(findLaw("ball_friction_alciatore")->kind == LawKind::BallImpact);
  for (const Law* l : registeredLaws()) {
    CHECK(std::string(l->source).size() > 0);
    for (const ParamSpec& s : l->params) {
      CHECK(s.lo <= s.defaultValue);
      CHECK(s.defaultValue <= s.hi);
    }
  }
}

TEST_CASE("cushion impact laws never add energy and are mirror symmetric", "[physics][laws]") {
  for (const Law* law : lawsOfKind(LawKind::CushionImpact)) {
    INFO(law->name);
    const std::vector<double> p = defaults(*law);
    int count = 0;
    for (Cushion c : {Cushion::Right, Cushion::Bottom}) {
      const Vec2 n = cushionNormal(c);
      const Vec2 t(-n.y(), n.x());
      for (double speed : {0.05, 0.3, 1.0, 2.5, 5.0})
        for (double angDeg = -85; angDeg <= 85; angDeg += 17)
          for (double wx : {-60.0, 0.0, 45.0})
            for (double wy : {-60.0, 0.0, 45.0})
              for (double wz : {-80.0, 0.0, 70.0}) {
                const double a = angDeg * kDeg;
                BallState b;
                b.v = speed * (std::cos(a) * n + std::sin(a) * t);
                b.w = Vec3(wx, wy, wz);
                BallState m = b;
                mirror(m, lift(t));
                const double e0 = energy(b);
                law->cushion(kBall, kBase, p.data(), nullptr, n, b);
                law->cushion(kBall, kBase, p.data(), nullptr, n, m);
                CHECK(energy(b) <= e0 * (1.0 + 1e-9) + 1e-15);
                mirror(m, lift(t));
                CHECK((m.v - b.v).norm() <= 1e-9 * (1.0 + b.v.norm()));
                CHECK((m.w - b.w).norm() <= 1e-9 * (1.0 + b.w.norm()));
                ++count;
              }
    }
    CHECK(count == 2 * 5 * 11 * 27);
  }
}

TEST_CASE("ball impact laws never add energy and are mirror symmetric", "[physics][laws]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Law* law : lawsOfKind(LawKind::BallImpact)) {
    INFO(law->name);
    const std::vector<double> p = defaults(*law);
    for (int k = 0; k < 4000; ++k) {
      // random line of centres, velocities up to 5 m/s, spins up to 150 rad/s
      const double phi = M_PI * u(rng);
      const Vec2 n(std::cos(phi), std::sin(phi));
      BallState b1, b2;
      b1.p = Vec2(1.2, 0.6);
      b2.p = b1.p + 2.0 * kBall.R * n;
      b1.v = 5.0 * Vec2(u(rng), u(rng));
      b2.v = (k % 3 == 0) ? Vec2::Zero() : Vec2(2.0 * Vec2(u(rng), u(rng)));
      b1.w = 150.0 * Vec3(u(rng), u(rng), u(rng));
      b2.w = (k % 2 == 0) ? Vec3::Zero() : Vec3(150.0 * Vec3(u(rng), u(rng), u(rng)));
      // the mirror image in the line of centres
      const Vec3 across = Vec3(-n.y(), n.x(), 0.0);
      BallState m1 = b1, m2 = b2;
      mirror(m1, across);
      mirror(m2, across);
      const double e0 = energy(b1) + energy(b2);
      law->ballBall(kBall, kBase, p.data(), b1, b2);
      law->ballBall(kBall, kBase, p.data(), m1, m2);
      CHECK(energy(b1) + energy(b2) <= e0 * (1.0 + 1e-12) + 1e-15);
      mirror(m1, across);
      mirror(m2, across);
      CHECK((m1.v - b1.v).norm() <= 1e-9);
      CHECK((m2.v - b2.v).norm() <= 1e-9);
      CHECK((m1.w - b1.w).norm() <= 1e-7);
      CHECK((m2.w - b2.w).norm() <= 1e-7);
    }
  }
}

TEST_CASE("ball impact laws conserve the pair's momentum; head-on spinless hits have no throw", "[physics][laws]") {
  for (const Law* law : lawsOfKind(LawKind::BallImpact)) {
    INFO(law->name);
    const std::vector<double> p = defaults(*law);
    for (double V : {0.2, 1.0, 3.0}) {
      auto [b1, b2] = cutShot(V, 0.0);
      law->ballBall(kBall, kBase, p.data(), b1, b2);
      CHECK(b2.v.y() == 0.0);
      CHECK(b1.v.y() == 0.0);
      CHECK(b2.v.x() == Approx(0.5 * (1.0 + kBase.e_ball) * V));
      CHECK(b2.w.norm() == 0.0);
      // a cut: total momentum is kept
      auto [c1, c2] = cutShot(V, 35.0, 0.5, 20.0);
      const Vec2 before = c1.v + c2.v;
      law->ballBall(kBall, kBase, p.data(), c1, c2);
      CHECK((c1.v + c2.v - before).norm() < 1e-12);
    }
  }
}

TEST_CASE("ball friction with zero mu is Han Eq. 11", "[physics][laws]") {
  const Law* constant = findLaw("ball_friction_constant");
  const Law* alciatore = findLaw("ball_friction_alciatore");
  const double zeroMu[] = {0.0};
  const double zeroAbc[] = {0.0, 0.0, 1.0};
  for (double cut : {0.0, 20.0, 45.0, 70.0})
    for (double top : {-1.0, 0.0, 1.0})
      for (double wz : {-50.0, 0.0, 30.0}) {
        auto [h1, h2] = cutShot(1.3, cut, top, wz);
        auto [f1, f2] = cutShot(1.3, cut, top, wz);
        auto [g1, g2] = cutShot(1.3, cut, top, wz);
        hanBallBallImpact(kBase.e_ball, h1.p, h1.v, h2.p, h2.v);
        constant->ballBall(kBall, kBase, zeroMu, f1, f2);
        alciatore->ballBall(kBall, kBase, zeroAbc, g1, g2);
        for (const auto* pair : {&f1, &g1}) CHECK((pair->v - h1.v).norm() < 1e-14);
        CHECK((f2.v - h2.v).norm() < 1e-14);
        CHECK((g2.v - h2.v).norm() < 1e-14);
        CHECK((f1.w - h1.w).norm() == 0.0);
        CHECK((g2.w - h2.w).norm() == 0.0);
      }
}

TEST_CASE("a cut shot with friction throws the object ball by the closed-form angle", "[physics][laws]") {
  // tan(throw) = Pt_y / Pn with Pn = (1 + e) m V cos(cut) / 2, Pt = min(mu Pn, m |s0| / 7) and
  // the contact slip s0 = (V sin(cut), -top V cos(cut)) (tangential, vertical), docs/laws.md
  auto closedForm = [](double V, double cutDeg, double top, double mu) {
    const double c = std::cos(cutDeg * kDeg), s = std::sin(cutDeg * kDeg);
    const double slip = V * std::sqrt(s * s + top * top * c * c);
    const double Pn = 0.5 * (1.0 + kBase.e_ball) * kBall.m * V * c;
    const double Pt = std::min(mu * Pn, kBall.m * slip / 7.0);
    return std::atan(Pt * V * s / slip / Pn) / kDeg;
  };
  const Law* constant = findLaw("ball_friction_constant");
  const Law* alciatore = findLaw("ball_friction_alciatore");
  const std::vector<double> pc = defaults(*constant), pa = defaults(*alciatore);
  for (double V : {0.5, 1.0, 2.0, 4.0})
    for (double cut : {5.0, 15.0, 30.0, 45.0, 60.0, 80.0})
      for (double top : {0.0, 1.0, -0.5}) {
        auto [b1, b2] = cutShot(V, cut, top);
        constant->ballBall(kBall, kBase, pc.data(), b1, b2);
        const double throwDeg = std::atan2(b2.v.y(), b2.v.x()) / kDeg;
        CHECK(throwDeg == Approx(closedForm(V, cut, top, 0.06)).epsilon(1e-9));
        auto [a1, a2] = cutShot(V, cut, top);
        alciatore->ballBall(kBall, kBase, pa.data(), a1, a2);
        const double c = std::cos(cut * kDeg), s = std::sin(cut * kDeg);
        const double vRel = V * std::sqrt(s * s + top * top * c * c);
        const double mu = 9.951e-3 + 0.108 * std::exp(-1.088 * vRel);
        CHECK(std::atan2(a2.v.y(), a2.v.x()) / kDeg == Approx(closedForm(V, cut, top, mu)).epsilon(1e-9));
      }
  // the numbers: a stun half-ball-ish cut at 1 m/s throws by a few degrees
  auto [b1, b2] = cutShot(1.0, 30.0);
  constant->ballBall(kBall, kBase, pc.data(), b1, b2);
  CHECK(std::atan2(b2.v.y(), b2.v.x()) / kDeg == Approx(std::atan(0.06) / kDeg));  // 3.43 deg
  auto [a1, a2] = cutShot(1.0, 30.0);
  alciatore->ballBall(kBall, kBase, pa.data(), a1, a2);
  CHECK(std::atan2(a2.v.y(), a2.v.x()) / kDeg == Approx(4.15).margin(0.01));
  // a small cut sticks: throw = atan(2 tan(cut) / (7 (1 + e)))
  auto [s1, s2] = cutShot(1.0, 5.0);
  constant->ballBall(kBall, kBase, pc.data(), s1, s2);
  CHECK(std::atan2(s2.v.y(), s2.v.x()) == Approx(std::atan(2.0 * std::tan(5.0 * kDeg) / (7.0 * (1.0 + kBase.e_ball)))));
  // a rolling cue ball throws less than a stun one (the slip is partly vertical)
  CHECK(closedForm(1.0, 30.0, 1.0, 0.06) < closedForm(1.0, 30.0, 0.0, 0.06));
}

TEST_CASE("ball friction transfers spin and outside English cancels throw", "[physics][laws]") {
  const Law* constant = findLaw("ball_friction_constant");
  const std::vector<double> p = defaults(*constant);
  // a straight hit with side spin throws the object ball (spin-induced throw) and gives it
  // spin of the opposite sense about z
  auto [b1, b2] = cutShot(1.0, 0.0, 0.0, 30.0);
  constant->ballBall(kBall, kBase, p.data(), b1, b2);
  CHECK(std::abs(b2.v.y()) > 0.0);
  CHECK(b2.w.z() * 30.0 < 0.0);  // like meshing gears, the object ball turns the other way
  // gearing outside English: wz R = -V sin(cut) leaves no slip, so no throw at all
  const double cut = 30.0, V = 1.0;
  auto [g1, g2] = cutShot(V, cut, 0.0, -V * std::sin(cut * kDeg) / kBall.R);
  constant->ballBall(kBall, kBase, p.data(), g1, g2);
  CHECK(g2.v.y() == Approx(0.0).margin(1e-15));
}

TEST_CASE("mathavan2010: frictionless it is e_e along the normal", "[physics][laws]") {
  const Law* law = findLaw("mathavan2010");
  for (double ee : {0.3, 0.7, 0.98, 1.0})
    for (double V : {0.1, 1.0, 3.0})
      for (double angDeg : {0.0, 30.0, 60.0}) {
        const double p[] = {ee, 0.0, 0.0};
        BallState b;
        const double a = angDeg * kDeg;
        b.v = V * Vec2(std::cos(a), std::sin(a));
        b.w = Vec3(10.0, -20.0, 30.0);
        law->cushion(kBall, kBase, p, nullptr, Vec2(1.0, 0.0), b);
        // the work of restitution is summed with the trapezoidal rule over 1000 impulse steps:
        // an error of order 1/N^2 (2.2e-6 at N = 1000)
        CHECK(b.v.x() == Approx(-ee * V * std::cos(a)).epsilon(1e-5));
        CHECK(b.v.y() == Approx(V * std::sin(a)).epsilon(1e-12));
        CHECK((b.w - Vec3(10.0, -20.0, 30.0)).norm() < 1e-9);
      }
}

TEST_CASE("mathavan2010: head-on rebound speed against e_e", "[physics][laws]") {
  const Law* law = findLaw("mathavan2010");
  double last = 0.0;
  for (double ee : {0.5, 0.7, 0.9, 0.98, 1.0}) {
    const double p[] = {ee, 0.212, 0.14};
    BallState b;
    b.v = Vec2(1.0, 0.0);
    law->cushion(kBall, kBase, p, nullptr, Vec2(1.0, 0.0), b);
    // friction at the cloth and the cushion takes a little of the normal speed, and the ball
    // leaves with no sideways motion
    CHECK(b.v.y() == Approx(0.0).margin(1e-12));
    CHECK(-b.v.x() < ee);
    CHECK(-b.v.x() > 0.8 * ee);
    CHECK(-b.v.x() > last);  // rises with e_e
    last = -b.v.x();
    // friction never adds energy: translation plus rotation after is below 1/2 m V^2 before
    const double after = 0.5 * kBall.m * b.v.squaredNorm() + 0.5 * kBall.inertia() * b.w.squaredNorm();
    CHECK(after <= 0.5 * kBall.m * 1.0);
    // the friction impulses act in the x-z plane only, so no spin about x or z appears
    CHECK(b.w.x() == Approx(0.0).margin(1e-12));
    CHECK(b.w.z() == Approx(0.0).margin(1e-12));
  }
  // a slow approach is plastic (docs/conventions.md §3)
  const double p[] = {0.98, 0.212, 0.14};
  BallState slow;
  slow.v = Vec2(5e-4, 0.2);
  law->cushion(kBall, kBase, p, nullptr, Vec2(1.0, 0.0), slow);
  CHECK(slow.v.x() == 0.0);
}

TEST_CASE("running side spin widens the rebound angle", "[physics][laws]") {
  for (const char* name : {"mathavan2010", "han2005"}) {
    INFO(name);
    const ImpactLaw law = makeImpactLaw(name);
    SweepGrid g;
    g.speeds = {1.0, 2.0};
    g.anglesDeg = {20.0, 40.0, 60.0};
    g.sides = {-0.5, 0.0, 0.5};
    g.tops = {0.0, 1.0};
    const std::vector<SweepRow> rows = sweepLaws({law}, g);
    REQUIRE(rows.size() == 2 * 3 * 3 * 2);
    // rows run over angles fastest, then sides
    for (size_t i = 0; i < rows.size(); i += 9)
      for (size_t k = 0; k < 3; ++k) {
        const SweepRow &reverse = rows[i + k], &none = rows[i + 3 + k], &running = rows[i + 6 + k];
        INFO("speed " << none.speed << " top " << none.top << " angle " << none.angleDeg);
        // Han's friction slides throughout at steep incidence: the slip direction, and so the
        // friction impulse, then hardly depends on side spin; the widening shows below 50 deg
        if (std::string(name) == "han2005" && none.angleDeg > 50.0) continue;
        CHECK(running.outAngleDeg > none.outAngleDeg);
        CHECK(none.outAngleDeg > reverse.outAngleDeg);
      }
  }
}

TEST_CASE(
    "motion laws: zero parameters give zero wrench; dissipative ones have no positive power; uniform ones ignore the "
    "state",
    "[physics][laws]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Law* law : lawsOfKind(LawKind::Motion)) {
    if (law->params.empty()) continue;  // a formula effect's wrench comes from its scene
    INFO(law->name);
    const std::vector<double> zero(law->params.size(), 0.0);
    std::vector<double> hi;
    for (const ParamSpec& s : law->params) hi.push_back(s.hi);
    const std::vector<double> def = defaults(*law);
    for (int k = 0; k < 2000; ++k) {
      BallState s;
      s.p = Vec2(1.0 + u(rng), 0.6 + 0.5 * u(rng));
      s.v = (k % 5 == 0) ? Vec2::Zero() : Vec2(4.0 * Vec2(u(rng), u(rng)));
      s.w = (k % 7 == 0) ? Vec3::Zero() : Vec3(120.0 * Vec3(u(rng), u(rng), u(rng)));
      s.phase = (k % 2) ? Phase::Sliding : Phase::Rolling;
      if (s.phase == Phase::Rolling) {  // a rolling ball's horizontal spin is z x v / R
        s.w.x() = -s.v.y() / kBall.R;
        s.w.y() = s.v.x() / kBall.R;
      }
      const BallView view{s, kBall.m, kBall.R, kBase.g, 0.1 * k};
      const Wrench z = law->motion(view, zero.data(), nullptr);
      CHECK(z.F.norm() == 0.0);
      CHECK(z.T.norm() == 0.0);
      // a uniform law (the general evolver takes its wrench as constant) gives the same wrench
      // for every state and time
      if (law->uniform) {
        const BallState still;
        const BallView rest{still, kBall.m, kBall.R, kBase.g, 0.0};
        const Wrench a = law->motion(view, hi.data(), nullptr), b = law->motion(rest, hi.data(), nullptr);
        CHECK((a.F - b.F).norm() == 0.0);
        CHECK((a.T - b.T).norm() == 0.0);
      }
      if (!law->dissipative) continue;
      for (const std::vector<double>* p : {&std::as_const(def), &std::as_const(hi)}) {
        const Wrench wr = law->motion(view, p->data(), nullptr);
        const double power = wr.F.dot(lift(s.v)) + wr.T.dot(s.w);
        CHECK(power <= 1e-12);
      }
    }
  }
}
