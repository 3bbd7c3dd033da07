// The Python Image: a rendered frame (linear premultiplied float RGBA), the array the caller
// asked for (float32 as it is, or 8-bit sRGB as the PNG stores it) and the render's stats.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "volcast/image.h"
#include "volcast/renderer.h"

namespace volcast::python {

namespace py = pybind11;

struct PyImage {
  Image linear;
  std::vector<uint8_t> srgb8;  // filled when the caller asked for uint8
  bool asUint8 = false;
  py::dict stats;
};

// A render's RenderStats as image.stats gives them.
py::dict statsDict(const RenderStats& stats);

}  // namespace volcast::python
