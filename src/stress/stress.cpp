// The stress suite (stress.h, docs/robustness.md); the exact checker is in invariants.cpp.
//
// Cases are built directly as post-strike states, so every adversarial family can place balls
// and velocities exactly (a centre on the nose line, two balls exactly 2R apart, a velocity aimed
// exactly at a corner). Random cases go through the cue strike (applyStrike) like a real shot.
// Each case is reproducible from (seed, family, index): its generator is seeded from them.
#include "carom/stress/stress.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "carom/core/format.h"
#include "carom/physics/motion.h"
#include "carom/physics/strike.h"

namespace carom {
namespace {
constexpr double kPi = std::numbers::pi;

// splitmix64: independent streams from (seed, k)
uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t s) : g(s) {}
  double u() { return std::uniform_real_distribution<double>(0.0, 1.0)(g); }
  double u(double a, double b) { return a + (b - a) * u(); }
  int i(int n) { return int(g() % uint64_t(n)); }
};

Model makeModel(const std::string& preset) {
  Model m;
  m.table = tablePreset(preset);
  m.ball = ballPreset(preset);
  m.params = physicsPreset(preset);
  m.physicsPreset = preset;
  return m;
}

const char* kIds[] = {"white", "yellow", "red", "b3", "b4", "b5", "b6", "b7"};

// a rolling state (u = 0) with velocity v and side spin wz
BallState rolling(const Model& m, const Vec2& p, const Vec2& v, double wz = 0.0) {
  BallState b;
  b.p = p;
  b.v = v;
  b.w.z() = wz;
  setRollingSpin(b.w, v, m.ball.R);
  classify(m, b);
  return b;
}

BallState sliding(const Model& m, const Vec2& p, const Vec2& v, const Vec3& w) {
  BallState b;
  b.p = p;
  b.v = v;
  b.w = w;
  classify(m, b);
  return b;
}

BallState still(const Vec2& p) {
  BallState b;
  b.p = p;
  return b;
}

Vec2 dir(double deg) { return {std::cos(deg * kPi / 180.0), std::sin(deg * kPi / 180.0)}; }

// collects the cases of one family
struct Family {
  std::string name;
  std::vector<StressCase>& out;
  int copy = 0;
  int next = 0;

  void add(const Model& m, std::vector<BallState> balls, const std::string& label, int strike = 0) {
    StressCase c;
    c.family = name;
    c.copy = copy;
    c.index = next++;
    c.label = label;
    c.model = m;
    c.strikeBall = strike;
    for (size_t i = 0; i < balls.size(); ++i) {
      c.initial.ids.push_back(i < std::size(kIds) ? kIds[i] : "b" + std::to_string(i));
      classifyCopy(m, balls[i]);
      c.initial.balls.push_back(balls[i]);
    }
    out.push_back(std::move(c));
  }
  static void classifyCopy(const Model& m, BallState& b) { classify(m, b); }
};

// --- the adversarial families ------------------------------------------------------------------

// a ball driven exactly into a corner: both cushions at the same instant
void cornerCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    const Vec2 corners[4] = {{R, R}, {L - R, R}, {L - R, W - R}, {R, W - R}};
    for (int c = 0; c < 4; ++c) {
      for (double speed : {0.05, 0.5, 2.0, 5.0, 8.0}) {
        const double s = jitter ? speed * rng.u(0.9, 1.1) : speed;
        // from the table centre along the exact diagonal line to the corner centre point
        Vec2 from(0.5 * L, 0.5 * W);
        if (jitter) from += Vec2(rng.u(-0.3, 0.3), rng.u(-0.2, 0.2));
        Vec2 v = s * (corners[c] - from).normalized();
        f.add(m, {rolling(m, from, v)},
              std::string(preset) + " corner " + std::to_string(c) + " rolling" + fmt(" %.2f m/s", s));
        f.add(m, {sliding(m, from, v, Vec3(0, 0, 0))}, std::string(preset) + " corner stun" + fmt(" %.2f m/s", s));
        f.add(m, {sliding(m, from, v, Vec3(0, 0, (jitter ? rng.u(-1, 1) : 1.0) * 80.0))},
              std::string(preset) + " corner side spin" + fmt(" %.2f m/s", s));
        // at 45 degrees from close by, and from a point on one nose line
        Vec2 in = Vec2(c == 1 || c == 2 ? 1.0 : -1.0, c >= 2 ? 1.0 : -1.0).normalized();
        f.add(m, {rolling(m, corners[c] - 0.2 * in, s * in)}, "corner 45 deg" + fmt(" %.2f m/s", s));
        Vec2 onRail(corners[c].x() - 0.4 * in.x() * std::sqrt(2.0), corners[c].y());
        f.add(m, {rolling(m, onRail, s * (corners[c] - onRail).normalized())},
              "corner along the rail, on the nose line" + fmt(" %.2f m/s", s));
        // already in the corner, pushing into both cushions
        f.add(m, {sliding(m, corners[c], 0.01 * s * in, Vec3(0, 0, 0))},
              "in the corner, pressing" + fmt(" %.3f m/s", 0.01 * s));
        // a second ball waiting in the corner: corner plus ball contact together
        Vec2 wait = corners[c] - 2.0 * R * in;
        f.add(m, {rolling(m, wait - 0.5 * in, s * in), still(wait), still(Vec2(0.5 * L, 0.5 * W))},
              "ball frozen near the corner" + fmt(" %.2f m/s", s));
      }
    }
  }
}

// balls rolling side by side or one behind another at the same velocity: the relative motion
// is zero or linear, the quartic degenerates to lower degree or a constant
void parallelCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double ang : {0.0, 90.0, 180.0, 270.0, 30.0, 45.0, 123.4}) {
      const double a = jitter ? ang + rng.u(-5, 5) : ang;
      const Vec2 d = dir(a), side(-d.y(), d.x());
      for (double gap : {0.0, 1e-12, 1e-9, 1e-6, 1e-3}) {
        for (double speed : {0.3, 1.5, 4.0}) {
          const Vec2 c(0.5 * L, 0.5 * W);
          const Vec2 p0 = c - 0.3 * d;
          // side by side, rolling; side by side, sliding with the same slip
          f.add(m, {rolling(m, p0, speed * d), rolling(m, p0 + (2 * R + gap) * side, speed * d)},
                "side by side rolling" + fmt(" gap %.0e", gap));
          Vec3 w(3.0, -7.0, 12.0);
          f.add(m, {sliding(m, p0, speed * d, w), sliding(m, p0 + (2 * R + gap) * side, speed * d, w)},
                "side by side sliding" + fmt(" gap %.0e", gap));
          // nose to tail at the same velocity, touching or nearly
          f.add(m, {rolling(m, p0, speed * d), rolling(m, p0 + (2 * R + gap) * d, speed * d)},
                "nose to tail rolling" + fmt(" gap %.0e", gap));
          // three in a row side by side
          f.add(m,
                {rolling(m, p0, speed * d), rolling(m, p0 + (2 * R + gap) * side, speed * d),
                 rolling(m, p0 - (2 * R + gap) * side, speed * d)},
                "three abreast" + fmt(" gap %.0e", gap));
          // almost the same speed: a slow overtaking graze
          f.add(m, {rolling(m, p0, speed * d), rolling(m, p0 + 0.1 * d + (2 * R + gap) * side, (speed - 0.01) * d)},
                "overtaking graze" + fmt(" gap %.0e", gap));
        }
      }
      // along a rail on the nose line, side by side
      for (double speed : {0.5, 3.0}) {
        f.add(m, {rolling(m, Vec2(0.3, R), Vec2(speed, 0)), rolling(m, Vec2(0.3, 3 * R), Vec2(speed, 0))},
              "side by side on the bottom nose line");
      }
    }
  }
}

// balls frozen together at rest, and against cushions, hit by a cue ball
void clusterCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    const Vec2 c(0.6 * L, 0.5 * W);
    const double h = std::sqrt(3.0) * R;
    // a triangle of three touching balls, hit from several angles, at the contact and centres
    std::vector<Vec2> tri = {c, c + Vec2(2 * R, 0), c + Vec2(R, h)};
    for (double ang = 0.0; ang < 360.0; ang += 15.0) {
      const double a = jitter ? ang + rng.u(-7, 7) : ang;
      for (double speed : {0.5, 3.0, 8.0}) {
        Vec2 target = (tri[0] + tri[1] + tri[2]) / 3.0;
        Vec2 from = target - 0.45 * dir(a);
        std::vector<BallState> b = {rolling(m, from, speed * dir(a))};
        for (const Vec2& p : tri) b.push_back(still(p));
        f.add(m, b, "triangle cluster" + fmt(" from %.0f deg", a));
        // aimed at a contact point between two cluster balls
        Vec2 mid = 0.5 * (tri[0] + tri[1]);
        Vec2 from2 = mid - 0.45 * dir(a);
        if ((from2 - mid).dot(mid - tri[2]) > 0.0) {
          std::vector<BallState> b2 = {sliding(m, from2, speed * dir(a), Vec3(0, 0, 20))};
          for (const Vec2& p : tri) b2.push_back(still(p));
          f.add(m, b2, "at a cluster contact point");
        }
      }
    }
    // two balls frozen together on the bottom rail, and a ball frozen on a rail, hit along it
    for (double speed : {0.2, 1.0, 4.0, 8.0}) {
      const double s = jitter ? speed * rng.u(0.8, 1.2) : speed;
      f.add(m, {rolling(m, Vec2(0.5, R), Vec2(s, 0)), still(Vec2(1.2, R)), still(Vec2(1.2 + 2 * R, R))},
            "frozen pair on the rail, hit along it");
      f.add(m, {rolling(m, Vec2(1.2, 0.5), Vec2(0, -s)), still(Vec2(1.2, R))}, "ball frozen on the rail, hit into it");
      f.add(m,
            {rolling(m, Vec2(1.0, 0.5), s * (Vec2(1.2, R + 2 * R * 0.0) - Vec2(1.0, 0.5)).normalized()),
             still(Vec2(1.2, R)), still(Vec2(1.2 - 2 * R, R))},
            "into a frozen pair on the rail at an angle");
      // a ball pinned between a cushion and another ball (corner pocket of three)
      f.add(m,
            {rolling(m, Vec2(L - 0.6, W - R - 0.3), s * Vec2(1, 1).normalized()), still(Vec2(L - R, W - R)),
             still(Vec2(L - 3 * R, W - R)), still(Vec2(L - R, W - 3 * R))},
            "cluster in a corner");
      // a tight square of four
      std::vector<BallState> sq = {rolling(m, c - Vec2(0.7, 0.01), Vec2(s, 0))};
      for (int k = 0; k < 4; ++k) sq.push_back(still(c + Vec2(2 * R * (k % 2), 2 * R * (k / 2))));
      f.add(m, sq, "square of four");
    }
  }
}

// Newton's cradle: rows of touching balls, struck along the row
void cradleCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (int len = 2; len <= 6; ++len) {
      for (double ang : {0.0, 90.0, 180.0, 37.0}) {
        const double a = jitter ? ang + rng.u(-3, 3) : ang;
        const Vec2 d = dir(a);
        for (double speed : {0.01, 0.5, 2.0, 8.0}) {
          const Vec2 c = Vec2(0.5 * L, 0.5 * W) - R * len * d;
          std::vector<BallState> b = {rolling(m, c - 0.3 * d, speed * d)};
          for (int k = 0; k < len; ++k) b.push_back(still(c + 2 * R * k * d));
          f.add(m, b, "cradle of " + std::to_string(len) + fmt(" at %.0f deg", a) + fmt(" %.2f m/s", speed));
          // the same row with the striker already touching (zero-distance start)
          std::vector<BallState> b2 = {rolling(m, c - 2 * R * d, speed * d)};
          for (int k = 0; k < len; ++k) b2.push_back(still(c + 2 * R * k * d));
          f.add(m, b2, "cradle, striker touching" + fmt(" %.2f m/s", speed));
          // sliding striker with heavy draw
          std::vector<BallState> b3 = {sliding(m, c - 0.3 * d, speed * d, Vec3(d.y(), -d.x(), 0) * 3.0 * speed / R)};
          for (int k = 0; k < len; ++k) b3.push_back(still(c + 2 * R * k * d));
          f.add(m, b3, "cradle, draw striker");
        }
      }
      // a row that ends against a cushion, and a row that starts on one
      for (double speed : {0.3, 3.0, 8.0}) {
        const double s = jitter ? speed * rng.u(0.8, 1.2) : speed;
        std::vector<BallState> b = {rolling(m, Vec2(L - R - 2 * R * (len - 1) - 0.5, 0.5 * W), Vec2(s, 0))};
        for (int k = 0; k < len; ++k) b.push_back(still(Vec2(L - R - 2 * R * k, 0.5 * W)));
        f.add(m, b, "cradle into the right cushion");
        std::vector<BallState> b2 = {rolling(m, Vec2(0.5 * L, W - R - 2 * R * len - 0.2), Vec2(0, s))};
        for (int k = 0; k < len; ++k) b2.push_back(still(Vec2(0.5 * L, W - R - 2 * R * k)));
        f.add(m, b2, "cradle into the top cushion");
        std::vector<BallState> b3;
        for (int k = 0; k < len; ++k) b3.push_back(still(Vec2(0.6 + 2 * R * k, R)));
        b3.insert(b3.begin(), rolling(m, Vec2(0.3, R), Vec2(s, 0)));
        f.add(m, b3, "cradle along the bottom nose line");
      }
    }
  }
}

// a cue ball passing another at exactly 2R (tangent), just inside and just outside
void grazeBallCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double ang : {0.0, 90.0, 45.0, 200.0, 311.0}) {
      const double a = jitter ? ang + rng.u(-10, 10) : ang;
      const Vec2 d = dir(a), side(-d.y(), d.x());
      for (double rel : {-1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6}) {
        for (double speed : {0.05, 1.0, 6.0}) {
          const Vec2 obj(0.5 * L, 0.5 * W);
          const Vec2 from = obj - 0.5 * d + 2.0 * R * (1.0 + rel) * side;
          f.add(m, {rolling(m, from, speed * d), still(obj)}, "tangent pass" + fmt(" rel %.0e", rel));
          f.add(m, {sliding(m, from, speed * d, Vec3(0, 0, 60)), still(obj)}, "tangent pass, side spin");
          // both moving, crossing paths at tangency
          f.add(m, {rolling(m, from, speed * d), rolling(m, obj - 0.5 * side, 0.5 * speed * side)},
                "moving tangent" + fmt(" rel %.0e", rel));
        }
      }
    }
  }
}

// balls on or next to a nose line moving along the rail, with tiny normal speeds either way
void grazeCushionCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double vn : {0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-4, 9e-4, 1e-3, 1.1e-3, 1e-2}) {
      for (double speed : {0.01, 1.0, 8.0}) {
        const double s = jitter ? speed * rng.u(0.5, 1.5) : speed;
        for (int c = 0; c < 4; ++c) {
          // position exactly on the nose line of cushion c, moving along it and slightly in
          const Vec2 n = cushionNormal(kCushions[size_t(c)]);
          const Vec2 t(-n.y(), n.x());
          Vec2 p = (c == 0) ? Vec2(0.8, R) : (c == 1) ? Vec2(L - R, 0.4) : (c == 2) ? Vec2(1.6, W - R) : Vec2(R, 0.9);
          for (double sign : {1.0, -1.0}) {
            Vec2 v = s * t + sign * vn * n;
            f.add(m, {rolling(m, p, v)},
                  std::string("on the nose line of ") + cushionName(kCushions[size_t(c)]) + fmt(" vn %.0e", sign * vn));
            // spin that drives the contact into the cushion (running english), and away from it
            f.add(m, {sliding(m, p, v, Vec3(-n.y(), n.x(), 40.0 / 30.0) * 30.0)},
                  "on the nose line, spin into the rail");
            f.add(m, {sliding(m, p, v, Vec3(-n.y(), n.x(), 0) * 50.0)}, "on the nose line, sideways spin");
            // a hair away from the nose line
            f.add(m, {rolling(m, p - 1e-10 * n, v)}, "1e-10 m off the nose line");
          }
        }
      }
    }
    // grazing approach from afar at angles of 1e-6 .. 1 degree
    for (double angDeg : {1e-6, 1e-4, 1e-2, 1.0}) {
      for (double speed : {0.5, 4.0, 8.0}) {
        Vec2 v = speed * dir(-angDeg);
        f.add(m, {rolling(m, Vec2(0.2, R + 0.002), v)}, "glancing into the bottom cushion" + fmt(" %.0e deg", angDeg));
        f.add(m, {sliding(m, Vec2(0.2, R + 0.002), v, Vec3(0, 0, -90))}, "glancing, reverse english");
      }
    }
  }
}

// events at the same instant: two balls into a third, two cushions, ball and cushion together
void simultaneousCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double speed : {0.3, 1.0, 3.0, 8.0}) {
      const double s = jitter ? speed * rng.u(0.8, 1.2) : speed;
      const Vec2 c(0.5 * L, 0.5 * W);
      // head-on from both sides into a resting ball, and at 60 degrees
      f.add(m, {rolling(m, c - Vec2(0.5, 0), Vec2(s, 0)), rolling(m, c + Vec2(0.5, 0), Vec2(-s, 0)), still(c)},
            "two into one, head on");
      // at +-30 degrees the two strikers also touch each other at that instant
      for (double half : {30.0, 45.0, 60.0, 89.0}) {
        Vec2 d1 = dir(half), d2 = dir(-half);
        f.add(m, {rolling(m, c - (2 * R + 0.4) * d1, s * d1), rolling(m, c - (2 * R + 0.4) * d2, s * d2), still(c)},
              "two into one" + fmt(" at +-%.0f deg", half));
      }
      // two balls head on (mirror symmetric), and four balls into the centre
      f.add(m, {rolling(m, c - Vec2(0.4, 0), Vec2(s, 0)), rolling(m, c + Vec2(0.4, 0), Vec2(-s, 0))}, "head on");
      f.add(m,
            {rolling(m, c - Vec2(0.4, 0), Vec2(s, 0)), rolling(m, c + Vec2(0.4, 0), Vec2(-s, 0)),
             rolling(m, c - Vec2(0, 0.4), Vec2(0, s)), rolling(m, c + Vec2(0, 0.4), Vec2(0, -s))},
            "four into the centre");
      // two balls hitting opposite cushions at once, and the same cushion at once
      f.add(m, {rolling(m, Vec2(0.5, 0.5 * W), Vec2(0, s)), rolling(m, Vec2(1.5, 0.5 * W), Vec2(0, -s))},
            "two cushions at once");
      f.add(m, {rolling(m, Vec2(0.5, 0.5 * W), Vec2(0, -s)), rolling(m, Vec2(1.5, 0.5 * W), Vec2(0, -s))},
            "same cushion at once");
      // a ball hitting another just as that one touches the cushion (object frozen on the rail)
      f.add(m, {rolling(m, Vec2(1.0, 0.5), Vec2(0, -s)), rolling(m, Vec2(1.0 + 2 * R, 0.5), Vec2(0, -s))},
            "pair side by side into a cushion");
      f.add(m, {rolling(m, Vec2(1.0, 0.5 + 2 * R), Vec2(0, -s)), rolling(m, Vec2(1.0, 0.5), Vec2(0, -s))},
            "pair nose to tail into a cushion");
      // a ball whose phase change coincides with an impact: the stop time of a rolling ball
      // equal to the time it reaches another
      const double v0 = jitter ? rng.u(0.2, 0.6) : 0.4;
      const double dist = v0 * v0 / (2.0 * m.rollDecel());  // rolling stop distance
      if (dist < 0.6 * L) {
        const Vec2 p0(0.2 * L, 0.5 * W);
        f.add(m, {rolling(m, p0, Vec2(v0, 0)), still(p0 + Vec2(dist + 2 * R, 0))}, "stops exactly at contact");
        f.add(m, {rolling(m, Vec2(L - R - dist, 0.5 * W), Vec2(v0, 0))}, "stops exactly at the cushion");
      }
    }
  }
}

// tunnelling after rounding: centres on the nose line with speeds parallel to the rails or with
// tiny normal speeds, positions one ulp off, long chains of bounces between parallel rails
void tunnelCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double speed : {0.1, 1.0, 4.0, 8.0}) {
      const double s = jitter ? speed * rng.u(0.8, 1.2) : speed;
      for (double off : {-5e-10, -1e-15, 0.0, 1e-15, 5e-10}) {
        // exactly parallel to the long rails on their nose lines, and to the short rails
        f.add(m, {rolling(m, Vec2(0.3, R + off), Vec2(s, 0))}, "parallel on bottom nose line" + fmt(" off %.0e", off));
        f.add(m, {rolling(m, Vec2(0.3, W - R + off), Vec2(s, 0))}, "parallel on top nose line");
        f.add(m, {rolling(m, Vec2(R + off, 0.2), Vec2(0, s))}, "parallel on left nose line");
        f.add(m, {rolling(m, Vec2(L - R + off, 0.2), Vec2(0, s))}, "parallel on right nose line");
        // along the nose line into the corner
        f.add(m, {rolling(m, Vec2(L - 0.3, R + off), Vec2(s, 0))}, "along the nose line into the corner");
        // on the nose line with a tiny normal speed into the cushion
        for (double vn : {1e-300, 1e-17, 1e-12, 1e-8}) {
          f.add(m, {rolling(m, Vec2(0.3, R + off), Vec2(s, -vn))},
                "tiny normal speed into the rail" + fmt(" %.0e", vn));
          f.add(m, {sliding(m, Vec2(L - R + off, 0.3), Vec2(vn, s), Vec3(0, -60, 0))}, "heavy spin into the rail");
        }
      }
      // head on between the long rails many times (thousands of bounces near the end)
      f.add(m, {rolling(m, Vec2(0.5 * L, 0.5 * W), Vec2(0, s))}, "bouncing between long rails");
      f.add(m, {sliding(m, Vec2(0.5 * L, 0.5 * W), Vec2(s, 0), Vec3(0, 0, 300))}, "between short rails, side spin");
      // positions computed through arithmetic that rounds: L - R built from sums
      double x = 0.0;
      for (int k = 0; k < 10; ++k) x += (L - R) / 10.0;
      f.add(m, {rolling(m, Vec2(x, 0.5 * W), Vec2(s, 0.3 * s))}, "rounded position at the right nose line");
      f.add(m, {rolling(m, Vec2(x, 0.5 * W), Vec2(-1e-13, s))}, "rounded position, parallel");
    }
  }
}

// very slow and very fast balls
void slowCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double speed : {1e-12, 1e-9, 1.1e-9, 1e-7, 1e-5, 1e-3, 1e-2}) {
      const double s = jitter ? speed * rng.u(0.5, 2.0) : speed;
      const Vec2 c(0.5 * L, 0.5 * W);
      f.add(m, {rolling(m, c, Vec2(s, 0.3 * s))}, "slow rolling" + fmt(" %.0e m/s", s));
      f.add(m, {sliding(m, c, Vec2(s, 0), Vec3(0, 0, 0))}, "slow stun");
      f.add(m, {sliding(m, c, Vec2(s, 0), Vec3(0, -s / R * 3, 0))}, "slow with draw");
      // slow into a ball and into a cushion from very close
      f.add(m, {rolling(m, c, Vec2(s, 0)), still(c + Vec2(2 * R + 1e-9, 0))}, "slow into a ball");
      f.add(m, {rolling(m, c, Vec2(s, 0)), still(c + Vec2(2 * R, 0))}, "slow, touching");
      f.add(m, {rolling(m, Vec2(L - R - 1e-9, 0.5), Vec2(s, 0))}, "slow into a cushion");
      f.add(m, {rolling(m, Vec2(L - R, 0.5), Vec2(s, 0))}, "slow, on the nose line, into it");
    }
  }
}

void fastCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    for (double speed : {8.0, 12.0, 16.0, 20.0}) {
      for (double ang : {0.0, 1.0, 30.0, 45.0, 89.0, 90.0, 217.0}) {
        const double a = jitter ? ang + rng.u(-2, 2) : ang;
        const double s = jitter ? speed * rng.u(0.9, 1.0) : speed;
        State st;
        st.ids = {"white", "yellow", "red"};
        std::vector<BallState> b = {still(Vec2(0.3 * L, 0.3 * W)), still(Vec2(0.7 * L, 0.6 * W)),
                                    still(Vec2(0.5 * L, 0.8 * W))};
        st.balls = b;
        Strike k;
        k.ball = 0;
        k.speed = s;
        k.aimDeg = a;
        k.side = jitter ? rng.u(-0.5, 0.5) : 0.3;
        k.height = jitter ? rng.u(-0.5, 0.5) : -0.2;
        applyStrike(m, k, st);
        f.add(m, st.balls, "fast strike" + fmt(" %.0f m/s", s) + fmt(" at %.0f deg", a));
        // fast into a frozen pair and along a rail
        f.add(m, {rolling(m, Vec2(0.2, R), Vec2(s, 0)), still(Vec2(1.0, R)), still(Vec2(1.0 + 2 * R, R))},
              "fast along the rail into a frozen pair");
        f.add(m, {rolling(m, Vec2(0.5 * L, 0.5 * W), s * dir(a))}, "fast rolling");
      }
    }
  }
}

// extreme spins: huge side spin, draw, follow, masse, spinning balls in contact
void spinCases(Family& f, Rng& rng, bool jitter) {
  for (const char* preset : {"han2005", "match"}) {
    Model m = makeModel(preset);
    const double R = m.ball.R, L = m.table.length, W = m.table.width;
    const Vec2 c(0.5 * L, 0.5 * W);
    for (double w : {100.0, 300.0, 1000.0}) {  // 1300 rad/s of side spin takes 335 s to die away
      const double ws = jitter ? w * rng.u(0.7, 1.3) : w;
      for (double speed : {0.0, 1e-6, 0.5, 4.0, 8.0}) {
        f.add(m, {sliding(m, c, Vec2(speed, 0), Vec3(0, 0, ws))}, "side spin" + fmt(" %.0f rad/s", ws));
        f.add(m, {sliding(m, c, Vec2(speed, 0), Vec3(0, -ws, 0))}, "draw" + fmt(" %.0f rad/s", ws));
        f.add(m, {sliding(m, c, Vec2(speed, 0), Vec3(0, ws, 0))}, "follow" + fmt(" %.0f rad/s", ws));
        f.add(m, {sliding(m, c, Vec2(speed, 0), Vec3(ws, 0, 0))}, "masse sideways" + fmt(" %.0f rad/s", ws));
        f.add(m, {sliding(m, c, Vec2(speed, 0), Vec3(0.3 * ws, -0.7 * ws, ws))}, "mixed spin");
        // spinning into a cushion, and a spinning ball touching a resting one
        f.add(m, {sliding(m, Vec2(L - R - 0.05, 0.4), Vec2(speed, 0), Vec3(0, -ws, ws))}, "spin into a cushion");
        f.add(m, {sliding(m, c, Vec2(speed, 0), Vec3(0, 0, ws)), still(c + Vec2(2 * R, 0))}, "spinning against a ball");
        f.add(m, {sliding(m, Vec2(L - R, 0.4), Vec2(0, speed), Vec3(ws, 0, ws))}, "spin on the nose line");
      }
    }
    // masse strikes: near-vertical cue far off centre
    for (double elev : {60.0, 75.0, 85.0, 89.0}) {
      for (double off : {0.5, 0.8, 0.95}) {
        State st;
        st.ids = {"white", "yellow"};
        st.balls = {still(c), still(c + Vec2(0.4, 0.1))};
        Strike k;
        k.ball = 0;
        k.speed = jitter ? rng.u(0.5, 8.0) : 2.0;
        k.aimDeg = jitter ? rng.u(0, 360) : 10.0;
        k.side = off * 0.6;
        k.height = -off * 0.8;
        k.elevationDeg = elev;
        applyStrike(m, k, st);
        f.add(m, st.balls, "masse" + fmt(" elevation %.0f", elev) + fmt(" offset %.2f", off));
      }
    }
  }
}

struct FamilyDef {
  const char* name;
  void (*make)(Family&, Rng&, bool);
};
const FamilyDef kFamilies[] = {
    {"corner", cornerCases},
    {"parallel", parallelCases},
    {"cluster", clusterCases},
    {"cradle", cradleCases},
    {"graze_ball", grazeBallCases},
    {"graze_cushion", grazeCushionCases},
    {"simultaneous", simultaneousCases},
    {"tunnel", tunnelCases},
    {"slow", slowCases},
    {"fast", fastCases},
    {"spin", spinCases},
};

}  // namespace

const std::vector<std::string>& adversarialFamilies() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const FamilyDef& f : kFamilies) n.push_back(f.name);
    return n;
  }();
  return names;
}

StressCase randomStressCase(uint64_t seed, long k) {
  Rng rng(mix(seed ^ mix(uint64_t(k) + 0x5eed)));
  StressCase c;
  c.family = "random";
  c.index = int(k);
  const char* preset = (k % 2) ? "match" : "han2005";
  c.model = makeModel(preset);
  const double R = c.model.ball.R, L = c.model.table.length, W = c.model.table.width;
  // three balls anywhere on the table, not overlapping (touching allowed)
  c.initial.ids = {"white", "yellow", "red"};
  for (int i = 0; i < 3; ++i) {
    for (;;) {
      Vec2 p(R + rng.u() * (L - 2 * R), R + rng.u() * (W - 2 * R));
      bool ok = true;
      for (const BallState& b : c.initial.balls) ok = ok && (p - b.p).norm() >= 2 * R;
      if (ok) {
        c.initial.balls.push_back(still(p));
        break;
      }
    }
  }
  // any ball, any aim, speed up to 8 m/s, any tip offset inside the ball, elevation up to 85
  Strike st;
  st.ball = rng.i(3);
  st.speed = 8.0 * rng.u();
  st.aimDeg = 360.0 * rng.u();
  const double r = 0.95 * std::sqrt(rng.u()), a = 2 * kPi * rng.u();
  st.side = r * std::cos(a);
  st.height = r * std::sin(a);
  const double e = rng.u();
  st.elevationDeg = e < 0.6 ? 0.0 : e < 0.9 ? 30.0 * rng.u() : 85.0 * rng.u();
  applyStrike(c.model, st, c.initial);
  c.strikeBall = st.ball;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s, %s at %.2f m/s, aim %.1f deg, tip (%.2f, %.2f), elevation %.1f deg", preset,
                c.initial.ids[size_t(st.ball)].c_str(), *st.speed, st.aimDeg, st.side, st.height, st.elevationDeg);
  c.label = buf;
  return c;
}

std::vector<StressCase> adversarialStressCases(uint64_t seed, int copy) {
  std::vector<StressCase> out;
  for (size_t k = 0; k < std::size(kFamilies); ++k) {
    Rng rng(mix(seed ^ mix(0xadd0 + 131 * uint64_t(copy) + k)));
    Family fam{kFamilies[k].name, out, copy};
    kFamilies[k].make(fam, rng, copy > 0);
  }
  return out;
}

StressOutcome runStressCase(const StressCase& c, const EvolveOptions& opt) {
  EvolveOptions o = opt;
  o.strikeBall = c.strikeBall;
  Simulation shot = simulate(c.model, c.initial, o);
  return checkShotExact(c.model, shot);
}

void StressCounts::add(const StressCase& c, const StressOutcome& o) {
  const double e0 = totalEnergy(c.model, c.initial);
  ++shots;
  events += o.events;
  overlaps += o.overlap();
  offTable += o.offTable();
  energyGain += o.energyGained(e0);
  notEnded += !o.ended;
  nonFinite += o.nonFinite || o.warnings.nonFinite > 0;
  warnings += o.warnings.total() > 0;
  rejected += o.rejected;
  worstOverlap = std::max(worstOverlap, o.maxOverlap);
  worstOffTable = std::max(worstOffTable, o.maxOffTable);
  worstEnergyGain = std::max(worstEnergyGain, o.maxEnergyGain);
}

void StressCounts::add(const StressCounts& x) {
  shots += x.shots;
  events += x.events;
  overlaps += x.overlaps;
  offTable += x.offTable;
  energyGain += x.energyGain;
  notEnded += x.notEnded;
  nonFinite += x.nonFinite;
  warnings += x.warnings;
  rejected += x.rejected;
  worstOverlap = std::max(worstOverlap, x.worstOverlap);
  worstOffTable = std::max(worstOffTable, x.worstOffTable);
  worstEnergyGain = std::max(worstEnergyGain, x.worstEnergyGain);
}

StressReport runStress(const StressOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  StressReport rep;
  auto family = [&](const std::string& name) -> StressCounts& {
    for (auto& f : rep.families)
      if (f.family == name) return f.counts;
    rep.families.push_back({name, {}});
    return rep.families.back().counts;
  };
  auto one = [&](const StressCase& c) {
    StressOutcome o;
    try {
      o = runStressCase(c, opt.evolve);
    } catch (const std::exception& e) {
      // a case the evolver refuses (it should never happen: every case is a valid placement)
      o.rejected = true;
      o.error = e.what();
    }
    family(c.family).add(c, o);
    if (!o.clean(totalEnergy(c.model, c.initial)) && int(rep.failures.size()) < opt.keepFailures) {
      rep.failures.push_back(c);
      rep.failureOutcomes.push_back(o);
    }
  };
  if (opt.shots > 0) family("random");
  for (long k = 0; k < opt.shots; ++k) one(randomStressCase(opt.seed, k));
  if (opt.adversarial)
    for (int copy = 0; copy < std::max(1, opt.adversarialRepeat); ++copy)
      for (const StressCase& c : adversarialStressCases(opt.seed, copy)) one(c);
  for (const auto& f : rep.families) rep.total.add(f.counts);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

std::string stressCaseJson(const StressCase& c) {
  std::string s = "{\n  \"description\": \"stress case " + c.family + " " + std::to_string(c.copy) + "/" +
      std::to_string(c.index) + ": " + c.label + "\",\n";
  s += "  \"table\": {\"preset\": \"" + c.model.table.preset + "\"},\n";
  s += "  \"physics\": {\"preset\": \"" + c.model.physicsPreset + "\"},\n  \"balls\": [\n";
  char buf[512];
  for (size_t i = 0; i < c.initial.balls.size(); ++i) {
    const BallState& b = c.initial.balls[i];
    std::snprintf(buf, sizeof buf,
                  "    {\"id\": \"%s\", \"pos\": [%.17g, %.17g], \"vel\": [%.17g, %.17g], "
                  "\"spin\": [%.17g, %.17g, %.17g]}%s\n",
                  c.initial.ids[i].c_str(), b.p.x(), b.p.y(), b.v.x(), b.v.y(), b.w.x(), b.w.y(), b.w.z(),
                  i + 1 < c.initial.balls.size() ? "," : "");
    s += buf;
  }
  s += "  ]\n}\n";
  return s;
}

}  // namespace carom
