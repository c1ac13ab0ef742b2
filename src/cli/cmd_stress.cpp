// carom stress [--shots N] [--seed S] [--adversarial] [--repeat K] [--save-failures DIR]
#include <cstdio>
#include <optional>

#include "carom/core/atomic_file.h"
#include "carom/stress/stress.h"
#include "cli/commands.h"
#include "cli/validators.h"

namespace carom::cli {
namespace {
struct StressCliOptions {
  long shots = 1000;
  uint64_t seed = 1;
  bool adversarial = false;
  int repeat = 1;
  int maxEvents = 20000;
  std::string saveFailures;
};

void printRow(const std::string& name, const StressCounts& c) {
  std::printf("%-14s %8ld %9ld %8ld %8ld %8ld %8ld %8ld %8ld %8ld\n", name.c_str(), c.shots, c.events, c.overlaps,
              c.offTable, c.energyGain, c.notEnded, c.nonFinite, c.warnings, c.rejected);
}

int runStressCmd(const StressCliOptions& o) {
  StressOptions so;
  so.shots = o.shots;
  so.seed = o.seed;
  so.adversarial = o.adversarial;
  so.adversarialRepeat = o.repeat;
  so.evolve.maxEvents = o.maxEvents;
  StressReport rep = runStress(so);

  std::printf("%-14s %8s %9s %8s %8s %8s %8s %8s %8s %8s\n", "family", "shots", "events", "overlap", "off", "energy",
              "no_end", "nan", "warning", "rejected");
  for (const auto& f : rep.families) printRow(f.family, f.counts);
  printRow("total", rep.total);
  std::printf("worst: overlap %.3g m, off table %.3g m, energy gain %.3g J\n", rep.total.worstOverlap,
              rep.total.worstOffTable, rep.total.worstEnergyGain);
  std::printf("thresholds: overlap > %g m, off table > %g m, energy gain > %g x max(1 J, E0)\n", kStressOverlap,
              kStressOffTable, kStressEnergy);
  std::printf("seed %llu, %.1f s\n", static_cast<unsigned long long>(o.seed), rep.seconds);

  // the failing cases' folder appears whole, or not at all (an earlier one is replaced whole;
  // none is written when nothing failed)
  std::optional<StagedFolder> saved;
  if (!o.saveFailures.empty() && !rep.failures.empty()) saved.emplace(o.saveFailures);
  for (size_t k = 0; k < rep.failures.size(); ++k) {
    const StressCase& c = rep.failures[k];
    const StressOutcome& r = rep.failureOutcomes[k];
    std::printf("FAIL %s %d/%d: %s: overlap %.3g m, off %.3g m, gain %.3g J, %s%s, warnings %d/%d/%d/%d%s%s\n",
                c.family.c_str(), c.copy, c.index, c.label.c_str(), r.maxOverlap, r.maxOffTable, r.maxEnergyGain,
                r.ended ? "ended" : "did not end", r.nonFinite ? ", NaN" : "", r.warnings.eventCap, r.warnings.timeCap,
                r.warnings.nonFinite, r.warnings.overlapFixed, r.rejected ? ", rejected: " : "", r.error.c_str());
    if (saved) {
      const std::string path =
          saved->str() + "/" + c.family + "_" + std::to_string(c.copy) + "_" + std::to_string(c.index) + ".json";
      writeFileAtomic(path, [&](std::ostream& s) { s << stressCaseJson(c); });
    }
  }
  if (saved) saved->commit();
  return rep.total.failures() == 0 ? 0 : 1;
}
}  // namespace

std::function<int()> setupStress(CLI::App& sub) {
  auto o = std::make_shared<StressCliOptions>();
  sub.add_option("--shots", o->shots, "random shots (both presets, speeds up to 8 m/s)")->check(kNonNegative);
  sub.add_option("--seed", o->seed, "seed of the random shots and the adversarial jitter");
  sub.add_flag("--adversarial", o->adversarial,
               "also run the adversarial set (corners, parallel rolling, clusters, cradles, "
               "grazing, simultaneous events, tunnelling, slow, fast, extreme spin)");
  sub.add_option("--repeat", o->repeat, "copies of the adversarial set (copy 0 exact, the rest jittered)")
      ->check(kPositive);
  sub.add_option("--max-events", o->maxEvents, "event cap per shot")->check(kPositive);
  sub.add_option("--save-failures", o->saveFailures,
                 "write each failing case as a scene file DIR/<family>_<copy>_<index>.json (the folder is "
                 "written whole at the end, replacing an earlier one; none when nothing failed)");
  sub.footer(
      "Counts shots with: an overlap deeper than 1e-9 m, a ball off the table by more "
      "than 1e-9 m, a rise of kinetic energy, no end (event or time cap), NaN, any warning.\n"
      "Overlap and off-table are checked exactly over every segment of every path.\n"
      "Exit status 0 when every count is zero, 1 otherwise.");
  return [o] { return runStressCmd(*o); };
}

}  // namespace carom::cli
