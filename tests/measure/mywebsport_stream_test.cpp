// The MyWebSport reader streams the file (formats_mywebsport.cpp: a SAX reading with the Coords
// arrays stored compactly on the side). Here it is held against the whole-document reading it
// replaced, kept below as it was: on ordinary and odd files both give the same tracks, notes
// and error messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "carom/core/error.h"
#include "carom/measure/formats.h"

using namespace carom;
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

// the reading before streaming: the whole document parsed into nlohmann's DOM
Measurement wholeDocument(const std::string& text, const std::string& source, const ReadOptions& opt) {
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

// what a reading gives, as text: every track's samples and gaps and the notes, or the error
std::string outcome(const std::function<Measurement()>& read) {
  try {
    const Measurement m = read();
    std::string s = m.format + "\n";
    char buf[160];
    for (const Track& t : m.tracks) {
      s += t.ball + ":";
      for (const TrackSample& p : t.samples) {
        std::snprintf(buf, sizeof buf, " (%.17g %.17g %.17g)", p.t, p.p.x(), p.p.y());
        s += buf;
      }
      for (double g : t.gapTimes) {
        std::snprintf(buf, sizeof buf, " gap %.17g", g);
        s += buf;
      }
      s += "\n";
    }
    for (const std::string& n : m.notes) s += n + "\n";
    return s;
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}
}  // namespace

TEST_CASE("MyWebSport: the streamed reading gives what the whole-document reading gave", "[measure]") {
  const std::string c2 = R"([{"DeltaT_500us": 0, "X": 0.25, "Y": 0.5}, {"DeltaT_500us": 40, "X": 0.26, "Y": 0.51}])";
  const std::vector<std::string> docs = {
      // ordinary: one entry, a bare DataSets array, a match of two, a bare entry with DataSets
      R"({"PathTrackingId": 17, "PathTracking": {"DataSets": [{"BallColor": 1, "Coords": )" + c2 +
          R"(}, {"BallColor": 3, "Coords": [{"DeltaT_500us": 0, "X": 0.75, "Y": 0.25}]}]}})",
      R"([{"BallColor": 2, "Coords": )" + c2 + "}]",
      R"({"Match": {"Sets": [{"Entries": [{"PathTrackingId": 1, "PathTracking": {"DataSets": [{"BallColor": 2, "Coords": )" +
          c2 + R"(}]}}, {"PathTrackingId": "b", "PathTracking": {"DataSets": [{"Coords": )" + c2 + "}]}}]}]}}",
      R"({"DataSets": [{"BallColor": 7, "Coords": )" + c2 + "}]}",
      // gaps and odd values inside a coordinate
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": null, "Y": 0.5}, {"DeltaT_500us": 2, "Y": 0.5, "X": 0.1}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": "0.1", "Y": 0.5}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": 0.1, "Y": [0.5]}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": {"v": 1}, "Y": 0.5}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": null, "X": 0.1, "Y": 0.5}]}]})",
      R"({"DataSets": [{"Coords": [{"X": 0.1, "Y": 0.5}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": true, "X": 0.1, "Y": 0.5}]}]})",
      R"({"DataSets": [{"Coords": [3, {"DeltaT_500us": 0, "X": 0.1, "Y": 0.5}]}]})",
      R"({"DataSets": [{"Coords": [[0, 0.1, 0.5]]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": 0.1, "Y": 0.5, "Q": {"Coords": [1, {"a": [2]}]}}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": 0.1, "X": 0.3, "Y": 0.5, "DeltaT_500us": 4}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 1e2, "X": -0, "Y": 1e-3}, {"DeltaT_500us": 18446744073709551615, "X": 0, "Y": 0}]}]})",
      // Coords that is not an array, an empty one, one given twice, Coords elsewhere
      R"({"DataSets": [{"BallColor": 1, "Coords": 5}]})",
      R"({"DataSets": [{"BallColor": 1, "Coords": {"DeltaT_500us": 0}}]})",
      R"({"DataSets": [{"BallColor": 1, "Coords": []}]})",
      R"({"DataSets": [{"BallColor": 1, "Coords": [{"DeltaT_500us": 0, "X": 0.9, "Y": 0.9}], "Coords": )" + c2 + "}]}",
      R"({"Coords": [1, 2], "DataSets": [{"Coords": )" + c2 + "}]}",
      R"([{"Coords": 5}, [{"Coords": )" + c2 + "}]]",
      R"({"DataSets": [{"Coords": 5, "x": [{"DeltaT_500us": 0}]}]})",
      R"({"DataSets": [5, {"Coords": )" + c2 + "}]}",
      // no tracking, bad JSON
      R"({"foo": 1})",
      R"({"PathTracking": )",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": 1e999, "Y": 0.3}]}]})",
      R"({"DataSets": [{"Coords": [{"DeltaT_500us": 0, "X": 0.1, "Y": 0.3}]}]} trailing)",
  };
  for (const std::string& d : docs) {
    INFO(d);
    for (const std::string shot : {"", "b", "1"}) {
      ReadOptions opt;
      opt.shotId = shot;
      const std::string now = outcome([&] { return parseMyWebSportJson(d, "m.json", opt); });
      const std::string before = outcome([&] { return wholeDocument(d, "m.json", opt); });
      CHECK(now == before);
    }
  }
}
