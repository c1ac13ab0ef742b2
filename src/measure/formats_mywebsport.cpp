// MyWebSport / SS telemetry JSON (docs/measurements.md).
//
// A match file holds Match.Sets[].Entries[]; an entry with tracking has PathTrackingId and
// PathTracking.DataSets[], one per ball, each with BallColor (1 white, 2 yellow, 3 red) and
// Coords[{DeltaT_500us, X, Y}]: time in units of 500 us since the shot began, X and Y normalised
// to the 2.84 x 1.42 m match table (0..1 from the lower-left corner). A file may also hold just one
// entry, one PathTracking object, or a bare DataSets array.
//
// Memory. A DOM of the whole file costs about 350 bytes per coordinate (three map nodes with
// their keys), six times the text: a file near the 256 MB size limit took over 2 GB. So the file
// is read by nlohmann's SAX interface into a DOM of everything but the Coords arrays, each of
// which is stored compactly on the side (32 bytes a coordinate) and stands in the DOM as a
// binary value (which JSON text cannot produce) holding its index. What a coordinate held that
// is not a number is kept as a flag, so the errors are those the DOM reading gave.
#include <cstdio>
#include <limits>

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

// one element of a Coords array: DeltaT_500us, X and Y as numbers, or what they were instead
struct Coord {
  enum Slot : unsigned char { Absent, Number, Null, Other };  // what a key held
  double t = 0.0, x = 0.0, y = 0.0;
  unsigned char st = Absent, sx = Absent, sy = Absent;
  bool object = true;  // false: the element was not an object
};
using CoordArrays = std::vector<std::vector<Coord>>;

// a SAX reader that builds the DOM (nlohmann's own builder) for everything but the Coords
// arrays, which go to `coords` and stand in the DOM as binary values with their index as subtype
class CoordsSax {
 public:
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  CoordsSax(json& root, CoordArrays& coords) : dom_(root, true), coords_(coords) {}

  bool null() { return depth_ ? scalar(Coord::Null, 0.0) : dom().null(); }
  bool boolean(bool b) { return depth_ ? scalar(Coord::Other, 0.0) : dom().boolean(b); }
  bool number_integer(number_integer_t v) { return depth_ ? scalar(Coord::Number, double(v)) : dom().number_integer(v); }
  bool number_unsigned(number_unsigned_t v) {
    return depth_ ? scalar(Coord::Number, double(v)) : dom().number_unsigned(v);
  }
  bool number_float(number_float_t v, const string_t& s) {
    return depth_ ? scalar(Coord::Number, double(v)) : dom().number_float(v, s);
  }
  bool string(string_t& s) { return depth_ ? scalar(Coord::Other, 0.0) : dom().string(s); }
  bool binary(binary_t& b) { return depth_ ? scalar(Coord::Other, 0.0) : dom().binary(b); }
  bool start_object(std::size_t n) {
    if (!depth_) return dom().start_object(n);
    if (depth_ == 1) coords_.back().emplace_back();  // an element
    else if (depth_ == 2) set(Coord::Other, 0.0);    // a key's value that is an object
    ++depth_;
    slot_ = nullptr;
    return true;
  }
  bool end_object() {
    if (!depth_) return dom().end_object();
    --depth_;
    return true;
  }
  bool start_array(std::size_t n) {
    if (!depth_ && coordsNext_) {  // the value of a Coords key: read on the side
      coordsNext_ = false;
      coords_.emplace_back();
      depth_ = 1;
      return true;
    }
    if (!depth_) return dom().start_array(n);
    if (depth_ == 1) notObject();
    else if (depth_ == 2) set(Coord::Other, 0.0);
    ++depth_;
    return true;
  }
  bool end_array() {
    if (!depth_) return dom().end_array();
    if (--depth_ > 0) return true;
    binary_t marker;  // the Coords array's place in the DOM
    marker.set_subtype(std::uint64_t(coords_.size() - 1));
    return dom().binary(marker);
  }
  bool key(string_t& k) {
    if (!depth_) {
      coordsNext_ = k == "Coords";
      return dom_.key(k);
    }
    if (depth_ == 2) {
      Coord& c = coords_.back().back();
      slot_ = k == "DeltaT_500us" ? &c.st : k == "X" ? &c.sx : k == "Y" ? &c.sy : nullptr;
      value_ = k == "DeltaT_500us" ? &c.t : k == "X" ? &c.x : k == "Y" ? &c.y : nullptr;
    }
    return true;
  }
  template <class Exception>
  bool parse_error(std::size_t, const std::string&, const Exception& ex) {
    throw ex;  // as json::parse does
  }
  bool is_errored() const { return false; }

 private:
  // the DOM builder, for any event outside Coords arrays but a key
  nlohmann::detail::json_sax_dom_parser<json>& dom() {
    coordsNext_ = false;
    return dom_;
  }
  // a scalar inside a Coords array: an element (depth 1, not an object) or a key's value (2)
  bool scalar(Coord::Slot s, double v) {
    if (depth_ == 1) notObject();
    else if (depth_ == 2) set(s, v);
    return true;
  }
  void notObject() {
    coords_.back().emplace_back();
    coords_.back().back().object = false;
  }
  // the current key's value (a later duplicate key wins, as in the DOM)
  void set(Coord::Slot s, double v) {
    if (!slot_) return;
    *slot_ = s;
    *value_ = v;
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  CoordArrays& coords_;
  int depth_ = 0;            // 0: outside a Coords array; 1: in it; 2: in an element; deeper: skipped
  bool coordsNext_ = false;  // the last event outside Coords arrays was the key "Coords"
  unsigned char* slot_ = nullptr;
  double* value_ = nullptr;
};

// the side-stored Coords array a DOM value stands for, or null
const std::vector<Coord>* coordsOf(const json& v, const CoordArrays& coords) {
  if (!v.is_binary() || !v.get_binary().has_subtype()) return nullptr;
  const auto k = size_t(v.get_binary().subtype());
  return k < coords.size() ? &coords[k] : nullptr;
}
}  // namespace

Measurement parseMyWebSportJson(const std::string& text, const std::string& source, const ReadOptions& opt) {
  json root;
  CoordArrays coordArrays;
  try {
    CoordsSax sax(root, coordArrays);
    json::sax_parse(text, &sax);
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
    const std::vector<Coord>* cs = d.is_object() && d.contains("Coords") ? coordsOf(d["Coords"], coordArrays) : nullptr;
    if (!cs) throw InputError(where, "expected an object with a Coords array");
    std::string name = d.contains("BallColor") && d["BallColor"].is_number_integer()
        ? ballName(d["BallColor"].get<int>())
        : ballName(int(b) + 1);
    rows.reserve(rows.size() + cs->size());
    for (size_t i = 0; i < cs->size(); ++i) {
      const Coord& c = (*cs)[i];
      auto at = [&] { return where + ".Coords[" + std::to_string(i) + "]"; };
      if (!c.object || c.st != Coord::Number) throw InputError(at(), "expected DeltaT_500us (a number)");
      RawSample r;
      r.line = int(i + 1);
      r.ball = name;
      r.t = c.t * 5e-4;
      auto coord = [&](unsigned char s, double v, const char* k) {
        if (s == Coord::Absent || s == Coord::Null) return double(NAN);
        if (s != Coord::Number) throw InputError(at() + "." + k, "expected a number");
        return v;
      };
      r.x = coord(c.sx, c.x, "X") * kMyWebSportLength;
      r.y = coord(c.sy, c.y, "Y") * kMyWebSportWidth;
      rows.push_back(std::move(r));
    }
  }
  coordArrays = CoordArrays();  // the side store is not needed past this point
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
