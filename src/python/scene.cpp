// Scenes: parsed by the library's reader (the CLI's validation and messages), read back as values.
#include <fstream>
#include <sstream>

#include "carom/core/error.h"
#include "carom/io/scene_writer.h"
#include "carom/physics/model.h"
#include "python/bindings.h"

namespace carom::python {
namespace {

SceneHandle parse(const std::string& text, const std::string& source) {
  auto scene = std::make_shared<const Scene>(parseScene(text, source));
  auto struck = std::make_shared<const State>(scene->struck());
  return {std::move(scene), std::make_shared<const std::string>(text), std::move(struck)};
}

SceneHandle load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

py::dict tableDict(const Model& m) {
  py::dict d;
  d["preset"] = m.table.preset;
  d["length"] = m.table.length;
  d["width"] = m.table.width;
  d["ball_radius"] = m.ball.R;
  d["ball_mass"] = m.ball.m;
  return d;
}

py::dict paramsDict(const PhysicsParams& p) {
  py::dict d;
  for (const ParamSpec& s : baselineParamSpecs()) d[s.name] = paramByName(p, s.name);
  return d;
}

py::list lawsList(const Model& m) {
  py::list out;
  for (const ActiveLaw& l : m.laws) {
    py::dict d;
    d["name"] = l.label;
    d["law"] = std::string(l.law->name);
    d["kind"] = std::string(lawKindName(l.law->kind));
    py::dict p;
    for (size_t k = 0; k < l.info.size() && k < l.params.size(); ++k) p[py::str(l.info[k].name)] = l.params[k];
    d["params"] = p;
    out.append(d);
  }
  return out;
}

}  // namespace

void bindScene(py::module_& m) {
  py::class_<SceneHandle>(m, "SceneHandle")
      .def_property_readonly("source", [](const SceneHandle& h) { return h.scene->source; })
      .def_property_readonly("text", [](const SceneHandle& h) { return h.text ? *h.text : std::string(); })
      .def_property_readonly("ids", [](const SceneHandle& h) { return h.scene->initial.ids; })
      .def_property_readonly("cue_ball",
                             [](const SceneHandle& h) { return h.scene->initial.ids[size_t(h.scene->cueBall)]; })
      .def_property_readonly("has_strike", [](const SceneHandle& h) { return h.scene->strike.has_value(); })
      .def_property_readonly("fps", [](const SceneHandle& h) { return h.scene->frames.fps; })
      .def_property_readonly("until", [](const SceneHandle& h) { return h.scene->frames.until; })
      .def_property_readonly("table", [](const SceneHandle& h) { return tableDict(h.scene->model); })
      .def_property_readonly("physics_preset", [](const SceneHandle& h) { return h.scene->model.physicsPreset; })
      .def_property_readonly("params", [](const SceneHandle& h) { return paramsDict(h.scene->model.params); })
      .def_property_readonly("laws", [](const SceneHandle& h) { return lawsList(h.scene->model); })
      .def("initial_state", [](const SceneHandle& h) { return stateArray(h.scene->initial.balls); })
      .def("struck_state", [](const SceneHandle& h) { return stateArray(h.struck->balls); });
  m.def("parse_scene", &parse, py::arg("text"), py::arg("source") = "<string>");
  m.def("load_scene", &load, py::arg("path"));
  m.def("phase_names", [] {
    std::vector<std::string> names;
    for (Phase p : {Phase::Sliding, Phase::Rolling, Phase::Spinning, Phase::Stationary}) names.push_back(phaseName(p));
    return names;
  });
  m.def("baseline_params", [] {
    py::list out;
    for (const ParamSpec& s : baselineParamSpecs()) {
      py::dict d;
      d["name"] = s.name;
      d["default"] = s.defaultValue;
      d["unit"] = s.unit;
      d["lo"] = s.lo;
      d["hi"] = s.hi;
      d["summary"] = s.summary;
      out.append(d);
    }
    return out;
  });
}

}  // namespace carom::python
