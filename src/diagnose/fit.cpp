#include "carom/diagnose/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Dense>

#include "carom/core/error.h"
#include "carom/diagnose/compare.h"
#include "carom/diagnose/optimize.h"
#include "carom/physics/evolve.h"
#include "carom/physics/law.h"

namespace carom {
namespace {
constexpr int kStrikeDims = 5;  // speed, aim, side, height, clock offset

const ActiveLaw* findActive(const Model& model, const std::string& label) {
  for (const ActiveLaw& a : model.laws)
    if (a.label == label) return &a;
  return nullptr;
}
ActiveLaw* findActive(Model& model, const std::string& label) {
  for (ActiveLaw& a : model.laws)
    if (a.label == label) return &a;
  return nullptr;
}

// the strike of one shot as a point in the joint search
struct StrikeBox {
  Box box;
  double maxOffset;
  int ball;
  double elevationDeg;  // kept from the initial fit (not fitted here)
};

VecX strikeVector(const InitialFit& f) {
  VecX x(kStrikeDims);
  x << *f.strike.speed, f.strike.aimDeg, f.strike.side, f.strike.height, f.timeOffset;
  return x;
}

Strike strikeOf(const StrikeBox& sb, const VecX& x) {
  Strike s;
  s.ball = sb.ball;
  s.speed = x[0];
  s.aimDeg = x[1];
  s.side = x[2];
  s.height = x[3];
  const double r = std::hypot(s.side, s.height);
  if (r > sb.maxOffset) s.side *= sb.maxOffset / r, s.height *= sb.maxOffset / r;
  s.elevationDeg = sb.elevationDeg;
  return s;
}

StrikeBox strikeBoxAround(const InitialFit& f, const InitialFitOptions& o) {
  StrikeBox sb;
  sb.maxOffset = o.maxOffset;
  sb.ball = f.ball;
  sb.elevationDeg = f.strike.elevationDeg;
  const double v = *f.strike.speed;
  sb.box.lo = VecX(kStrikeDims);
  sb.box.hi = VecX(kStrikeDims);
  sb.box.lo << std::max(0.02, 0.6 * v), f.strike.aimDeg - 8.0, -o.maxOffset, -o.maxOffset, f.timeOffset - 0.05;
  sb.box.hi << std::min(o.maxSpeed, 1.5 * v + 0.1), f.strike.aimDeg + 8.0, o.maxOffset, o.maxOffset, f.timeOffset + 0.05;
  return sb;
}

struct CaseData {
  FitCase* c;
  SampleSet samples;
  StrikeBox sb;
  VecX x;  // current strike vector
  double tEnd;
  bool held = false;  // only the clock offset (x[4]) is free
};

// the free part of a strike vector and back
VecX freeStrike(const CaseData& d, const VecX& x) { return d.held ? VecX(x.tail(1)) : x; }
VecX fullStrike(const CaseData& d, const VecX& f) {
  if (!d.held) return f;
  VecX x = d.x;
  x[4] = f[0];
  return x;
}
Box freeBox(const CaseData& d) {
  if (!d.held) return d.sb.box;
  return Box{d.sb.box.lo.tail(1), d.sb.box.hi.tail(1)};
}

// residuals of one case for a strike vector (the case's model holds the physics)
void caseResiduals(const CaseData& d, const VecX& xs, VecX& r, int& evals) {
  ++evals;
  State s = d.c->before;
  applyStrike(d.c->model, strikeOf(d.sb, xs), s, "fit");
  EvolveOptions eo;
  eo.strikeBall = d.sb.ball;
  eo.maxTime = d.tEnd - xs[4] + 0.05;
  const Shot shot = simulate(d.c->model, s, eo);
  positionResiduals(d.c->model, shot, d.samples, xs[4], r);
}

VecX paramVector(const Model& m, const std::vector<FreeParam>& ps) {
  VecX x(int(ps.size()));
  for (size_t k = 0; k < ps.size(); ++k) x[int(k)] = getParam(m, ps[k]);
  return x;
}

void setAll(std::vector<CaseData>& cs, const std::vector<FreeParam>& ps, const VecX& x) {
  for (CaseData& d : cs)
    for (size_t k = 0; k < ps.size(); ++k) setParam(d.c->model, ps[k], x[int(k)]);
}

size_t residualCount(const std::vector<CaseData>& cs) {
  size_t n = 0;
  for (const CaseData& d : cs) n += 2 * d.samples.t.size();
  return n;
}

}  // namespace

double FitResult::bic() const {
  const double N = std::max(1, residuals);
  return N * std::log(std::max(rss, 1e-300) / N) + double(dof) * std::log(N);
}

std::vector<std::string> defaultFreeParams(const Model& model) {
  std::vector<std::string> names = {"mu_cloth", "M_R", "M_z", "e_ball"};
  for (const ActiveLaw& a : model.laws)
    for (const ParamInfo& p : a.info) names.push_back(a.label + "." + p.name);
  return names;
}

std::vector<FreeParam> resolveFreeParams(Model& model, const std::vector<std::string>& names,
                                         const std::string& what) {
  std::vector<FreeParam> out;
  auto baseline = [&](const std::string& n) -> bool {
    for (const ParamSpec& s : baselineParamSpecs())
      if (n == s.name) {
        FreeParam p;
        p.name = n;
        p.unit = s.unit;
        p.lo = s.lo, p.hi = s.hi;
        out.push_back(p);
        return true;
      }
    return false;
  };
  auto fromLaw = [&](ActiveLaw& a, int k) {
    FreeParam p;
    p.law = a.label;
    p.index = k;
    p.name = a.info[size_t(k)].name;
    p.unit = a.info[size_t(k)].unit;
    p.lo = a.info[size_t(k)].lo, p.hi = a.info[size_t(k)].hi;
    out.push_back(p);
  };
  auto addLawParams = [&](const std::string& lawName, const std::string& param) -> bool {
    ActiveLaw* a = findActive(model, lawName);
    if (!a) {
      const Law* l = findLaw(lawName);
      if (!l || l->params.empty()) return false;
      model.laws.push_back(activate(lawName, what));
      a = &model.laws.back();
    }
    bool any = false;
    for (size_t k = 0; k < a->info.size(); ++k)
      if (param.empty() || a->info[k].name == param) fromLaw(*a, int(k)), any = true;
    return any;
  };
  for (const std::string& n : names) {
    if (n.empty()) continue;
    if (baseline(n)) continue;
    const size_t dot = n.find('.');
    if (dot != std::string::npos) {
      if (addLawParams(n.substr(0, dot), n.substr(dot + 1))) continue;
      throw InputError(what, "unknown parameter \"" + n + "\"");
    }
    // a law name (all its parameters), a parameter of a law that is on, or of a registered law
    if (findActive(model, n) || (findLaw(n) && !findLaw(n)->params.empty())) {
      if (addLawParams(n, "")) continue;
    }
    bool found = false;
    for (ActiveLaw& a : model.laws)
      for (size_t k = 0; k < a.info.size() && !found; ++k)
        if (a.info[k].name == n) fromLaw(a, int(k)), found = true;
    if (!found)
      for (const Law* l : registeredLaws())
        for (const ParamSpec& s : l->params)
          if (!found && n == s.name) found = addLawParams(l->name, n);
    if (!found) {
      std::vector<std::string> all;
      for (const ParamSpec& s : baselineParamSpecs()) all.push_back(s.name);
      for (const Law* l : registeredLaws()) {
        all.push_back(l->name);
        for (const ParamSpec& s : l->params) all.push_back(s.name);
      }
      const std::string close = closestName(n, all);
      throw InputError(what, "unknown parameter \"" + n + "\"" +
                                 (close.empty() ? "" : " (did you mean \"" + close + "\"?)"));
    }
  }
  // names as reported: bare unless two parameters share one
  for (FreeParam& p : out) {
    int same = 0;
    for (const FreeParam& q : out) same += q.name == p.name;
    if (same > 1 && !p.law.empty()) p.name = p.law + "." + p.name;
  }
  // a parameter named twice is fitted once
  std::vector<FreeParam> unique;
  for (const FreeParam& p : out) {
    bool dup = false;
    for (const FreeParam& q : unique) dup = dup || (q.law == p.law && q.index == p.index && q.name == p.name);
    if (!dup) unique.push_back(p);
  }
  return unique;
}

double getParam(const Model& model, const FreeParam& p) {
  if (p.law.empty()) return paramByName(model.params, p.name);
  const ActiveLaw* a = findActive(model, p.law);
  CAROM_DEMAND(a && p.index >= 0 && size_t(p.index) < a->params.size());
  return a->params[size_t(p.index)];
}

void setParam(Model& model, const FreeParam& p, double value) {
  if (p.law.empty()) {
    double* v = paramByName(model.params, p.name);
    CAROM_DEMAND(v);
    *v = value;
    return;
  }
  ActiveLaw* a = findActive(model, p.law);
  CAROM_DEMAND(a && p.index >= 0 && size_t(p.index) < a->params.size());
  a->params[size_t(p.index)] = value;
}

FitResult fitPhysics(std::vector<FitCase>& cases, const std::vector<FreeParam>& params,
                     const FitOptions& opt, const std::vector<InitialFit>* initial) {
  const auto start = std::chrono::steady_clock::now();
  FitResult res;
  res.params = params;
  const int np = int(params.size());
  int evals = 0;

  // 1. initial states under the starting physics
  std::vector<CaseData> cs;
  for (size_t i = 0; i < cases.size(); ++i) {
    FitCase& c = cases[i];
    InitialFit f;
    if (initial && i < initial->size()) {
      f = (*initial)[i];
    } else {
      InitialFitOptions io = opt.initial;
      io.ball = c.ball;
      f = fitInitialState(c.model, c.before, c.measured, io);
      evals += f.evals;
    }
    if (!f.ok) throw InputError(c.name, "cannot fit the initial state: " + f.message);
    CaseData d{&c, flattenSamples(c.measured, c.before.ids), strikeBoxAround(f, opt.initial), strikeVector(f), 0.0};
    d.held = opt.holdStrike;
    d.tEnd = c.measured.t1();
    cs.push_back(std::move(d));
    if (opt.progress) std::fprintf(stderr, "fit: initial state of %s: rmse %.1f mm\n", c.name.c_str(), f.rmse * 1e3);
  }
  if (residualCount(cs) == 0) throw InputError("fit", "no measured samples");

  Box pbox{VecX(np), VecX(np)};
  for (int k = 0; k < np; ++k) pbox.lo[k] = params[size_t(k)].lo, pbox.hi[k] = params[size_t(k)].hi;
  VecX p = np ? paramVector(cases[0].model, params) : VecX();

  // residuals of all cases for physics p (strikes held)
  auto physicsResiduals = [&](const VecX& x, VecX& r) {
    setAll(cs, params, x);
    r.resize(Eigen::Index(residualCount(cs)));
    Eigen::Index at = 0;
    VecX rc;
    for (const CaseData& d : cs) {
      caseResiduals(d, d.x, rc, evals);
      r.segment(at, rc.size()) = rc;
      at += rc.size();
    }
  };
  const int ns = opt.holdStrike ? 1 : kStrikeDims;  // free strike numbers per shot
  auto joint = [&](const VecX& x, VecX& r) {  // one case: physics then strike
    setAll(cs, params, x.head(np));
    caseResiduals(cs[0], fullStrike(cs[0], x.tail(ns)), r, evals);
  };
  auto refitStrikes = [&](int maxIter) {
    for (CaseData& d : cs) {
      LevenbergMarquardtOptions lo;
      lo.maxIterations = maxIter;
      lo.maxEvals = 20 * maxIter;
      OptimizeResult o = levenbergMarquardt(
          [&](const VecX& xs, VecX& r) { caseResiduals(d, fullStrike(d, xs), r, evals); }, freeStrike(d, d.x),
          freeBox(d), lo);
      d.x = fullStrike(d, o.x);
    }
  };

  // Growing windows of data (a continuation): the strike and the physics are found together on
  // the first part of each shot before later events amplify small errors; each window starts
  // from the last one's result.
  const double fracs[] = {0.25, 0.4, 0.55, 0.7, 0.85, 1.0};
  auto setWindow = [&](double frac) {
    for (CaseData& d : cs) {
      const double t0 = d.x[4], t1 = d.c->measured.t1();
      d.tEnd = frac >= 1.0 ? t1 : t0 + frac * (t1 - t0);
      d.samples = flattenSamples(d.c->measured, d.c->before.ids, frac >= 1.0 ? INFINITY : d.tEnd);
    }
  };
  // The search box: the plausible range around the start, not the whole validity box (M_z may
  // be anything up to 0.05 N m, a real cloth's is near 4e-4): 0 to 2.5 times a nonzero start,
  // 30 % of the range either side of a zero one. The local refinement works in the whole box.
  Box searchBox = pbox;
  for (int k = 0; k < np; ++k) {
    const double w = p[k] != 0.0 ? 1.5 * std::abs(p[k]) : 0.3 * (pbox.hi[k] - pbox.lo[k]);
    searchBox.lo[k] = std::max(pbox.lo[k], p[k] - w);
    searchBox.hi[k] = std::min(pbox.hi[k], p[k] + w);
    if (!(searchBox.hi[k] > searchBox.lo[k])) searchBox.lo[k] = pbox.lo[k], searchBox.hi[k] = pbox.hi[k];
  }

  // Profile on a grid (one or two parameters, cheap simulations): at each grid point every
  // shot's strike is refitted from scratch, so the physics is judged with the strike it needs;
  // with the strike held (below) a wrong starting strike can lead the physics astray, and
  // where the event sequence hangs on a parameter the joint fit can stop in a neighbouring
  // basin. From the profile's best only the whole data is fitted (jointly); the result is the
  // better of this and the windowed search from the start (and never worse than the start).
  struct Best {
    double rmse = INFINITY;
    VecX p;
    std::vector<VecX> x;
    std::vector<StrikeBox> sb;
  };
  auto snapshot = [&]() {
    Best b;
    b.p = p;
    for (const CaseData& d : cs) b.x.push_back(d.x), b.sb.push_back(d.sb);
    setWindow(1.0);
    VecX r;
    physicsResiduals(p, r);
    b.rmse = r.size() > 0 && r.allFinite() ? std::sqrt(r.squaredNorm() / double(r.size() / 2)) : INFINITY;
    return b;
  };
  auto restore = [&](const Best& b) {
    p = b.p;
    for (size_t i = 0; i < cs.size(); ++i) cs[i].x = b.x[i], cs[i].sb = b.sb[i];
    setAll(cs, params, p);
  };
  auto runWindows = [&](bool wholeOnly) {
    bool first = !wholeOnly;
    for (double frac : fracs) {
      if (wholeOnly && frac < 1.0) continue;
      setWindow(frac);
      if (residualCount(cs) == 0) continue;
      if (np == 0) {
        refitStrikes(frac < 1.0 ? 8 : 15);
        continue;
      }
      if (first) {
        // 2. global search over the physics, initial states held
        VecX r;
        Objective f = [&](const VecX& x) {
          physicsResiduals(x, r);
          return r.allFinite() ? r.squaredNorm() : INFINITY;
        };
        std::vector<VecX> starts = {searchBox.clamp(p)};
        for (int s = 1; s < opt.starts; ++s) {
          VecX q = p;
          for (int k = 0; k < np; ++k) {
            // spread over the search box, alternately above and below the start
            const double fr = 0.15 * double((s + 1) / 2) * ((s + k) % 2 ? 1.0 : -1.0);
            q[k] = p[k] + fr * (searchBox.hi[k] - searchBox.lo[k]);
          }
          starts.push_back(searchBox.clamp(q));
        }
        NelderMeadOptions nm;
        nm.maxEvals = opt.globalEvals;
        nm.initialStep = 0.1;
        nm.xTol = 1e-4;
        nm.maxRestarts = 1;
        const OptimizeResult g = nelderMeadMultiStart(f, starts, searchBox, nm);
        p = g.x;
        first = false;
        if (opt.progress)
          std::fprintf(stderr, "fit: global search on the first %.0f%%: rmse %.2f mm (%d simulations)\n", frac * 100,
                       std::sqrt(g.f / double(residualCount(cs) / 2)) * 1e3, evals);
      }
      // 3. local refinement
      if (cs.size() == 1) {
        const Box sbox = freeBox(cs[0]);
        Box jb{VecX(np + ns), VecX(np + ns)};
        jb.lo << pbox.lo, sbox.lo;
        jb.hi << pbox.hi, sbox.hi;
        VecX x0(np + ns);
        x0 << p, freeStrike(cs[0], cs[0].x);
        LevenbergMarquardtOptions lo;
        lo.maxIterations = frac < 1.0 ? 8 : 20;
        lo.maxEvals = 25 * (np + ns);
        const OptimizeResult o = levenbergMarquardt(joint, x0, jb, lo);
        p = o.x.head(np);
        cs[0].x = fullStrike(cs[0], o.x.tail(ns));
      } else {
        const int rounds = frac < 1.0 ? 1 : opt.rounds;
        for (int round = 0; round < rounds; ++round) {
          refitStrikes(frac < 1.0 ? 5 : 8);
          LevenbergMarquardtOptions lo;
          lo.maxIterations = 10;
          lo.maxEvals = 20 * (np + 1);
          p = levenbergMarquardt(physicsResiduals, p, pbox, lo).x;
        }
      }
      setAll(cs, params, p);
      if (opt.progress) {
        VecX r;
        physicsResiduals(p, r);
        std::fprintf(stderr, "fit: first %.0f%% of the data: rmse %.2f mm (%d simulations)\n", frac * 100,
                     std::sqrt(r.squaredNorm() / double(r.size() / 2)) * 1e3, evals);
      }
    }
  };
  const Best atStart = snapshot();
  runWindows(false);
  Best best = snapshot();
  if (atStart.rmse < best.rmse) best = atStart;  // the windows led away from a better start
  restore(atStart);
  if (np >= 1 && np <= 2 && opt.profile && !opt.holdStrike) {
    std::vector<double> samples;  // per shot, over the whole measurement
    for (const CaseData& d : cs) samples.push_back(double(flattenSamples(d.c->measured, d.c->before.ids).t.size()));
    // every shot's strike from scratch at physics q; the RMSE over all shots
    auto evaluate = [&](const VecX& q, std::vector<InitialFit>& fs) -> double {
      setAll(cs, params, q);
      fs.resize(cs.size());
      double ss = 0.0, n = 0.0;
      for (size_t i = 0; i < cs.size(); ++i) {
        FitCase& c = *cs[i].c;
        InitialFitOptions io = opt.initial;
        io.ball = cs[i].sb.ball;
        io.maxEvals = 300;
        fs[i] = fitInitialState(c.model, c.before, c.measured, io);
        evals += fs[i].evals;
        if (!fs[i].ok) return INFINITY;
        ss += fs[i].rmse * fs[i].rmse * samples[i], n += samples[i];
      }
      return n > 0.0 ? std::sqrt(ss / n) : INFINITY;
    };
    const auto t0 = std::chrono::steady_clock::now();
    const int e0 = evals;
    std::vector<InitialFit> bestF, fs;
    double bestR = evaluate(p, bestF);
    const double perSim =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / std::max(1, evals - e0);
    if (perSim < 1e-4) {  // the exact evolver: about 0.05 s per shot and grid point
      const int g = np == 1 ? 9 : 5;
      VecX bestP = p;
      auto consider = [&](const VecX& q) {
        const double r = evaluate(q, fs);
        if (r < bestR) bestR = r, bestP = q, bestF = fs;
      };
      for (int a = 0; a < g; ++a)
        for (int b = 0; b < (np == 2 ? g : 1); ++b) {
          VecX q = p;
          q[0] = searchBox.lo[0] + (searchBox.hi[0] - searchBox.lo[0]) * (a + 0.5) / g;
          if (np == 2) q[1] = searchBox.lo[1] + (searchBox.hi[1] - searchBox.lo[1]) * (b + 0.5) / g;
          consider(q);
        }
      // then around the best point, halving the spacing each round
      VecX span = (searchBox.hi - searchBox.lo) / double(g);
      for (int round = 0; round < 4; ++round) {
        span *= 0.5;
        const VecX centre = bestP;
        for (int a = -1; a <= 1; ++a)
          for (int b = (np == 2 ? -1 : 0); b <= (np == 2 ? 1 : 0); ++b) {
            if (a == 0 && b == 0) continue;
            VecX q = centre;
            q[0] += a * span[0];
            if (np == 2) q[1] += b * span[1];
            consider(pbox.clamp(q));
          }
      }
      p = bestP;
      for (size_t i = 0; i < cs.size() && i < bestF.size(); ++i)
        if (bestF[i].ok) cs[i].x = strikeVector(bestF[i]), cs[i].sb = strikeBoxAround(bestF[i], opt.initial);
      res.profiled = true;
      if (opt.progress)
        std::fprintf(stderr, "fit: profile over %d points: rmse %.2f mm (%d simulations)\n", np == 1 ? g : g * g,
                     bestR * 1e3, evals);
    }
    setAll(cs, params, p);
  }
  if (res.profiled) {
    runWindows(true);
    const Best fromProfile = snapshot();
    if (fromProfile.rmse < best.rmse) best = fromProfile;
  }
  restore(best);
  const size_t N = residualCount(cs);

  // 4. final residuals, per case and ball; the joint Jacobian for the uncertainty
  res.residuals = int(N);
  res.dof = np + ns * int(cs.size());
  VecX rAll = VecX::Zero(Eigen::Index(N));
  {
    Eigen::Index at = 0;
    for (CaseData& d : cs) {
      VecX rc;
      caseResiduals(d, d.x, rc, evals);
      rAll.segment(at, rc.size()) = rc;
      at += rc.size();
      CaseFit cf;
      cf.name = d.c->name;
      InitialFit f;
      f.ok = true;
      f.ball = d.sb.ball;
      f.strike = strikeOf(d.sb, d.x);
      f.timeOffset = d.x[4];
      f.state = d.c->before;
      applyStrike(d.c->model, f.strike, f.state, "fit");
      cf.samples = int(d.samples.t.size());
      cf.rmse = cf.samples ? std::sqrt(rc.squaredNorm() / cf.samples) : 0.0;
      f.rmse = cf.rmse;
      for (size_t b = 0; b + 1 < d.samples.begin.size(); ++b) {
        const size_t b0 = d.samples.begin[b], b1 = d.samples.begin[b + 1];
        if (b1 <= b0) continue;
        double ss = 0.0;
        for (size_t k = b0; k < b1; ++k) ss += rc.segment(Eigen::Index(2 * k), 2).squaredNorm();
        cf.ballRmse.push_back({d.c->before.ids[b], std::sqrt(ss / double(b1 - b0))});
      }
      cf.initial = f;
      res.cases.push_back(cf);
    }
  }
  res.rss = rAll.squaredNorm();
  res.rmse = std::sqrt(res.rss / double(N / 2));
  res.value = p;
  res.stdErr = VecX::Constant(np, NAN);
  res.corr = Eigen::MatrixXd::Identity(np, np);
  if (np > 0) {
    // Jacobian of all residuals by physics and every strike (block structure)
    const int nc = int(cs.size());
    const int nAll = np + kStrikeDims * nc;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(Eigen::Index(N), nAll);
    VecX rt;
    for (int k = 0; k < np; ++k) {
      const double h = 1e-4 * (pbox.hi[k] - pbox.lo[k]);
      const double step = (p[k] + h > pbox.hi[k]) ? -h : h;
      VecX q = p;
      q[k] += step;
      physicsResiduals(q, rt);
      J.col(k) = (rt - rAll) / step;
    }
    setAll(cs, params, p);
    Eigen::Index at = 0;
    for (int c = 0; c < nc; ++c) {
      CaseData& d = cs[size_t(c)];
      const Eigen::Index len = Eigen::Index(2 * d.samples.t.size());
      for (int j = d.held ? 4 : 0; j < kStrikeDims; ++j) {
        const double h = 1e-5 * (d.sb.box.hi[j] - d.sb.box.lo[j]);
        VecX xs = d.x;
        const double step = (xs[j] + h > d.sb.box.hi[j]) ? -h : h;
        xs[j] += step;
        caseResiduals(d, xs, rt, evals);
        J.block(at, np + kStrikeDims * c + j, len, 1) = (rt - rAll.segment(at, len)) / step;
      }
      at += len;
    }
    const double s2 = res.rss / std::max(1.0, double(N) - double(nAll));
    const Eigen::MatrixXd A = J.transpose() * J;
    Eigen::MatrixXd cov = A.completeOrthogonalDecomposition().pseudoInverse() * s2;
    for (int k = 0; k < np; ++k) res.stdErr[k] = std::sqrt(std::max(0.0, cov(k, k)));
    for (int a = 0; a < np; ++a)
      for (int b = 0; b < np; ++b) {
        const double den = std::sqrt(cov(a, a) * cov(b, b));
        res.corr(a, b) = den > 0.0 ? cov(a, b) / den : (a == b ? 1.0 : 0.0);
      }
  }
  res.evals = evals;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace carom
