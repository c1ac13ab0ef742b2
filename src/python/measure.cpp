// Measurements: every format `carom compare` reads, tracks made from arrays, and the carom CSV.
#include <cmath>
#include <sstream>

#include "carom/core/error.h"
#include "carom/measure/formats.h"
#include "python/bindings.h"

namespace carom::python {
namespace {

ReadOptions readOptions(const std::string& format, const std::optional<std::vector<double>>& corners, double length,
                        double width, const std::string& shot) {
  ReadOptions ro;
  ro.format = measureFormatFromName(format);
  if (corners) {
    if (corners->size() != 8)
      throw InputError("corners",
                       "expected 8 numbers u0,v0,u1,v1,u2,v2,u3,v3 (pixels of the lower-left, lower-right, "
                       "upper-right, upper-left nose corners)");
    std::array<Vec2, 4> c;
    for (size_t k = 0; k < 4; ++k) c[k] = Vec2((*corners)[2 * k], (*corners)[2 * k + 1]);
    ro.cornersPx = c;
  }
  ro.tableLength = length;
  ro.tableWidth = width;
  ro.shotId = shot;
  return ro;
}

MeasurementHandle wrap(Measurement m) { return {std::make_shared<const Measurement>(std::move(m))}; }

// tracks given as {ball: (t, x, y)} arrays (NaN x or y: a gap), through the readers' checks
MeasurementHandle fromArrays(const py::dict& tracks, const std::string& source) {
  std::vector<RawSample> rows;
  int line = 0;
  for (auto [key, value] : tracks) {
    const std::string ball = py::cast<std::string>(key);
    auto tup = py::cast<py::tuple>(value);
    if (tup.size() != 3) throw InputError(source + ": " + ball, "expected (t, x, y) arrays");
    auto t = py::cast<py::array_t<double, py::array::forcecast>>(tup[0]);
    auto x = py::cast<py::array_t<double, py::array::forcecast>>(tup[1]);
    auto y = py::cast<py::array_t<double, py::array::forcecast>>(tup[2]);
    if (t.ndim() != 1 || x.ndim() != 1 || y.ndim() != 1 || t.size() != x.size() || t.size() != y.size())
      throw InputError(source + ": " + ball, "t, x and y must be 1-D arrays of one length");
    for (py::ssize_t k = 0; k < t.size(); ++k) rows.push_back({t.at(k), ball, x.at(k), y.at(k), ++line});
  }
  return wrap(buildMeasurement(std::move(rows), source, "carom"));
}

py::list tracks(const MeasurementHandle& h) {
  py::list out;
  for (const Track& tr : h.m->tracks) {
    const py::ssize_t n = py::ssize_t(tr.samples.size());
    py::array_t<double> t(n), x(n), y(n);
    for (py::ssize_t k = 0; k < n; ++k) {
      t.mutable_at(k) = tr.samples[size_t(k)].t;
      x.mutable_at(k) = tr.samples[size_t(k)].p.x();
      y.mutable_at(k) = tr.samples[size_t(k)].p.y();
    }
    out.append(
        py::make_tuple(tr.ball, t, x, y, py::array_t<double>(py::ssize_t(tr.gapTimes.size()), tr.gapTimes.data())));
  }
  return out;
}

}  // namespace

void bindMeasure(py::module_& m) {
  py::class_<MeasurementHandle>(m, "MeasurementHandle")
      .def_property_readonly("source", [](const MeasurementHandle& h) { return h.m->source; })
      .def_property_readonly("format", [](const MeasurementHandle& h) { return h.m->format; })
      .def_property_readonly("notes", [](const MeasurementHandle& h) { return h.m->notes; })
      .def_property_readonly("sample_count", [](const MeasurementHandle& h) { return h.m->sampleCount(); })
      .def("tracks", &tracks)
      .def(
          "text",
          [](const MeasurementHandle& h, const std::string& format) {
            std::ostringstream out;
            const MeasureFormat f = measureFormatFromName(format);
            if (f == MeasureFormat::Carom) writeCaromCsv(out, *h.m);
            else if (f == MeasureFormat::Tracker) writeTrackerText(out, *h.m);
            else if (f == MeasureFormat::Kinovea) writeKinoveaCsv(out, *h.m);
            else if (f == MeasureFormat::MyWebSport) writeMyWebSportJson(out, *h.m);
            else throw InputError("format", "writes carom, tracker, kinovea or mywebsport, not " + format);
            return out.str();
          },
          py::arg("format") = "carom");
  m.def(
      "read_measurement",
      [](const std::string& path, const std::string& format, const std::optional<std::vector<double>>& corners,
         double length, double width, const std::string& shot) {
        return wrap(readMeasurement(path, readOptions(format, corners, length, width, shot)));
      },
      py::arg("path"), py::arg("format") = "auto", py::arg("corners") = py::none(), py::arg("length") = 2.84,
      py::arg("width") = 1.42, py::arg("shot") = "");
  m.def(
      "parse_measurement",
      [](const std::string& text, const std::string& source, const std::string& format,
         const std::optional<std::vector<double>>& corners, double length, double width, const std::string& shot) {
        return wrap(parseMeasurement(text, source, readOptions(format, corners, length, width, shot)));
      },
      py::arg("text"), py::arg("source"), py::arg("format") = "auto", py::arg("corners") = py::none(),
      py::arg("length") = 2.84, py::arg("width") = 1.42, py::arg("shot") = "");
  m.def("measurement_from_arrays", &fromArrays, py::arg("tracks"), py::arg("source") = "<arrays>");
}

}  // namespace carom::python
