#include "carom/io/shot_summary.h"

#include "carom/physics/rail_range.h"
#include "carom/physics/three_cushion.h"

namespace carom {

int impactCount(const Simulation& shot) {
  int impacts = 0;
  for (const Event& e : shot.events) impacts += e.type == EventType::BallBall || e.type == EventType::BallCushion;
  return impacts;
}

nlohmann::json shotSummaryJson(const std::string& sceneName, const Scene& sc, const Simulation& shot) {
  using nlohmann::json;
  const ThreeCushionReading r = readThreeCushion(sc.model, shot, sc.cueBall);
  const RailRangeCount rail = countRailRange(sc.model, shot);
  json j;
  j["scene"] = sceneName;
  j["table_preset"] = sc.model.table.preset;
  j["physics_preset"] = sc.model.physicsPreset;
  j["events"] = shot.events.size();
  j["impacts"] = impactCount(shot);
  j["rest_time_s"] = shot.restTime;
  j["cue_ball"] = shot.ids[size_t(sc.cueBall)];
  json cushions = json::array();
  for (const CushionContact& c : r.cushions)
    cushions.push_back({{"t_s", c.t},
                        {"cushion", cushionName(c.cushion)},
                        {"x_m", c.p.x()},
                        {"y_m", c.p.y()},
                        {"along_m", c.along},
                        {"diamond", c.diamond}});
  j["cushions"] = cushions;
  j["merged_rail_recontacts"] = r.mergedContacts;
  json hit = json::array();
  for (size_t k = 0; k < r.ballsHit.size(); ++k)
    hit.push_back({{"ball", shot.ids[size_t(r.ballsHit[k])]}, {"t_s", r.ballsHitTimes[k]}});
  j["balls_hit"] = hit;
  j["cushions_before_second"] = r.cushionsBeforeSecond;
  j["point"] = shot.ids.size() >= 3 ? json(r.scored) : json(nullptr);
  const RailLawRange range;
  j["rail_law"] = {{"eq26", rail.eq26},         {"range_m_per_s", {range.vLow, range.vHigh}},
                   {"impacts", rail.impacts},   {"below_range", rail.below},
                   {"above_range", rail.above}, {"fastest_m_per_s", rail.fastest}};
  const Warnings& w = shot.final.warnings;
  j["warnings"] = {{"event_cap", w.eventCap},
                   {"time_cap", w.timeCap},
                   {"non_finite", w.nonFinite},
                   {"overlap_fixed", w.overlapFixed}};
  return j;
}

}  // namespace carom
