// volcast.TransferFunction: presets, JSON files, control points (x, r, g, b, a).
#include <pybind11/stl.h>

#include "bindings.h"
#include "volcast/error.h"
#include "volcast/transfer_function.h"

namespace volcast::python {

namespace {

using Point = std::array<float, 5>;  // x, r, g, b, a
using Window = std::optional<std::pair<float, float>>;

TransferFunction fromPoints(const std::vector<Point>& points, const Window& window,
                            const std::string& name) {
  std::vector<ControlPoint> cps;
  cps.reserve(points.size());
  for (const Point& p : points)
    cps.push_back({p[0], p[1], p[2], p[3], p[4]});
  return TransferFunction(std::move(cps), window, name);  // validates, ValueError on bad points
}

std::vector<Point> pointsOf(const TransferFunction& tf) {
  std::vector<Point> out;
  for (const ControlPoint& p : tf.points())
    out.push_back({p.x, p.r, p.g, p.b, p.a});
  return out;
}

}  // namespace

void bindTransferFunction(py::module_& m) {
  py::class_<TransferFunction>(m, "TransferFunction", R"doc(
Piecewise-linear RGBA transfer function over a value window.

TransferFunction(points, window=None, name="custom"): points are (x, r, g, b, a) rows, all in
[0, 1], x strictly increasing; x is the position in the window (0 = its low end, 1 = its high
end), r, g, b linear colour, a the opacity per one-voxel step. window=(lo, hi) in stored-value
units; None uses the volume's value range. The same model as the CLI's --tf JSON files.
)doc")
      .def(py::init(&fromPoints), py::arg("points"), py::arg("window") = py::none(),
           py::arg("name") = "custom")
      .def_static("preset", &TransferFunction::preset, py::arg("name"),
                  "A built-in preset (presets() lists them).")
      .def_static("presets", &TransferFunction::presetNames, "The preset names.")
      .def_static("load", &TransferFunction::load, py::arg("path"), "Reads a TF JSON file.")
      .def_static("from_json", &TransferFunction::fromJson, py::arg("text"),
                  py::arg("source") = "<json>", "Parses TF JSON text.")
      .def_static("from_spec", &TransferFunction::fromSpec, py::arg("spec"),
                  "A preset name or a JSON file path, as the CLI's --tf takes it.")
      .def("to_json", &TransferFunction::toJson, "The TF as JSON text.")
      .def("save", &TransferFunction::save, py::arg("path"), "Writes the TF as a JSON file.")
      .def_property_readonly("points", &pointsOf, "The control points as (x, r, g, b, a) tuples.")
      .def_property_readonly("name", &TransferFunction::name)
      .def_property(
          "window", [](const TransferFunction& tf) { return tf.window; },
          [](TransferFunction& tf, const Window& w) {
            if (w && !(w->second > w->first))
              throw Error(ErrorKind::Usage, "window: expected lo,hi with hi > lo");
            tf.window = w;
          },
          "(lo, hi) in stored-value units, or None for the volume's range.")
      .def(
          "with_points",
          [](const TransferFunction& tf, const std::vector<Point>& points) {
            return fromPoints(points, tf.window, tf.name());
          },
          py::arg("points"), "A copy with other control points (same window and name).")
      .def(
          "evaluate",
          [](const TransferFunction& tf, float x) {
            const ControlPoint p = tf.evaluate(x);
            return py::make_tuple(p.r, p.g, p.b, p.a);
          },
          py::arg("x"), "(r, g, b, a) at window position x in [0, 1] (not premultiplied).")
      .def("__repr__", [](const TransferFunction& tf) {
        return "<volcast.TransferFunction '" + tf.name() + "', " +
               std::to_string(tf.points().size()) + " points>";
      });
}

}  // namespace volcast::python
