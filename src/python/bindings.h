// The compiled part of the `carom` Python package (carom._carom): thin wrappers of the library
// functions the CLI calls. Arguments and results are plain values, numpy arrays and JSON texts;
// the package's Python part (python/carom/) gives them names, docstrings and classes.
#pragma once
#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <nlohmann/json.hpp>

#include "carom/io/scene_json.h"
#include "carom/measure/track.h"
#include "carom/physics/evolve.h"

namespace carom::python {
namespace py = pybind11;

// A parsed scene, its state right after the strike (Scene::struck, computed once: a scene never
// changes) and the JSON text it was read from (written back with a fitted strike). All shared:
// simulate_many copies one handle per shot.
struct SceneHandle {
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<const std::string> text;
  std::shared_ptr<const State> struck;
};

// A simulated shot with the scene it came from (its model evaluates the paths).
struct SimulationHandle {
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<const Simulation> shot;
};

// A measurement as read or made.
struct MeasurementHandle {
  std::shared_ptr<const Measurement> m;
};

// JSON as Python objects (dict, list, float, ...), through the json module: the same values a
// reader of the file would get.
py::object toPython(const nlohmann::json& j);

// Ball states as an (n, 8) array of x, y, vx, vy, wx, wy, wz, phase code.
py::array_t<double> stateArray(const std::vector<BallState>& balls);

void bindScene(py::module_& m);
void bindSimulation(py::module_& m);
void bindMeasure(py::module_& m);
void bindAnalysis(py::module_& m);
void bindLaws(py::module_& m);
void bindRender(py::module_& m);

}  // namespace carom::python
