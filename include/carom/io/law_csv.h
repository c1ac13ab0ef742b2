// CSV files of impact laws on their own (physics/law_table.h): a sweep's table, and pre-impact
// states in, post-impact states out (what `carom law --sweep` and `--states` write).
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "carom/physics/law.h"
#include "carom/physics/law_table.h"

namespace carom {

// CSV of a sweep: cushion laws
// `law,speed,side,top,incidence_deg,rebound_deg,rebound_speed,vx,vy,wx,wy,wz`; ball laws
// `law,speed,side,top,cut_deg,throw_deg,object_speed,cue_deflection_deg,cue_speed`.
void writeSweepCsv(std::ostream& out, LawKind kind, const std::vector<SweepRow>& rows);
// Applies the law to every row of a CSV of pre-impact states and returns the post-impact CSV.
// Cushion laws read `cushion,vx,vy,wx,wy,wz` (cushion = bottom/right/top/left), ball laws
// `vx1,vy1,wx1,wy1,wz1,vx2,vy2,wx2,wy2,wz2,x1,y1,x2,y2`; columns are found by header name, the
// header and every other column are kept as they are. Throws InputError naming `where` and the
// line for a missing column, a wrong cell count, a non-finite number or an unknown cushion.
std::string applyLawToStatesCsv(const ImpactLaw& law, const std::string& csv, const std::string& where);

}  // namespace carom
