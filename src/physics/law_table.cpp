#include "carom/physics/law_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <ostream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/units.h"
#include "carom/physics/contact.h"
#include "carom/table/table.h"

namespace carom {
namespace {

// shortest text that reads back as the same double
std::string num(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string knownNames() {
  std::string s;
  for (const auto& n : impactLawNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// resolving and applying a law

void ImpactLaw::cushion(const Vec2& n, BallState& b) const {
  resolveCushionImpact(*law, params.data(), nullptr, ball, base, n, b);
}

void ImpactLaw::ballBall(BallState& b1, BallState& b2) const { law->ballBall(ball, base, params.data(), b1, b2); }

std::vector<std::string> impactLawNames() {
  std::vector<std::string> names;
  for (const Law* l : registeredLaws())
    if (l->kind == LawKind::CushionImpact || l->kind == LawKind::BallImpact) names.push_back(l->name);
  return names;
}

ImpactLaw makeImpactLaw(const std::string& name, const std::vector<std::pair<std::string, double>>& overrides,
                        const std::string& preset) {
  ImpactLaw out;
  out.name = name;
  out.ball = ballPreset(preset, "--table");
  out.base = physicsPreset(preset, "--table");
  out.law = findLaw(name);
  if (!out.law)
    throw InputError("",
                     "unknown impact law \"" + name + "\" (did you mean \"" + closestName(name, impactLawNames()) +
                         "\"? known: " + knownNames() + ")");
  if (out.law->kind != LawKind::CushionImpact && out.law->kind != LawKind::BallImpact)
    throw InputError("",
                     "\"" + name + "\" is a " + lawKindName(out.law->kind) +
                         " law, not an impact law (impact laws: " + knownNames() + ")");
  out.kind = out.law->kind;
  for (const ParamSpec& s : out.law->params) out.params.push_back(s.defaultValue);

  // overrides: the law's own parameters first, then the baseline's
  for (const auto& [key, value] : overrides) {
    const std::string where = "--param " + key;
    const ParamSpec* spec = nullptr;
    double* slot = nullptr;
    for (size_t i = 0; i < out.law->params.size(); ++i)
      if (key == out.law->params[i].name) spec = &out.law->params[i], slot = &out.params[i];
    if (!slot) {
      for (const ParamSpec& s : baselineParamSpecs())
        if (key == s.name) spec = &s, slot = paramByName(out.base, key);
    }
    if (!slot) {
      std::vector<std::string> known;
      for (const ParamSpec& s : out.law->params) known.push_back(s.name);
      for (const ParamSpec& s : baselineParamSpecs()) known.push_back(s.name);
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(
          where,
          "unknown parameter for " + name + " (did you mean \"" + closestName(key, known) + "\"? known: " + list + ")");
    }
    if (!std::isfinite(value) || value < spec->lo || value > spec->hi)
      throw InputError(
          where,
          "value " + num(value) + " outside the bounds [" + num(spec->lo) + ", " + num(spec->hi) + "] " + spec->unit);
    *slot = value;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// sweeps

namespace {
// spin of a ball moving at v: top (z x v)/R plus side spin -side V/R about z (SweepGrid)
Vec3 sweepSpin(const Vec2& v, double side, double top, double R) {
  return top * Vec3(-v.y(), v.x(), 0.0) / R + Vec3(0.0, 0.0, -side * v.norm() / R);
}
}  // namespace

std::vector<SweepRow> sweepLaws(const std::vector<ImpactLaw>& laws, const SweepGrid& grid) {
  std::vector<SweepRow> rows;
  if (laws.empty()) return rows;
  for (const ImpactLaw& l : laws)
    if (l.kind != laws.front().kind)
      throw InputError("",
                       "cannot sweep " + laws.front().name + " and " + l.name +
                           " together: one is a cushion law, the other a ball-ball law");
  for (const ImpactLaw& l : laws)
    for (double V : grid.speeds)
      for (double top : grid.tops)
        for (double side : grid.sides)
          for (double aDeg : grid.anglesDeg) {
            SweepRow r;
            r.law = l.name, r.speed = V, r.side = side, r.top = top, r.angleDeg = aDeg;
            const double a = aDeg * kRadPerDeg;
            const Vec2 v0 = V * Vec2(std::cos(a), std::sin(a));
            const double R = l.ball.R;
            if (l.kind == LawKind::CushionImpact) {
              // the right cushion, n = +x
              r.b1.p = Vec2(1.0, 0.6);
              r.b1.v = v0;
              r.b1.w = sweepSpin(v0, side, top, R);
              l.cushion(Vec2(1.0, 0.0), r.b1);
              r.outAngleDeg = std::atan2(r.b1.v.y(), -r.b1.v.x()) / kRadPerDeg;
              r.outSpeed = r.b1.v.norm();
            } else {
              r.b1.p = Vec2(1.0, 0.6);
              r.b2.p = r.b1.p + Vec2(2.0 * R, 0.0);
              r.b1.v = v0;
              r.b1.w = sweepSpin(v0, side, top, R);
              l.ballBall(r.b1, r.b2);
              r.outAngleDeg = std::atan2(r.b2.v.y(), r.b2.v.x()) / kRadPerDeg;
              r.outSpeed = r.b2.v.norm();
              const Vec2& u = r.b1.v;
              r.cueDeflectionDeg = std::atan2(v0.x() * u.y() - v0.y() * u.x(), v0.dot(u)) / kRadPerDeg;
              r.cueSpeed = u.norm();
            }
            rows.push_back(r);
          }
  return rows;
}

}  // namespace carom
