// Simulating scenes (one, or many on threads without the GIL) and reading the shot back as
// arrays: frames at a rate, the state at a time, the events, the summary and the CSV texts.
#include <sstream>

#include "carom/core/error.h"
#include "carom/core/parallel.h"
#include "carom/io/input_limits.h"
#include "carom/io/shot_summary.h"
#include "carom/io/simulate_scene.h"
#include "carom/io/trajectory_csv.h"
#include "carom/physics/sample.h"
#include "python/bindings.h"

namespace carom::python {
namespace {

struct SimulationBatch {
  std::vector<SimulationHandle> shots;
};

// the scene's shot as simulate(const Scene&) runs it, from the strike state computed at parse
SimulationHandle run(const SceneHandle& s) {
  const Scene& sc = *s.scene;
  auto shot = std::make_shared<const Simulation>(simulateStruck(sc.model, *s.struck, sc.strike ? sc.strike->ball : -1));
  return {s.scene, std::move(shot)};
}

// the frames the CLI's `simulate --out` writes at `fps` (the scene's frames.until), with its
// frame budget
std::vector<Frame> frames(const SimulationHandle& h, double fps, double until, const std::string& where) {
  if (!(fps > 0.0)) throw InputError(where, "fps must be positive");
  const Scene& sc = *h.scene;
  const Simulation& shot = *h.shot;
  const double span = until > 0.0 ? until : shot.restTime - shot.startTime();
  checkFrameBudget(fps, span, double(shot.ids.size()), kInputLimits.trajectoryRows, "trajectory rows", where);
  return sampleFrames(sc.model, shot, fps, until);
}

// (t, states, phases): t (n,), states (n, balls, 7) x y vx vy wx wy wz, phases (n, balls) codes
py::tuple sample(const SimulationHandle& h, double fps, double until, const std::string& where) {
  std::vector<Frame> fr;
  {
    py::gil_scoped_release nogil;
    fr = frames(h, fps, until, where);
  }
  const py::ssize_t n = py::ssize_t(fr.size()), nb = py::ssize_t(h.shot->ids.size());
  py::array_t<double> t(n);
  py::array_t<double> s({n, nb, py::ssize_t(7)});
  py::array_t<int8_t> ph({n, nb});
  auto ta = t.mutable_unchecked<1>();
  auto sa = s.mutable_unchecked<3>();
  auto pa = ph.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    ta(k) = fr[size_t(k)].t;
    for (py::ssize_t i = 0; i < nb; ++i) {
      const BallState& b = fr[size_t(k)].balls[size_t(i)];
      const double row[7] = {b.p.x(), b.p.y(), b.v.x(), b.v.y(), b.w.x(), b.w.y(), b.w.z()};
      for (int c = 0; c < 7; ++c) sa(k, i, c) = row[c];
      pa(k, i) = int8_t(b.phase);
    }
  }
  return py::make_tuple(t, s, ph);
}

// the events as columns: t, type, ball, other (ball id, cushion name or ""), x, y, diamond
// (NaN when not a cushion contact), speed (normal approach speed of impacts, else NaN)
py::dict events(const SimulationHandle& h) {
  const Simulation& shot = *h.shot;
  const py::ssize_t n = py::ssize_t(shot.events.size());
  py::array_t<double> t(n), x(n), y(n), diamond(n), speed(n);
  py::list type, ball, other;
  for (py::ssize_t k = 0; k < n; ++k) {
    const Event& e = shot.events[size_t(k)];
    t.mutable_at(k) = e.t;
    x.mutable_at(k) = e.p.x();
    y.mutable_at(k) = e.p.y();
    const bool cushion = e.type == EventType::BallCushion, impact = cushion || e.type == EventType::BallBall;
    diamond.mutable_at(k) = cushion ? e.diamond : NAN;
    speed.mutable_at(k) = impact ? e.speed : NAN;
    type.append(eventTypeName(e.type));
    ball.append(shot.ids[size_t(e.ball)]);
    other.append(e.type == EventType::BallBall ? shot.ids[size_t(e.other)]
                     : cushion                 ? std::string(cushionName(e.cushion))
                                               : std::string());
  }
  py::dict d;
  d["t"] = t;
  d["type"] = type;
  d["ball"] = ball;
  d["other"] = other;
  d["x"] = x;
  d["y"] = y;
  d["diamond"] = diamond;
  d["speed"] = speed;
  return d;
}

py::array_t<double> stateAt(const SimulationHandle& h, double t, bool before) {
  std::vector<BallState> balls;
  for (int i = 0; i < int(h.shot->ids.size()); ++i)
    balls.push_back(before ? h.shot->stateBefore(h.scene->model, i, t) : h.shot->stateAt(h.scene->model, i, t));
  return stateArray(balls);
}

}  // namespace

void bindSimulation(py::module_& m) {
  py::class_<SimulationHandle>(m, "SimulationHandle")
      .def_property_readonly("ids", [](const SimulationHandle& h) { return h.shot->ids; })
      .def_property_readonly("rest_time", [](const SimulationHandle& h) { return h.shot->restTime; })
      .def_property_readonly("start_time", [](const SimulationHandle& h) { return h.shot->startTime(); })
      .def("sample", &sample, py::arg("fps"), py::arg("until"), py::arg("where"))
      .def("events", &events)
      .def("state_at", &stateAt, py::arg("t"), py::arg("before") = false)
      .def("final_state", [](const SimulationHandle& h) { return stateArray(h.shot->final.balls); })
      .def("summary",
           [](const SimulationHandle& h, const std::string& name) {
             return toPython(shotSummaryJson(name, *h.scene, *h.shot));
           })
      .def("trajectory_csv",
           [](const SimulationHandle& h, double fps, double until, const std::string& where) {
             std::ostringstream out;
             writeTrajectoryCsv(out, h.shot->ids, frames(h, fps, until, where));
             return out.str();
           })
      .def("events_csv", [](const SimulationHandle& h) {
        std::ostringstream out;
        writeEventsCsv(out, *h.shot);
        return out.str();
      });

  m.def("simulate", [](const SceneHandle& s) {
    py::gil_scoped_release nogil;
    return run(s);
  });
  // the shots of simulate_many in one Python object: a handle per shot is made when it is read
  py::class_<SimulationBatch>(m, "SimulationBatch")
      .def("__len__", [](const SimulationBatch& b) { return b.shots.size(); })
      .def("get", [](const SimulationBatch& b, size_t i) {
        if (i >= b.shots.size()) throw py::index_error("shot index out of range");
        return b.shots[i];
      });
  m.def(
      "simulate_many",
      [](const std::vector<SceneHandle>& scenes, int jobs) {
        SimulationBatch out;
        out.shots.resize(scenes.size());
        {
          py::gil_scoped_release nogil;
          parallelFor(scenes.size(), jobs > 0 ? jobs : hardwareJobs(),
                      [&](size_t i) { out.shots[i] = run(scenes[i]); });
        }
        return out;
      },
      py::arg("scenes"), py::arg("jobs") = 0);
  m.def("hardware_jobs", &hardwareJobs);
}

}  // namespace carom::python
