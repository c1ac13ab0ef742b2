// The climb of a diagnosis ladder (ladder.h) and what it asks of the cases it climbs on. One
// shot (diagnose_search.cpp) and a dataset (dataset_diagnosis.cpp) each implement a Scorer; the
// order of the steps, the choice among the options, the backward step and the bounds are here
// only.
#pragma once
#include <string>
#include <vector>

#include "carom/diagnose/ladder.h"

namespace carom::ladder {

// A forward step's option: a candidate fitted fully with the set, over every case.
struct Option {
  std::string name;              // the candidate
  std::vector<std::string> set;  // the rung's set plus the candidate
  FitResult fit;
};

class Scorer {
 public:
  virtual ~Scorer() = default;
  virtual const LadderRules& rules() const = 0;
  // whether a forward step from `cur` is worth trying (one shot: room left above the floor)
  virtual bool worthStep(const Rung& cur) const = 0;
  // the candidates `open` (ladder::openCandidates of cur's set) screened, and the best few fitted
  // fully with cur's set; what was tried may be recorded in cur.tried
  virtual std::vector<Option> forward(Rung& cur, const std::vector<std::string>& open) = 0;
  // the candidates the last forward() screened but did not fit fully, fitted fully now: asked
  // before the climb would stop above the floor (empty where that costs too much)
  virtual std::vector<Option> forwardRest(Rung& cur) = 0;
  virtual bool inert(const FitResult& fit, const std::string& member) const = 0;
  // the rung of an option, scored (in sample; held out where the scorer validates)
  virtual Rung rungOf(const Option& o, const Rung& cur) = 0;
  // whether the rung is taken (the held-out gate), recorded in cur.tried where it is kept
  virtual bool accept(const Rung& next, Rung& cur, const std::string& name) = 0;
  // the fit of `without` (the rung's set less a member), from the rung's fit and any fitted subsets
  virtual FitResult without(const Rung& next, const std::vector<std::string>& without) = 0;
  // the rung before it is taken: its final fit and fields, with `changed` when the backward step
  // dropped members
  virtual void finish(Rung& next, const Rung& cur, bool changed) = 0;
  virtual void progress(const std::string& line) = 0;
};

// Forward steps (each followed by a backward step) from the last rung of `ladder` while the set
// has fewer than `maxRungs` members, at most 2 maxRungs steps (a step adds one member and may drop
// others: the cap ends any cycle). Candidates are `names`.
void climb(Scorer& s, std::vector<Rung>& ladder, const std::vector<std::string>& names, int maxRungs);

}  // namespace carom::ladder
