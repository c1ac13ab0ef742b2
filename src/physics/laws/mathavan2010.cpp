// The cushion model of Mathavan, Jackson & Parkin (2010), "A theoretical analysis of billiard
// ball dynamics under cushion impacts", Proc. IMechE Part C 224: the impact is integrated over the
// normal impulse P at the cushion contact I, through a compression phase (until the normal speed
// of I is zero) and a restitution phase (until the work of the normal force in restitution is
// e_e^2 times that of compression), with Coulomb friction both at the cushion contact (mu_w) and
// at the cloth contact C (mu_s), whose normal impulse is whatever keeps the centre on the cloth.
//
// Approach. The paper works in a rail frame with closed per-component increments (its Eq. 14,
// 17); here the same increments are taken in vector form in the table frame (n = horizontal unit
// vector towards the cushion, contact offset r_I = R (cos theta n + sin theta z), r_C = -R z), which
// needs no rotation and is mirror symmetric by construction. One step of dP:
//   1. normal impulse -dP n_c at I (no moment: r_I is along n_c);
//   2. the cloth cancels the vertical velocity (its normal impulse, accumulated as dP_C);
//   3. friction at I opposite the slip of I, magnitude min(mu_w dP, |s_I| / A), A = 7/(2m) the
//      tangential compliance of a contact point; its vertical part goes to the cloth (dP_C);
//   4. friction at C opposite the cloth slip, magnitude min(mu_s dP_C, |s_C| / A).
// The min() is Coulomb sticking: a slip that reaches zero stays there while friction can hold it
// (the paper's Eq. 15 switches friction off at zero slip, which its fixed-step scheme turns into
// chatter about zero slip; the clamp gives the same limit without the chatter and never adds
// energy). The work of the normal force is summed with the trapezoidal rule (the paper's Eq. 16a);
// the last step of each phase is cut to end the phase exactly. Failure modes: none known in the
// parameter bounds; the step count is capped at 40x the nominal count.
#include <algorithm>
#include <cmath>

#include "carom/physics/cushion_geometry.h"
#include "carom/physics/law.h"
#include "carom/physics/model.h"

namespace carom::laws {
namespace {
constexpr ParamSpec kParams[] = {
    {"e_e", 0.98, "-", 0.0, 1.0, "energetic restitution of the cushion"},
    {"mu_s", 0.212, "-", 0.0, 1.0, "ball-cloth sliding friction during the impact"},
    {"mu_w", 0.14, "-", 0.0, 1.0, "ball-cushion sliding friction"},
};

constexpr int kSteps = 1000;  // nominal steps over the frictionless total impulse

struct Integrator {
  double m, I, muS, muW, A;
  Vec3 nc, rI, rC;

  // normal speed of the cushion contact point along n_c (> 0: compressing)
  double normalSpeed(const Vec3& v) const { return v.dot(nc); }

  void step(double dP, Vec3& v, Vec3& w) const {
    // 1-2: normal impulse at the cushion; the cloth takes its vertical part
    v -= dP / m * nc;
    double PC = -m * v.z();
    v.z() = 0.0;
    // 3: cushion friction opposite the slip of I (in the contact's tangent plane)
    const Vec3 vI = v + w.cross(rI);
    const Vec3 sI = vI - vI.dot(nc) * nc;
    const double slipI = sI.norm();
    if (slipI > 0.0) {
      const Vec3 J = -std::min(muW * dP, slipI / A) / slipI * sI;
      v += J / m;
      w += rI.cross(J) / I;
      PC -= m * v.z();
      v.z() = 0.0;
    }
    // 4: cloth friction opposite the slip of C, limited by the cloth's normal impulse
    const Vec3 sC = v + w.cross(rC);
    const double slipC = sC.norm();
    if (slipC > 0.0 && PC > 0.0) {
      const Vec3 J = -std::min(muS * PC, slipC / A) / slipC * sC;
      v += J / m;
      w += rC.cross(J) / I;
    }
  }
};

void apply(const BallSpec& ball, const PhysicsParams& base, const double* p, const void*, const Vec2& n2,
           BallState& b) {
  const double ee = p[0];
  const double R = ball.R;
  const CushionContactPoint contact = cushionContactPoint(R, base.eps, n2);
  const double cosT = contact.cosA;
  Integrator in{ball.m, ball.inertia(), p[1], p[2], 7.0 / (2.0 * ball.m), contact.nc, contact.r, -R * Vec3::UnitZ()};

  Vec3 v = lift(b.v), w = b.w;
  const double c0 = in.normalSpeed(v);
  if (c0 <= 0.0 || cosT <= 0.0) return;
  const bool plastic = b.v.dot(n2) < 1e-3;  // docs/conventions.md §3: below 1 mm/s no rebound

  // step: the frictionless total impulse (1 + e_e) m c0 / cos^2 theta over kSteps
  const double dP = (1.0 + ee) * in.m * c0 / (cosT * cosT) / kSteps;
  const int cap = 40 * kSteps;

  // compression: until the normal speed of I reaches zero (Eq. 16a sums the work)
  double Wc = 0.0;
  double c = c0;
  for (int k = 0; k < cap && c > 0.0; ++k) {
    Vec3 v1 = v, w1 = w;
    in.step(dP, v1, w1);
    double c1 = in.normalSpeed(v1);
    double h = dP;
    if (c1 <= 0.0) {  // cut the step to end exactly at zero normal speed
      h = dP * c / (c - c1);
      v1 = v, w1 = w;
      in.step(h, v1, w1);
      c1 = 0.0;
    }
    Wc += 0.5 * h * (c + c1);
    v = v1, w = w1, c = c1;
  }

  // restitution: until the work of the normal force reaches e_e^2 Wc (Eq. 16b)
  if (!plastic) {
    const double target = ee * ee * Wc;
    double Wr = 0.0;
    for (int k = 0; k < cap && Wr < target; ++k) {
      Vec3 v1 = v, w1 = w;
      in.step(dP, v1, w1);
      double c1 = in.normalSpeed(v1);
      double dW = -0.5 * dP * (c + c1);
      if (Wr + dW >= target && dW > 0.0) {  // cut the last step to the remaining work
        const double h = dP * (target - Wr) / dW;
        v1 = v, w1 = w;
        in.step(h, v1, w1);
        c1 = in.normalSpeed(v1);
        dW = target - Wr;
      }
      Wr += dW;
      v = v1, w = w1, c = c1;
    }
  }

  // the ball stays on the cloth; a plastic hit keeps no normal speed
  b.v = xy(v);
  b.w = w;
  if (plastic || b.v.dot(n2) > 0.0) b.v -= b.v.dot(n2) * n2;
}
}  // namespace

extern const Law mathavan2010{.name = "mathavan2010",
                              .summary = "cushion impact integrated over the impulse with slip at cushion and cloth",
                              .kind = LawKind::CushionImpact,
                              .params = kParams,
                              .source = "Mathavan, Jackson & Parkin (2010), Proc. IMechE Part C 224, Eq. 12-17",
                              .cushion = apply};
}  // namespace carom::laws
