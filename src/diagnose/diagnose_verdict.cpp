// Stage 5 of diagnose(): the verdict, as data (ladder.h verdictOf, with the last rung's numbers;
// diagnose.h says what each verdict means, and nothing else), and the last rung's model. Its
// words are verdictLine's and the report's (diagnosisSentence, diagnose_report.h).
#include "diagnose/diagnose_stages.h"

namespace carom::diagnosis {

void verdict(Context& c) {
  Diagnosis& d = c.d;
  d.verdict = verdictOf(d.ladder, c.rules(), c.shot.model, 1, [](const Rung& r) { return r.fit.rmse; });
  d.finalModel = c.modelAt(d.ladder.back().laws, d.ladder.back().fit);
}

}  // namespace carom::diagnosis
