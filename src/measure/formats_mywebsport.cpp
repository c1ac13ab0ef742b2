// MyWebSport / SS telemetry JSON (docs/measurements.md).
//
// A match file holds Match.Sets[].Entries[]; an entry with tracking has PathTrackingId and
// PathTracking.DataSets[], one per ball, each with BallColor (1 white, 2 yellow, 3 red) and
// Coords[{DeltaT_500us, X, Y}]: time in units of 500 us since the shot began, X and Y normalised
// to the 2.84 x 1.42 m match table (0..1 from the lower-left corner). A file may also hold just one
// entry, one PathTracking object, or a bare DataSets array.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "carom/core/error.h"
#include "carom/measure/formats.h"

namespace carom {
using nlohmann::json;

namespace {
std::string ballName(int color) {
  switch (color) {
    case 1: return "white";
    case 2: return "yellow";
    case 3: return "red";
    default: return "ball" + std::to_string(color);
  }
}

std::string idString(const json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number()) return std::to_string(j.get<double>());
  return "";
}
}  // namespace

Measurement parseMyWebSportJson(const std::string& text, const std::string& source, const ReadOptions& opt) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    // parse errors, and numbers too large for a double (out_of_range)
    throw InputError(source, std::string("malformed JSON: ") + e.what());
  }
  // collect the entries with tracking
  json wrapped;                                              // a bare DataSets array, wrapped as an entry
  std::vector<std::pair<std::string, const json*>> entries;  // (id, DataSets)
  auto addEntry = [&](const json& e) {
    if (!e.is_object()) return;
    const json* ds = nullptr;
    if (e.contains("PathTracking") && e["PathTracking"].is_object() && e["PathTracking"].contains("DataSets"))
      ds = &e["PathTracking"]["DataSets"];
    else if (e.contains("DataSets")) ds = &e["DataSets"];
    if (ds && ds->is_array() && !ds->empty())
      entries.push_back({e.contains("PathTrackingId") ? idString(e["PathTrackingId"]) : "", ds});
  };
  if (root.is_object() && root.contains("Match")) {
    // entries point into root: iterate the original, not a copy
    const json& match = root["Match"];
    static const json kNone = json::array();
    const json& sets = match.is_object() && match.contains("Sets") ? match["Sets"] : kNone;
    for (const json& s : sets)
      if (s.contains("Entries") && s["Entries"].is_array())
        for (const json& e : s["Entries"]) addEntry(e);
  } else if (root.is_array()) {
    if (!root.empty() && root[0].is_object() && root[0].contains("Coords")) {
      wrapped = {{"DataSets", root}};
      addEntry(wrapped);
    } else {
      for (const json& e : root) addEntry(e);
    }
  } else {
    addEntry(root);
  }
  if (entries.empty()) throw InputError(source, "no PathTracking.DataSets with coordinates in this MyWebSport file");
  size_t pick = 0;
  if (!opt.shotId.empty()) {
    pick = entries.size();
    for (size_t i = 0; i < entries.size(); ++i)
      if (entries[i].first == opt.shotId) pick = i;
    if (pick == entries.size())
      throw InputError(source,
                       "no entry with PathTrackingId " + opt.shotId + " (" + std::to_string(entries.size()) +
                           " entries with tracking, first " + entries[0].first + ")");
  }
  const json& ds = *entries[pick].second;
  std::vector<RawSample> rows;
  for (size_t b = 0; b < ds.size(); ++b) {
    const json& d = ds[b];
    const std::string where = source + ": DataSets[" + std::to_string(b) + "]";
    if (!d.is_object() || !d.contains("Coords") || !d["Coords"].is_array())
      throw InputError(where, "expected an object with a Coords array");
    std::string name = d.contains("BallColor") && d["BallColor"].is_number_integer()
        ? ballName(d["BallColor"].get<int>())
        : ballName(int(b) + 1);
    const json& cs = d["Coords"];
    for (size_t i = 0; i < cs.size(); ++i) {
      const json& c = cs[i];
      const std::string at = where + ".Coords[" + std::to_string(i) + "]";
      if (!c.is_object() || !c.contains("DeltaT_500us") || !c["DeltaT_500us"].is_number())
        throw InputError(at, "expected DeltaT_500us (a number)");
      RawSample r;
      r.line = int(i + 1);
      r.ball = name;
      r.t = c["DeltaT_500us"].get<double>() * 5e-4;
      auto coord = [&](const char* k) {
        if (!c.contains(k) || c[k].is_null()) return double(NAN);
        if (!c[k].is_number()) throw InputError(at + "." + k, "expected a number");
        return c[k].get<double>();
      };
      r.x = coord("X") * kMyWebSportLength;
      r.y = coord("Y") * kMyWebSportWidth;
      rows.push_back(r);
    }
  }
  Measurement m = buildMeasurement(std::move(rows), source, "mywebsport");
  m.notes.push_back("MyWebSport X, Y scaled by 2.84 x 1.42 m; BallColor 1/2/3 read as white/yellow/red");
  if (entries.size() > 1)
    m.notes.push_back("file holds " + std::to_string(entries.size()) + " tracked shots; used PathTrackingId " +
                      (entries[pick].first.empty() ? "(none)" : entries[pick].first) + " (--shot picks another)");
  return m;
}

void writeMyWebSportJson(std::ostream& out, const Measurement& m) {
  json ds = json::array();
  for (size_t b = 0; b < m.tracks.size(); ++b) {
    const Track& t = m.tracks[b];
    int color = t.ball == "white" ? 1 : t.ball == "yellow" ? 2 : t.ball == "red" ? 3 : int(b) + 1;
    json coords = json::array();
    for (const TrackSample& s : t.samples)
      coords.push_back({{"DeltaT_500us", std::llround(s.t / 5e-4)},
                        {"X", s.p.x() / kMyWebSportLength},
                        {"Y", s.p.y() / kMyWebSportWidth}});
    ds.push_back({{"BallColor", color}, {"Coords", coords}});
  }
  json root = {{"PathTrackingId", 1}, {"PathTracking", {{"DataSets", ds}}}};
  out << root.dump(1) << "\n";
}

}  // namespace carom
