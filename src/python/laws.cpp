// The law registry and impact laws applied to pre-impact states given as arrays (`carom law`).
#include "carom/core/error.h"
#include "carom/physics/law.h"
#include "carom/physics/law_table.h"
#include "carom/table/table.h"
#include "python/bindings.h"

namespace carom::python {
namespace {

using Overrides = std::vector<std::pair<std::string, double>>;
using Column = py::array_t<double, py::array::forcecast | py::array::c_style>;

py::dict paramDict(const ParamSpec& s) {
  py::dict d;
  d["name"] = s.name;
  d["default"] = s.defaultValue;
  d["unit"] = s.unit;
  d["lo"] = s.lo;
  d["hi"] = s.hi;
  d["summary"] = s.summary;
  return d;
}

py::list laws() {
  py::list out;
  for (const Law* l : registeredLaws()) {
    py::dict d;
    d["name"] = l->name;
    d["kind"] = lawKindName(l->kind);
    d["summary"] = l->summary;
    d["source"] = l->source;
    d["candidate"] = l->candidate;
    py::list p;
    for (const ParamSpec& s : l->params) p.append(paramDict(s));
    d["params"] = p;
    out.append(d);
  }
  return out;
}

// every column the same length n (broadcasting is the Python side's)
py::ssize_t lengthOf(const std::vector<Column>& cols, const char* what) {
  const py::ssize_t n = cols.front().size();
  for (const Column& c : cols)
    if (c.ndim() != 1 || c.size() != n) throw InputError(what, "every state column must be a 1-D array of one length");
  return n;
}

// cushion laws: cushion names and vx, vy, wx, wy, wz -> the same five after the impact
std::vector<py::array_t<double>> applyCushion(const std::string& name, const Overrides& over, const std::string& preset,
                                              const std::vector<std::string>& cushions, const std::vector<Column>& in) {
  const ImpactLaw law = makeImpactLaw(name, over, preset);
  if (law.kind != LawKind::CushionImpact)
    throw InputError(name, "is a ball-ball law: give the states of two balls (apply_ball_law)");
  const py::ssize_t n = lengthOf(in, "states");
  if (py::ssize_t(cushions.size()) != n) throw InputError("cushion", "one cushion name per state");
  std::vector<py::array_t<double>> out;
  for (int j = 0; j < 5; ++j) out.emplace_back(n);  // five arrays (a copy would share one)
  for (py::ssize_t k = 0; k < n; ++k) {
    const auto c = cushionFromName(cushions[size_t(k)]);
    if (!c)
      throw InputError("cushion[" + std::to_string(k) + "]",
                       "unknown cushion \"" + cushions[size_t(k)] + "\" (known: bottom, right, top, left)");
    BallState b;
    b.v = Vec2(in[0].at(k), in[1].at(k));
    b.w = Vec3(in[2].at(k), in[3].at(k), in[4].at(k));
    law.cushion(cushionNormal(*c), b);
    const double r[5] = {b.v.x(), b.v.y(), b.w.x(), b.w.y(), b.w.z()};
    for (int j = 0; j < 5; ++j) out[size_t(j)].mutable_at(k) = r[j];
  }
  return out;
}

// ball-ball laws: vx1 vy1 wx1 wy1 wz1 vx2 vy2 wx2 wy2 wz2 x1 y1 x2 y2 -> the ten velocities after
std::vector<py::array_t<double>> applyBall(const std::string& name, const Overrides& over, const std::string& preset,
                                           const std::vector<Column>& in) {
  const ImpactLaw law = makeImpactLaw(name, over, preset);
  if (law.kind != LawKind::BallImpact)
    throw InputError(name, "is a cushion law: give one ball's state and the cushion (apply_cushion_law)");
  if (in.size() != 14) throw InputError("states", "expected 14 columns");
  const py::ssize_t n = lengthOf(in, "states");
  std::vector<py::array_t<double>> out;
  for (int j = 0; j < 10; ++j) out.emplace_back(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    BallState b[2];
    for (int i = 0; i < 2; ++i) {
      b[i].v = Vec2(in[size_t(5 * i)].at(k), in[size_t(5 * i + 1)].at(k));
      b[i].w = Vec3(in[size_t(5 * i + 2)].at(k), in[size_t(5 * i + 3)].at(k), in[size_t(5 * i + 4)].at(k));
      b[i].p = Vec2(in[size_t(10 + 2 * i)].at(k), in[size_t(11 + 2 * i)].at(k));
    }
    law.ballBall(b[0], b[1]);
    for (int i = 0; i < 2; ++i) {
      const double r[5] = {b[i].v.x(), b[i].v.y(), b[i].w.x(), b[i].w.y(), b[i].w.z()};
      for (int j = 0; j < 5; ++j) out[size_t(5 * i + j)].mutable_at(k) = r[j];
    }
  }
  return out;
}

}  // namespace

void bindLaws(py::module_& m) {
  m.def("laws", &laws);
  m.def("impact_law_names", &impactLawNames);
  m.def("apply_cushion_law", &applyCushion, py::arg("name"), py::arg("overrides"), py::arg("preset"),
        py::arg("cushions"), py::arg("states"));
  m.def("apply_ball_law", &applyBall, py::arg("name"), py::arg("overrides"), py::arg("preset"), py::arg("states"));
}

}  // namespace carom::python
