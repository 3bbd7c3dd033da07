#include "render_request.h"

#include <pybind11/stl.h>

#include "volcast/error.h"

namespace volcast::python {

namespace {

[[noreturn]] void badArgument(const std::string& name, const std::string& expected,
                              const std::string& found) {
  throw Error(ErrorKind::Usage, name + ": expected " + expected + ", found '" + found + "'");
}

std::array<int, 2> sizeOf(const py::object& size) {
  if (size.is_none()) return {512, 512};
  if (py::isinstance<py::int_>(size)) return {size.cast<int>(), size.cast<int>()};
  const auto wh = size.cast<std::array<int, 2>>();
  return {wh[0], wh[1]};
}

TransferFunction tfOf(const py::object& tf) {
  if (tf.is_none()) return TransferFunction::preset("ct-soft-bone");
  if (py::isinstance<py::str>(tf)) return TransferFunction::fromSpec(tf.cast<std::string>());
  return tf.cast<TransferFunction>();
}

EssMode essOf(const std::optional<std::string>& ess, const Volume& v) {
  if (!ess) return v.memory() == VoxelMemory::Host ? EssMode::Conservative : EssMode::None;
  const auto e = parseEssMode(*ess);
  if (!e) badArgument("ess", "none|corners|conservative", *ess);
  return *e;
}

RenderMode modeOf(const std::string& mode) {
  const auto m = parseRenderMode(mode);
  if (!m) badArgument("mode", "dvr|mip|iso", mode);
  return *m;
}

std::array<float, 4> backgroundOf(const std::optional<std::vector<float>>& background) {
  if (!background) return RenderOptions{}.background;
  const std::vector<float>& b = *background;
  if (b.size() != 3 && b.size() != 4)
    badArgument("background", "(r, g, b) or (r, g, b, a)", std::to_string(b.size()) + " values");
  return {b[0], b[1], b[2], b.size() > 3 ? b[3] : 1.0f};
}

RenderOptions optionsOf(const Volume& v, const RenderArgs& a) {
  const auto wh = sizeOf(a.size);
  // Designated fields, in RenderOptions' order; the rest keep their defaults.
  return RenderOptions{.width = wh[0],
                       .height = wh[1],
                       .stepVoxels = a.step,
                       .terminationAlpha = a.termination,
                       .mode = modeOf(a.mode),
                       .shading = a.shading,
                       .lightDirection = a.light,
                       .background = backgroundOf(a.background),
                       .jitter = a.jitter,
                       .ess = essOf(a.ess, v),
                       .regionSize = a.k,
                       .threads = a.threads};
}

// volume: the one rendered, or (distributed) the whole one's geometry, whose voxels are not
// here: then the window a TF without one gets.
RenderRequest requestFor(const Volume& volume,
                         const std::optional<std::pair<float, float>>& defaultWindow,
                         const RenderArgs& a) {
  RenderRequest r;
  r.options = optionsOf(volume, a);
  if (a.dtype != "float32" && a.dtype != "uint8") badArgument("dtype", "float32|uint8", a.dtype);
  r.asUint8 = a.dtype == "uint8";
  r.tf = tfOf(a.tf);
  if (a.window) {
    if (!(a.window->second > a.window->first))
      throw Error(ErrorKind::Usage, "window: expected lo,hi with hi > lo");
    r.tf.window = a.window;
  }
  if (r.options.mode == RenderMode::Iso) {  // as the CLI: the middle of the window by default
    const auto [lo, hi] =
        r.tf.window || !defaultWindow ? r.tf.resolveWindow(volume) : *defaultWindow;
    r.options.isoValue = a.iso ? *a.iso : 0.5f * (lo + hi);
  }
  r.options.validate();
  r.camera = a.camera.is_none() ? Camera::orbit(volume, 30.0f, 20.0f) : a.camera.cast<Camera>();
  return r;
}

}  // namespace

RenderRequest makeRequest(const PyVolume& v, const RenderArgs& a) {
  return requestFor(*v.volume, std::nullopt, a);
}

RenderRequest makeRequest(const PyDistributedVolume& v, const RenderArgs& a) {
  return requestFor(v.geometry, v.volume->defaultWindow(), a);
}

Backend backendOf(const std::string& s) {
  if (s == "cpu") return Backend::Cpu;
  if (s == "cuda") return Backend::Cuda;
  if (s == "auto") return Backend::Auto;
  throw Error(ErrorKind::Usage, "backend: expected cpu|cuda|auto, found '" + s + "'");
}

}  // namespace volcast::python
