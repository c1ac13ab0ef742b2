// The validation battery of `carom diagnose` (include/carom/diagnose/battery.h): generates N
// synthetic shots with a known hidden truth, diagnoses each, scores the verdicts and prints the
// confusion matrix, the share named right per kind, the false-positive rate and how well the
// hidden parameters were recovered, against the targets of docs/diagnosis.md.
//
//   diagnose_battery [--cases 60] [--seed 1] [--first K] [--csv FILE] [--no-tracking]
//                    [--max-shot 10] [--max-fps 600] [--write DIR [--generate-only]]
//
// --write DIR writes every case as DIR/shots/NNN/{scene.json, measured.csv, hidden.txt} (the
// dataset layout, so `carom diagnose DIR/shots/NNN/scene.json DIR/shots/NNN/measured.csv`
// repeats one); --generate-only writes them without diagnosing.
//
// --first K starts at case K (resume): the rows of cases below K are taken from --csv FILE
// when it exists, so the summary covers the whole run. The CSV is rewritten (atomically) after
// every case. Progress, with an estimate of the time left, goes to stderr.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "carom/core/atomic_file.h"
#include "carom/core/error.h"
#include "carom/diagnose/battery.h"
#include "carom/measure/formats.h"

using namespace carom;

namespace {
// the targets the battery reports against (docs/diagnosis.md)
struct Targets {
  double singles = 0.90;   // share of single effects named right
  double pairs = 0.75;     // share of pairs named as the pair
  double controls = 0.95;  // share of controls with "no missing effect"
  double within = 0.90;    // share of recovered parameters within 15 %
};
constexpr Targets kTargets{};

// one row of the CSV: the case, the verdict and its score
struct Row {
  CaseScore score;
  std::string preset, hidden, note;
  double fps = 0, noise = 0, drop = 0, shotSeconds = 0, visibility = 0;
  bool tracking = false;
};

const char* kHeader =
    "index,kind,preset,hidden,expected,fps,noise_mm,drop,tracking,shot_s,visibility_mm,verdict,named,outcome,"
    "noise_floor_mm,baseline_rmse_mm,final_rmse_mm,recovery,seconds";

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool inQuotes = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (inQuotes) {
      if (ch == '"' && k + 1 < line.size() && line[k + 1] == '"') out.back() += '"', ++k;
      else if (ch == '"') inQuotes = false;
      else out.back() += ch;
    } else if (ch == '"') inQuotes = true;
    else if (ch == ',') out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void writeRow(std::ostream& o, const Row& r) {
  const CaseScore& s = r.score;
  std::string rec;
  for (const ParamRecovery& p : s.recovery)
    rec += (rec.empty() ? "" : ";") + p.name + ":" + fmt("%.6g", p.hidden) + ":" + fmt("%.6g", p.fitted);
  o << s.index << ',' << batteryKindName(s.kind) << ',' << r.preset << ',' << quoted(r.hidden) << ','
    << join(s.expected, "+") << ',' << r.fps << ',' << fmt("%.3f", r.noise * 1e3) << ',' << fmt("%.4f", r.drop) << ','
    << (r.tracking ? 1 : 0) << ',' << fmt("%.2f", r.shotSeconds) << ',' << fmt("%.1f", r.visibility * 1e3) << ','
    << quoted(s.verdict) << ',' << join(s.named, "+") << ',' << batteryOutcomeName(s.outcome) << ','
    << fmt("%.3f", s.noiseFloor * 1e3) << ',' << fmt("%.3f", s.baselineRmse * 1e3) << ','
    << fmt("%.3f", s.finalRmse * 1e3) << ',' << quoted(rec) << ',' << fmt("%.1f", s.seconds) << '\n';
}

BatteryKind kindFrom(const std::string& s, const std::string& where) {
  for (BatteryKind k : {BatteryKind::Control, BatteryKind::Single, BatteryKind::Pair})
    if (s == batteryKindName(k)) return k;
  throw InputError(where, "unknown kind \"" + s + "\"");
}

BatteryOutcome outcomeFrom(const std::string& s, const std::string& where) {
  for (BatteryOutcome o : {BatteryOutcome::Right, BatteryOutcome::Partial, BatteryOutcome::Wrong,
                           BatteryOutcome::FalsePositive, BatteryOutcome::Missed, BatteryOutcome::NoCandidate})
    if (s == batteryOutcomeName(o)) return o;
  throw InputError(where, "unknown outcome \"" + s + "\"");
}

double number(const std::string& s, const std::string& where) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {}
  if (s == "nan" || s == "-nan") return NAN;
  throw InputError(where, "\"" + s + "\" is not a number");
}

// the rows of an earlier run with index below `first`
std::vector<Row> readRows(const std::string& path, int first) {
  std::vector<Row> out;
  std::ifstream in(path);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (lineNo == 1 || line.empty()) continue;
    const std::string where = path + ":" + std::to_string(lineNo);
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() != 19) throw InputError(where, "expected 19 columns, got " + std::to_string(f.size()));
    Row r;
    CaseScore& s = r.score;
    s.index = int(number(f[0], where + " (index)"));
    if (s.index >= first) continue;
    s.kind = kindFrom(f[1], where + " (kind)");
    r.preset = f[2];
    r.hidden = f[3];
    s.expected = splitOn(f[4], '+');
    r.fps = number(f[5], where + " (fps)");
    r.noise = number(f[6], where + " (noise_mm)") * 1e-3;
    r.drop = number(f[7], where + " (drop)");
    r.tracking = f[8] == "1";
    r.shotSeconds = number(f[9], where + " (shot_s)");
    r.visibility = number(f[10], where + " (visibility_mm)") * 1e-3;
    s.verdict = f[11];
    s.named = splitOn(f[12], '+');
    s.outcome = outcomeFrom(f[13], where + " (outcome)");
    s.noiseFloor = number(f[14], where) * 1e-3;
    s.baselineRmse = number(f[15], where) * 1e-3;
    s.finalRmse = number(f[16], where) * 1e-3;
    for (const std::string& p : splitOn(f[17], ';')) {
      const std::vector<std::string> q = splitOn(p, ':');
      if (q.size() != 3) throw InputError(where + " (recovery)", "expected name:hidden:fitted, got \"" + p + "\"");
      ParamRecovery pr;
      pr.name = q[0];
      pr.hidden = number(q[1], where + " (recovery)");
      pr.fitted = number(q[2], where + " (recovery)");
      pr.relError = std::isfinite(pr.fitted) ? std::abs(pr.fitted - pr.hidden) / std::abs(pr.hidden) : INFINITY;
      s.recovery.push_back(pr);
    }
    s.seconds = number(f[18], where + " (seconds)");
    out.push_back(r);
  }
  return out;
}

void writeCsv(const std::string& path, const std::vector<Row>& rows) {
  writeFileAtomic(path, [&](std::ostream& o) {
    o << kHeader << '\n';
    for (const Row& r : rows) writeRow(o, r);
  });
}

std::string share(const BatterySummary::Share& s) {
  char b[80];
  std::snprintf(b, sizeof b, "%d/%d (%.0f %%)", s.right, s.cases, 100.0 * s.share());
  return b;
}

void printSummary(const std::vector<Row>& rows, int seed) {
  std::vector<CaseScore> scores;
  for (const Row& r : rows) scores.push_back(r.score);
  const BatterySummary s = summarizeBattery(scores);
  std::printf("\nbattery: %zu cases, seed %d\n\n", rows.size(), seed);
  std::printf("| hidden | cases | named right | verdicts (cases) |\n|---|---|---|---|\n");
  for (const auto& [hidden, named] : s.confusion) {
    int cases = 0;
    std::string list;
    for (const auto& [n, k] : named) {
      cases += k;
      list += (list.empty() ? "" : ", ") + n + " " + std::to_string(k);
    }
    const int right = named.count(hidden) ? named.at(hidden) : 0;
    std::printf("| %s | %d | %d | %s |\n", hidden.c_str(), cases, right, list.c_str());
  }
  auto verdictOf = [](double got, double want) { return got >= want ? "met" : "not met"; };
  std::printf("\nsingle effects named right:        %-16s target >= %.0f %%: %s\n", share(s.singles).c_str(),
              100 * kTargets.singles, verdictOf(s.singles.share(), kTargets.singles));
  std::printf("pairs named as the pair:           %-16s target >= %.0f %%: %s\n", share(s.pairs).c_str(),
              100 * kTargets.pairs, verdictOf(s.pairs.share(), kTargets.pairs));
  std::printf("controls with no missing effect:   %-16s target >= %.0f %%: %s\n", share(s.controls).c_str(),
              100 * kTargets.controls, verdictOf(s.controls.share(), kTargets.controls));
  std::printf("false-positive rate:               %d/%d (%.0f %%)\n", s.falsePositives, s.controls.cases,
              100.0 * s.falsePositiveRate());
  std::printf("outcomes:");
  for (const auto& [o, k] : s.outcomes) std::printf(" %s %d;", batteryOutcomeName(o), k);
  const double within = s.recovered ? double(s.within) / s.recovered : 0.0;
  std::printf(
      "\nparameters of right answers:       %d/%d within %.0f %% (%.0f %%), median relative error %.1f %%"
      "  target >= %.0f %%: %s\n",
      s.within, s.recovered, 100 * s.tolerance, 100 * within, 100 * s.medianRelError, 100 * kTargets.within,
      verdictOf(within, kTargets.within));
  double total = 0;
  for (const Row& r : rows) total += r.score.seconds;
  std::printf("diagnosis time: %.0f s in all, %.1f s per case\n", total, rows.empty() ? 0.0 : total / rows.size());
}

struct Options {
  int cases = 60, first = 0, seed = 1;
  std::string csv;
  bool noTracking = false;
  double maxShot = 10.0;
  double maxFps = 600.0;
  std::string write;
  bool generateOnly = false;
};

// the case as files `carom diagnose` reads, and its hidden truth
void writeCase(const std::string& dir, const BatteryCase& c) {
  char name[16];
  std::snprintf(name, sizeof name, "%03d", c.index);
  const std::filesystem::path d = std::filesystem::path(dir) / "shots" / name;
  std::filesystem::create_directories(d);
  writeFileAtomic((d / "scene.json").string(), [&](std::ostream& s) { s << c.sceneJson << '\n'; });
  writeFileAtomic((d / "measured.csv").string(), [&](std::ostream& s) { writeCaromCsv(s, c.measured); });
  writeFileAtomic((d / "hidden.txt").string(), [&](std::ostream& s) {
    s << "kind: " << batteryKindName(c.kind) << "\nexpected: " << batteryLabel(c.expected)
      << "\nhidden: " << c.hiddenSpec() << "\nfps: " << c.sampling.fps << "\nnoise_m: " << c.sampling.noise
      << "\ndrop: " << c.sampling.drop << "\ntracking: " << (c.tracking ? 1 : 0) << '\n';
  });
}

int run(const Options& o) {
  std::vector<Row> rows;
  if (o.first > 0 && !o.csv.empty() && std::filesystem::exists(o.csv)) rows = readRows(o.csv, o.first);
  BatteryOptions bo;
  bo.seed = std::uint64_t(o.seed);
  bo.trackingLike = !o.noTracking;
  bo.maxShotSeconds = o.maxShot;
  bo.maxFps = o.maxFps;
  const auto start = std::chrono::steady_clock::now();
  for (int i = o.first; i < o.cases; ++i) {
    const BatteryCase c = makeBatteryCase(i, bo);
    if (!o.write.empty()) writeCase(o.write, c);
    if (o.generateOnly) {
      std::fprintf(stderr, "[%d/%d] case %d %s %s written\n", i + 1, o.cases, i, batteryKindName(c.kind),
                   batteryLabel(c.expected).c_str());
      continue;
    }
    Row r;
    r.preset = c.scene.model.table.preset;
    r.hidden = c.hiddenSpec();
    r.fps = c.sampling.fps;
    r.noise = c.sampling.noise;
    r.drop = c.sampling.drop;
    r.tracking = c.tracking;
    r.shotSeconds = c.shotSeconds;
    r.visibility = c.visibility;
    try {
      const Diagnosis d = diagnose(c.fitCase());
      r.score = scoreCase(c, d);
    } catch (const std::exception& e) {
      // a diagnosis that throws is scored wrong, with the message as its verdict
      r.score = scoreVerdict(c, Verdict{}, {});
      r.score.verdict = std::string("error: ") + e.what();
      r.score.outcome = BatteryOutcome::Wrong;
    }
    rows.push_back(r);
    if (!o.csv.empty()) writeCsv(o.csv, rows);
    // progress with an estimate of the time left (display only)
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int done = i - o.first + 1, left = o.cases - i - 1;
    std::fprintf(stderr, "[%d/%d] case %d %s %s (%s, %.1f s shot, %g fps): %s -> %s (%.1f s); about %.0f min left\n",
                 i + 1, o.cases, i, batteryKindName(c.kind), batteryLabel(c.expected).c_str(), r.preset.c_str(),
                 c.shotSeconds, c.sampling.fps, r.score.verdict.c_str(), batteryOutcomeName(r.score.outcome),
                 r.score.seconds, elapsed / done * left / 60.0);
  }
  if (!o.generateOnly) printSummary(rows, o.seed);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"diagnose_battery: the diagnosis against synthetic shots with a known hidden truth"};
  Options o;
  app.add_option("--cases", o.cases,
                 "size of the battery: cases 0 to N-1 (default 60); with --first K, cases K to N-1 run")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.seed, "seed of the cases (default 1)");
  app.add_option("--first", o.first, "first case to run (resume; earlier rows come from --csv)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--csv", o.csv, "one row per case, rewritten after every case");
  app.add_flag("--no-tracking", o.noTracking,
               "no tracking-like cases (else every third: 50 Hz, 1 mm rounding, 2 mm moves)");
  app.add_option("--max-shot", o.maxShot, "longest true shot, s (default 10)")->check(CLI::Range(1.0, 600.0));
  app.add_option("--max-fps", o.maxFps, "highest frame rate drawn, 1/s (default 600)")->check(CLI::Range(50.0, 600.0));
  app.add_option("--write", o.write, "write every case to DIR/shots/NNN/{scene.json,measured.csv,hidden.txt}");
  app.add_flag("--generate-only", o.generateOnly, "write the cases (--write) without diagnosing them")
      ->needs(app.get_option("--write"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;  // --help: 0; a bad flag: its message and 1
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "diagnose_battery: %s\n", e.what());
    return 1;
  }
}
