// carom law NAME --sweep [--speed LIST] [--angles LIST] [--spins LIST] [--top LIST] --out CSV
//                [--plot SVG] [--param k=v ...] [--table PRESET]
//   (--plot also writes the figure as PNG beside the SVG when carom is built with the renderer:
//   report/figure_sink.h)
// carom law NAME --states IN.csv --out OUT.csv [--param k=v ...] [--table PRESET]
// carom law --list
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/report/law_figure.h"
#include "carom/io/law_csv.h"
#include "carom/physics/law.h"
#include "carom/physics/law_table.h"
#include "carom/physics/model.h"
#include "carom/plot/figure.h"
#include "carom/report/figure_sink.h"
#include "cli/commands.h"
#include "cli/lists.h"
#include "cli/number_list.h"

namespace carom::cli {
namespace {
struct LawOptions {
  std::string name;
  bool sweep = false;
  std::string states;
  std::string out;
  std::string plot;
  std::string speeds = "0.5,1,2";
  std::string angles = "0:85:5";
  std::string spins = "-1,0,1";
  std::string tops = "0";
  std::vector<std::string> params;
  std::string table = "han2005";
  bool list = false;
};

// every registered law with its kind and parameters, then the baseline parameters a scene's
// physics.params (and synth PARAM=value, fit --params) sets
int listLaws() {
  auto row = [](const ParamSpec& p) {
    std::printf("    %-24s %-8s default %-10g bounds [%g, %g]%s%s\n", p.name, p.unit[0] ? p.unit : "-", p.defaultValue,
                p.lo, p.hi, p.summary[0] ? "  " : "", p.summary);
  };
  for (const Law* l : registeredLaws()) {
    std::printf("%s (%s): %s\n", l->name, lawKindName(l->kind), l->summary);
    if (l->params.empty()) std::printf("    (no parameters)\n");
    for (const ParamSpec& p : l->params) row(p);
  }
  std::printf("baseline parameters (physics.params; han2005 preset defaults; NaN = Han Eq. 26 / 27):\n");
  for (const ParamSpec& p : baselineParamSpecs()) row(p);
  return 0;
}

std::vector<std::pair<std::string, double>> parseParams(const std::vector<std::string>& kv) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& s : kv) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--param " + s, "expected key=value");
    std::vector<double> v = parseNumberList(s.substr(eq + 1), "--param " + s);
    if (v.size() != 1) throw InputError("--param " + s, "expected one number");
    out.emplace_back(s.substr(0, eq), v[0]);
  }
  return out;
}

int runLaw(const LawOptions& o) {
  if (o.list) return listLaws();
  if (o.name.empty()) throw UsageError("law needs a NAME (carom law --list shows them)");
  if (o.sweep == !o.states.empty()) throw UsageError("give exactly one of --sweep and --states IN.csv");
  if (o.out.empty()) throw UsageError("--out is required");
  const auto overrides = parseParams(o.params);

  if (!o.states.empty()) {
    const ImpactLaw law = makeImpactLaw(o.name, overrides, o.table);
    std::ifstream in(o.states, std::ios::binary);
    if (!in) throw InputError(o.states, "cannot open");
    std::stringstream text;
    text << in.rdbuf();
    const std::string result = applyLawToStatesCsv(law, text.str(), o.states);
    writeFileAtomic(o.out, [&](std::ostream& s) { s << result; });
    std::printf("law:    %s (%s table)\nstates: %s -> %s\n", law.name.c_str(), o.table.c_str(), o.states.c_str(),
                o.out.c_str());
    return 0;
  }

  // a sweep of one law, or of several comma-separated laws of one kind side by side
  std::vector<ImpactLaw> laws;
  for (const std::string& n : splitList(o.name)) laws.push_back(makeImpactLaw(n, overrides, o.table));
  if (laws.empty()) throw InputError("", "no law named");
  SweepGrid g;
  g.speeds = parseNumberList(o.speeds, "--speed");
  g.anglesDeg = parseNumberList(o.angles, "--angles");
  g.sides = parseNumberList(o.spins, "--spins");
  g.tops = parseNumberList(o.tops, "--top");
  for (double v : g.speeds)
    if (!(v > 0.0)) throw InputError("--speed", "speeds must be positive");
  for (double a : g.anglesDeg)
    if (!(a > -90.0 && a < 90.0)) throw InputError("--angles", "angles must lie in (-90, 90) deg");
  const std::vector<SweepRow> rows = sweepLaws(laws, g);
  const LawKind kind = laws.front().kind;
  writeFileAtomic(o.out, [&](std::ostream& s) { writeSweepCsv(s, kind, rows); });
  std::string figures;
  if (!o.plot.empty()) {
    FigureSink sink;
    for (const std::string& path : sink.chart(lawSweepFigure(kind, rows), o.plot)) figures += ", " + path;
  }
  std::printf("sweep:  %s, %zu rows -> %s%s\n", o.name.c_str(), rows.size(), o.out.c_str(), figures.c_str());
  return 0;
}
}  // namespace

std::function<int()> setupLaw(CLI::App& sub) {
  auto o = std::make_shared<LawOptions>();
  sub.add_option("name", o->name,
                 "impact law: han2005 (baseline cushion), han2005_ball (baseline ball-ball) or a "
                 "registered impact law; --sweep takes several joined by commas");
  sub.add_flag("--list", o->list, "list every law: kind, parameters with units, defaults and bounds");
  sub.add_flag("--sweep", o->sweep, "tabulate the law over speeds, angles and spins");
  sub.add_option("--states", o->states,
                 "CSV of pre-impact states: cushion,vx,vy,wx,wy,wz (cushion laws) or "
                 "vx1,vy1,wx1,wy1,wz1,vx2,vy2,wx2,wy2,wz2,x1,y1,x2,y2 (ball-ball laws)");
  sub.add_option("--out", o->out, "output CSV (sweep table, or post-impact states); required with --sweep, --states");
  sub.add_option("--plot", o->plot, "SVG figure of the sweep (and a PNG of it beside, same name, .png)");
  sub.add_option("--speed", o->speeds, "approach speeds, m/s: list a,b,c or start:stop:step")->capture_default_str();
  sub.add_option("--angles", o->angles,
                 "incidence angles from the normal (cushion) or cut "
                 "angles (ball-ball), deg")
      ->capture_default_str();
  sub.add_option("--spins", o->spins, "side spins in units of V/R (+: running / outside English)")
      ->capture_default_str();
  sub.add_option("--top", o->tops, "top spins in units of V/R (1: rolling, < 0: draw)")->capture_default_str();
  sub.add_option("--param", o->params, "law or baseline parameter, key=value (repeatable)");
  sub.add_option("--table", o->table, "preset of balls and cushion height: han2005 or match")->capture_default_str();
  sub.footer(
      "Sweep rows: cushion laws hit the right cushion with v = V (cos a, sin a) and report "
      "the rebound angle from the normal and the rebound speed; ball-ball laws send ball 1 "
      "into ball 2 at rest and report the object ball's throw and the cue ball's "
      "deflection (docs/laws.md).\nStates: columns are found by header name; other columns "
      "pass through. A bad row fails with its line number and writes nothing.");
  return [o] { return runLaw(*o); };
}

}  // namespace carom::cli
