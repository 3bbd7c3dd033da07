// The keyword arguments of Renderer.render turned into the library's RenderOptions,
// TransferFunction and Camera, with the CLI's defaults (so equal arguments give equal images).
#pragma once

#include <pybind11/pybind11.h>

#include <array>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "py_distributed.h"
#include "py_volume.h"
#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/renderer.h"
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
// The same for a distributed volume: the camera frames the whole volume, and the TF's window
// defaults to the whole volume's value range.
RenderRequest makeRequest(const PyDistributedVolume& volume, const RenderArgs& args);

// "cpu", "cuda" or "auto" (ValueError otherwise).
Backend backendOf(const std::string& backend);

// render()'s keyword arguments, RenderArgs' fields in their order, for every renderer class:
//   cls.def("render", renderMethod<Renderer, Volume>(), py::arg("volume"), kw..., doc)
// (the CLI-parity tests set each one).
inline auto renderKeywords() {
  return std::make_tuple(
      py::kw_only(), py::arg("tf") = py::none(), py::arg("camera") = py::none(),
      py::arg("size") = py::none(), py::arg("mode") = "dvr", py::arg("step") = 0.5f,
      py::arg("ess") = py::none(), py::arg("iso") = py::none(), py::arg("window") = py::none(),
      py::arg("termination") = 0.99f, py::arg("shading") = true, py::arg("light") = py::none(),
      py::arg("background") = py::none(), py::arg("jitter") = false, py::arg("threads") = 0,
      py::arg("k") = 4, py::arg("dtype") = "float32");
}
template <class Renderer, class Volume>
auto renderMethod() {
  return [](Renderer& r, const Volume& volume, py::object tf, py::object camera, py::object size,
            const std::string& mode, float step, std::optional<std::string> ess,
            std::optional<float> iso, std::optional<std::pair<float, float>> window,
            float termination, bool shading, std::optional<std::array<float, 3>> light,
            std::optional<std::vector<float>> background, bool jitter, int threads, int k,
            const std::string& dtype) {
    return r.render(volume, RenderArgs{std::move(tf), std::move(camera), std::move(size), mode,
                                       step, std::move(ess), iso, window, termination, shading,
                                       light, std::move(background), jitter, threads, k, dtype});
  };
}
// Defines cls.render from the two above.
template <class Class, class Renderer, class Volume>
void defRender(Class& cls, const char* doc) {
  std::apply(
      [&](auto&&... kw) {
        cls.def("render", renderMethod<Renderer, Volume>(), py::arg("volume"), kw..., doc);
      },
      renderKeywords());
}

}  // namespace volcast::python
