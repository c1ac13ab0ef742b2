// carom._carom: the module's entry point, the exception translation and the shared helpers.
#include "carom/core/error.h"
#include "python/bindings.h"

namespace carom::python {

py::object toPython(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::array_t<double> stateArray(const std::vector<BallState>& balls) {
  py::array_t<double> out({py::ssize_t(balls.size()), py::ssize_t(8)});
  auto a = out.mutable_unchecked<2>();
  for (size_t i = 0; i < balls.size(); ++i) {
    const BallState& b = balls[i];
    const double row[8] = {b.p.x(), b.p.y(), b.v.x(), b.v.y(), b.w.x(), b.w.y(), b.w.z(), double(int(b.phase))};
    for (int k = 0; k < 8; ++k) a(py::ssize_t(i), k) = row[k];
  }
  return out;
}

}  // namespace carom::python

PYBIND11_MODULE(_carom, m) {
  using namespace carom::python;
  m.doc() = "carom's compiled core (use the carom package, not this module)";
  // bad input (a scene, a measurement, an argument): one line naming the file and the key
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const carom::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
#ifdef CAROM_HAVE_RENDER
  m.attr("have_render") = true;
#else
  m.attr("have_render") = false;
#endif
  bindScene(m);
  bindSimulation(m);
  bindMeasure(m);
  bindAnalysis(m);
  bindLaws(m);
  bindRender(m);
}
