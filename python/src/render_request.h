// The keyword arguments of Renderer.render turned into the library's RenderOptions,
// TransferFunction and Camera, with the CLI's defaults (so equal arguments give equal images).
#pragma once

#include <pybind11/pybind11.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "py_volume.h"
#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"

namespace volcast::python {

namespace py = pybind11;

struct RenderArgs {
  py::object tf = py::none();      // None (ct-soft-bone, the CLI's default for files), str, TF
  py::object camera = py::none();  // None (orbit 30, 20, 1, the CLI's --camera default), Camera
  py::object size = py::none();    // None (512x512), N, or (width, height)
  std::string mode = "dvr";
  float step = 0.5f;
  std::optional<std::string> ess;  // None: conservative (the CLI's default); none on the GPU array
  std::optional<float> iso;        // None: the middle of the TF window
  std::optional<std::pair<float, float>> window;
  float termination = 0.99f;
  bool shading = true;
  std::optional<std::array<float, 3>> light;
  std::optional<std::vector<float>> background;  // r, g, b[, a]
  bool jitter = false;
  int threads = 0;
  int k = 4;
  std::string dtype = "float32";
};

struct RenderRequest {
  RenderOptions options;
  TransferFunction tf;
  Camera camera;
  bool asUint8 = false;
};

// Validates everything before any rendering (ValueError with the field and the value).
RenderRequest makeRequest(const PyVolume& volume, const RenderArgs& args);

}  // namespace volcast::python
