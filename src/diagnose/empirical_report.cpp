// The files of `carom empirical` (empirical.h; columns in docs/empirical.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>

#include "carom/core/atomic_file.h"
#include "carom/core/format.h"
#include "carom/core/units.h"
#include "carom/diagnose/empirical.h"
#include "carom/diagnose/json_report.h"

namespace carom {
namespace {

// a CSV cell: six significant digits unless the column says otherwise, empty for a gap
std::string num(double x, const char* spec = "%.6g") { return fmt(spec, x, ""); }

// medians of y (and of the model's y) in bins of x of width h: the numbers behind a scatter figure
nlohmann::json binned(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& ym,
                      double h) {
  nlohmann::json out = nlohmann::json::array();
  if (x.empty()) return out;
  const double hi = *std::max_element(x.begin(), x.end());
  for (double lo = 0.0; lo <= hi; lo += h) {
    std::vector<double> a, b;
    for (size_t i = 0; i < x.size(); ++i)
      if (x[i] >= lo && x[i] < lo + h) a.push_back(y[i]), b.push_back(ym.empty() ? NAN : ym[i]);
    if (a.empty()) continue;
    auto med = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    out.push_back({{"x", lo + 0.5 * h},
                   {"n", a.size()},
                   {"median", med(a)},
                   {"model_median", ym.empty() ? nlohmann::json(nullptr) : jsonNumber(med(b))}});
  }
  return out;
}
}  // namespace

nlohmann::json empiricalSummary(const EmpiricalResult& r, const Model& model) {
  nlohmann::json j;
  size_t nc = 0, ncOk = 0, nb = 0, nbOk = 0, nw = 0;
  std::vector<double> vn, ratio, ratioModel, ain, aout, aoutModel, cut, thr, thrModel, speed, decel, decelModel, slip,
      slideT, slideMu;
  for (const ShotEmpirics& s : r.shots) {
    nc += s.cushions.size(), nb += s.balls.size(), nw += s.windows.size();
    for (const MeasuredCushionContact& k : s.cushions) {
      if (!k.in.ok || !k.out.ok) continue;
      ++ncOk;
      vn.push_back(k.vnIn), ratio.push_back(k.ratio), ratioModel.push_back(k.ratioModel);
      ain.push_back(k.angleIn * kDegPerRad), aout.push_back(k.angleOut * kDegPerRad), aoutModel.push_back(k.angleOutModel * kDegPerRad);
    }
    for (const BallContact& k : s.balls) {
      if (!std::isfinite(k.throwAngle)) continue;
      ++nbOk;
      cut.push_back(k.cut * kDegPerRad), thr.push_back(k.throwAngle * kDegPerRad), thrModel.push_back(k.throwModel * kDegPerRad);
    }
    for (const RollingWindow& w : s.windows)
      speed.push_back(w.v.norm()), decel.push_back(w.decel()), decelModel.push_back(model.rollDecel());
    for (const FreeRun& run : s.runs)
      if (run.sliding && run.slideTime > 0)
        slip.push_back(run.slip0), slideT.push_back(run.slideTime), slideMu.push_back(run.slideDecel / model.params.g);
  }
  j["shots"] = r.shots.size();
  nlohmann::json spins = {{"rolling", 0}, {"scene_strike", 0}, {"fitted_strike", 0}};
  for (const ShotEmpirics& s : r.shots)
    spins[spinSourceName(s.spinSource)] = spins[spinSourceName(s.spinSource)].get<int>() + 1;
  j["incoming_spin"] = spins;  // shots by where their contacts' incoming spins come from
  j["cushion_contacts"] = {{"found", nc}, {"measured", ncOk}};
  j["ball_contacts"] = {{"found", nb}, {"measured", nbOk}};
  j["rolling_windows"] = nw;
  j["figures"]["rebound_ratio_vs_normal_speed"] = binned(vn, ratio, ratioModel, 0.25);
  j["figures"]["rebound_angle_vs_incidence_deg"] = binned(ain, aout, aoutModel, 10.0);
  j["figures"]["throw_vs_cut_deg"] = binned(cut, thr, thrModel, 10.0);
  j["figures"]["rolling_deceleration_vs_speed"] = binned(speed, decel, decelModel, 0.2);
  j["figures"]["slide_time_vs_initial_slip"] = binned(slip, slideT, {}, 0.25);
  std::vector<double> zeros(slideMu.size(), 0.0);
  if (!slideMu.empty()) {
    std::vector<double> v = slideMu;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    j["cloth"] = {
        {"sliding_runs", v.size()}, {"mu_cloth_median", v[v.size() / 2]}, {"model_mu_cloth", model.params.mu_cloth}};
  }
  if (!decel.empty()) {
    std::vector<double> v = decel;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    j["rolling"] = {{"windows", v.size()},
                    {"deceleration_median", v[v.size() / 2]},
                    {"model_deceleration", model.rollDecel()},
                    {"M_R_median", v[v.size() / 2] * 7.0 / 5.0 * model.ball.m * model.ball.R}};
  }
  const MotionField& f = r.field;
  j["field"] = {{"windows", f.windows},
                {"rolling_runs", f.runs},
                {"bin_size_m", {f.binW, f.binH}},
                {"uniform_accel", {f.uniform.x(), f.uniform.y()}},
                {"uniform_accel_sigma", f.uniformSigma.x()},
                {"position_rms", f.positionRms}};
  j["slope"] = {{"slope_x", f.slopeX},
                {"slope_y", f.slopeY},
                {"sigma", f.slopeSigma},
                {"direction_deg", std::atan2(f.slopeY, f.slopeX) * kDegPerRad},
                {"magnitude", std::hypot(f.slopeX, f.slopeY)}};
  j["hotspots"] = nlohmann::json::array();
  for (const Hotspot& h : f.hotspots)
    j["hotspots"].push_back({{"x", h.x},
                             {"y", h.y},
                             {"magnitude", h.magnitude},
                             {"scale", h.scale},
                             {"kind", h.dip ? "dip" : "bump"},
                             {"depth", h.depth},
                             {"z", h.z},
                             {"runs", h.runs}});
  if (r.lawsFitted) {
    const EmpiricalLaws& L = r.laws;
    j["laws"] = {{"e", {jsonNumber(L.e[0]), jsonNumber(L.e[1]), jsonNumber(L.e[2])}},
                 {"e_constant", jsonNumber(L.eConst)},
                 {"e_constant_sigma", jsonNumber(L.eConstSigma)},
                 {"e_contacts", L.eContacts},
                 {"mu", {jsonNumber(L.mu[0]), jsonNumber(L.mu[1]), jsonNumber(L.mu[2])}},
                 {"mu_source", L.muMeasured ? "measured" : "han2005_eq27"},
                 {"mu_scatter", jsonNumber(L.muScatter)},
                 {"mu_constant", jsonNumber(L.muConst)},
                 {"mu_contacts", L.muContacts},
                 {"mu_sliding_contacts", L.muSliding},
                 {"mu_lower_bounds", L.muBounds},
                 {"mu_spin_unknown_contacts", L.muSpinUnknown},
                 {"mu_ball", jsonNumber(L.muBall)},
                 {"mu_ball_sigma", jsonNumber(L.muBallSigma)},
                 {"mu_ball_contacts", L.muBallContacts},
                 {"cushion_vout_rms_model", L.rmsBefore},
                 {"cushion_vout_rms_fitted", L.rmsAfter}};
    // compare on the shots the block came from (their scenes' strikes): refused when worse
    j["physics_check"] = {{"checked", r.check.checked},
                          {"shots", r.check.shots},
                          {"rmse_scene_physics", jsonNumber(r.check.rmseBefore)},
                          {"rmse_block", jsonNumber(r.check.rmseAfter)},
                          {"physics_json_written", !r.check.refused}};
  }
  return j;
}

nlohmann::json empiricalPhysics(const EmpiricalResult& r) {
  const EmpiricalLaws& L = r.laws;
  // rail_quadratic's coefficients e0 e1 e2 mu0 mu1 mu2 inside the law's bounds; a coefficient
  // the data could not give keeps the law's default (Han's Eq. 26 / 27), and so does mu(theta)
  // when the sliding contacts are too few to determine it (fitEmpiricalLaws)
  const Law& quadratic = *findLaw("rail_quadratic");
  nlohmann::json params = nlohmann::json::object();
  for (size_t k = 0; k < 6; ++k) {
    const ParamSpec& s = quadratic.params[k];
    const double x = k < 3 ? (std::isfinite(L.e[k]) ? L.e[k] : s.defaultValue)
                           : (L.muMeasured ? L.mu[k - 3] : s.defaultValue);
    params[s.name] = std::clamp(x, s.lo, s.hi);
  }
  nlohmann::json rail = {{"name", quadratic.name}, {"params", params}};
  nlohmann::json effects = nlohmann::json::array({rail});
  if (std::isfinite(L.muBall))
    effects.push_back({{"name", "ball_friction_constant"}, {"params", {{"mu_ball", std::clamp(L.muBall, 0.0, 0.3)}}}});
  return {{"physics", {{"preset", r.preset.empty() ? "han2005" : r.preset}, {"effects", effects}}}};
}

void writeEmpirics(const EmpiricalResult& r, const Model& model, const std::string& dir) {
  namespace fs = std::filesystem;
  auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  writeFileAtomic(path("impacts.csv"), [&](std::ostream& o) {
    o << "t,ball,kind,cushion,other,x,y,diamond,vin_x,vin_y,vout_x,vout_y,sigma_vin,sigma_vout,speed_in,speed_out,"
         "angle_in_deg,angle_out_deg,vn_in,vt_in,vn_out,vt_out,ratio,model_vout_x,model_vout_y,model_ratio,"
         "model_angle_out_deg,e_fit,mu_fit,mu_lower,e_sigma,mu_sigma,other_vin_x,other_vin_y,other_vout_x,other_vout_y,"
         "cut_deg,"
         "throw_deg,model_throw_deg,mu_ball,win_x,win_y,win_z,spin,flag,shot\n";
    for (const ShotEmpirics& s : r.shots) {
      // cushion and ball contacts merged in time order
      std::vector<std::pair<double, std::function<void()>>> rows;
      for (const MeasuredCushionContact& k : s.cushions)
        rows.emplace_back(k.t, [&o, &k, &s] {
          const bool ok = k.in.ok && k.out.ok;
          const char* c = cushionName(k.cushion);
          o << num(k.t, "%.5f") << ',' << k.ballId << ",cushion," << c << ',' << c << ',' << num(k.p.x(), "%.4f") << ','
            << num(k.p.y(), "%.4f") << ',' << num(k.diamond, "%.3f") << ',';
          if (k.in.ok) o << num(k.in.v.x()) << ',' << num(k.in.v.y()) << ',';
          else o << ",,";
          if (k.out.ok) o << num(k.out.v.x()) << ',' << num(k.out.v.y()) << ',';
          else o << ",,";
          o << (k.in.ok ? num(k.in.sigma) : "") << ',' << (k.out.ok ? num(k.out.sigma) : "") << ',';
          if (ok) {
            o << num(k.in.v.norm()) << ',' << num(k.out.v.norm()) << ',' << num(k.angleIn * kDegPerRad) << ','
              << num(k.angleOut * kDegPerRad) << ',' << num(k.vnIn) << ',' << num(k.vtIn) << ',' << num(k.vnOut) << ','
              << num(k.vtOut) << ',' << num(k.ratio) << ',' << num(k.vOutModel.x()) << ',' << num(k.vOutModel.y())
              << ',' << num(k.ratioModel) << ',' << num(k.angleOutModel * kDegPerRad) << ',' << num(k.e) << ',' << num(k.mu)
              << ',' << (k.muLower ? 1 : 0) << ',' << num(k.eSigma) << ',' << num(k.muSigma);
          } else {
            o << ",,,,,,,,,,,,,,,,,";
          }
          o << ",,,,,,,,,";
          if (ok)
            o << num(k.wIn.x()) << ',' << num(k.wIn.y()) << ',' << num(k.wIn.z()) << ','
              << (k.spinFromStrike ? spinSourceName(s.spinSource) : "rolling") << ',';
          else o << ",,,,";
          o << k.flag << ',' << s.name << '\n';
        });
      for (const BallContact& k : s.balls)
        rows.emplace_back(k.t, [&o, &k, &s] {
          auto v2 = [&o](const SideVelocity& v) {
            if (v.ok) o << num(v.v.x()) << ',' << num(v.v.y()) << ',';
            else o << ",,";
          };
          o << num(k.t, "%.5f") << ',' << k.strikerId << ",ball_ball,," << k.objectId << ','
            << (k.strikerIn.ok ? num(k.pStriker.x(), "%.4f") : "") << ','
            << (k.strikerIn.ok ? num(k.pStriker.y(), "%.4f") : "") << ",,";
          v2(k.strikerIn);
          v2(k.strikerOut);
          o << (k.strikerIn.ok ? num(k.strikerIn.sigma) : "") << ',' << (k.strikerOut.ok ? num(k.strikerOut.sigma) : "")
            << ',' << (k.strikerIn.ok ? num(k.strikerIn.v.norm()) : "") << ','
            << (k.strikerOut.ok ? num(k.strikerOut.v.norm()) : "") << ",,,,,,,,,,,,,,,,,";
          v2(k.objectIn);
          v2(k.objectOut);
          o << num(k.cut * kDegPerRad) << ',' << num(k.throwAngle * kDegPerRad) << ',' << num(k.throwModel * kDegPerRad) << ','
            << num(k.mu) << ',';
          // the striker's incoming spin, and where each ball's comes from (striker/object)
          const char* carried = spinSourceName(s.spinSource);
          if (std::isfinite(k.throwModel))
            o << num(k.strikerW.x()) << ',' << num(k.strikerW.y()) << ',' << num(k.strikerW.z()) << ','
              << (k.strikerSpinCarried ? carried : "rolling") << '/' << (k.objectSpinCarried ? carried : "rolling")
              << ',';
          else o << ",,,,";
          o << ',' << s.name << '\n';
        });
      std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (auto& [t, write] : rows) write();
    }
  });
  writeFileAtomic(path("runs.csv"), [&](std::ostream& o) {
    o << "shot,ball,t0,t1,sliding,slide_time,slide_decel,slip0\n";
    for (const ShotEmpirics& s : r.shots)
      for (const FreeRun& run : s.runs)
        o << s.name << ',' << run.ball << ',' << num(run.t0, "%.4f") << ',' << num(run.t1, "%.4f") << ','
          << (run.sliding ? 1 : 0) << ',' << (run.sliding ? num(run.slideTime) : "") << ','
          << (run.sliding ? num(run.slideDecel) : "") << ',' << (run.sliding ? num(run.slip0) : "") << '\n';
  });
  writeFileAtomic(path("rolling.csv"), [&](std::ostream& o) {
    o << "shot,ball,t,x,y,vx,vy,speed,ax,ay,decel,model_decel,res_ax,res_ay,sigma_a\n";
    for (const ShotEmpirics& s : r.shots)
      for (const RollingWindow& w : s.windows)
        o << s.name << ',' << w.ball << ',' << num(w.t, "%.4f") << ',' << num(w.p.x(), "%.4f") << ','
          << num(w.p.y(), "%.4f") << ',' << num(w.v.x()) << ',' << num(w.v.y()) << ',' << num(w.v.norm()) << ','
          << num(w.a.x()) << ',' << num(w.a.y()) << ',' << num(w.decel()) << ',' << num(model.rollDecel()) << ','
          << num(w.residual.x()) << ',' << num(w.residual.y()) << ',' << num(w.sigmaA) << '\n';
  });
  writeFileAtomic(path("motion_field.csv"), [&](std::ostream& o) {
    o << "x,y,ax,ay,samples\n";
    for (const FieldBin& b : r.field.bins)
      o << num(b.x, "%.4f") << ',' << num(b.y, "%.4f") << ',' << (b.samples ? num(b.a.x()) : "") << ','
        << (b.samples ? num(b.a.y()) : "") << ',' << b.samples << '\n';
  });
  writeJsonFile(path("summary.json"), empiricalSummary(r, model));
  // a block that makes compare worse on its own shots is not written (the summary says why)
  if (r.lawsFitted && !r.check.refused) writeJsonFile(path("physics.json"), empiricalPhysics(r));
}

}  // namespace carom
