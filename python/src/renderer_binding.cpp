// volcast.Renderer: one library Renderer per object; render() releases the GIL, so renderers on
// several threads work at once (one object renders one frame at a time: its lock).
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <mutex>

#include "bindings.h"
#include "py_image.h"
#include "py_volume.h"
#include "render_request.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"
#include "volcast/renderer.h"

namespace volcast::python {

namespace {

Backend backendOf(const std::string& s) {
  if (s == "cpu") return Backend::Cpu;
  if (s == "cuda") return Backend::Cuda;
  if (s == "auto") return Backend::Auto;
  throw Error(ErrorKind::Usage, "backend: expected cpu|cuda|auto, found '" + s + "'");
}

py::dict streamingDict(const StreamingStats& p) {
  using namespace py::literals;
  return py::dict("schedule"_a = p.schedule, "ess_on"_a = p.essOn, "units"_a = p.units,
                  "stage1_wall_ms"_a = p.stage1WallMs, "stage2_ms"_a = p.stage2Ms,
                  "copy_ms"_a = p.copyMs, "download_ms"_a = p.downloadMs,
                  "overlap_fraction"_a = p.overlapFraction);
}

py::dict statsDict(const RenderStats& s) {
  using namespace py::literals;
  py::dict d("total_ms"_a = s.totalMs, "stage1_ms"_a = s.stage1Ms, "stage2_ms"_a = s.stage2Ms,
             "samples"_a = s.samples, "rays"_a = s.rays, "skipped_fraction"_a = s.skippedFraction,
             "backend"_a = s.backend, "device"_a = s.device, "threads"_a = s.threads);
  if (!s.streaming.schedule.empty()) d["streaming"] = streamingDict(s.streaming);  // GPU
  return d;
}

class PyRenderer {
 public:
  PyRenderer(const std::string& backend, const std::optional<std::string>& gpuMemoryBudget) {
    GpuMemoryOptions memory;  // as the CLI: a CUDA renderer that goes out of core when needed
    memory.budgetBytes =
        parseGpuMemoryBudget(gpuMemoryBudget.value_or("auto"), "gpu_memory_budget");
    renderer_ = Renderer::create(backendOf(backend), memory);
  }

  PyImage render(const PyVolume& volume, const RenderArgs& args) {
    const RenderRequest req = makeRequest(volume, args);
    const std::shared_ptr<const Volume> vol = volume.volume;
    const uint64_t version = volume.version;
    PyImage out;
    RenderStats stats;
    double convertMs = 0;
    {
      py::gil_scoped_release nogil;  // before the lock: a waiting thread never holds the GIL
      std::lock_guard<std::mutex> lock(mutex_);
      if (vol != current_ || version != currentVersion_) {
        current_.reset();  // a failed setVolume leaves none set, not a stale one
        renderer_->setVolume(vol);
        current_ = vol;
        currentVersion_ = version;
      }
      out.linear = renderer_->render(req.camera, req.tf, req.options, &stats);
      if (req.asUint8) {
        const auto t0 = std::chrono::steady_clock::now();
        out.srgb8 = toSrgba8(out.linear);
        convertMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                        .count();
      }
    }
    out.asUint8 = req.asUint8;
    out.stats = statsDict(stats);
    if (req.asUint8) out.stats["convert_ms"] = convertMs;  // toSrgba8, after render()
    return out;
  }

  // Under the lock: a renderer may fill in its device name lazily while it renders.
  std::string backend() {
    return locked([this] { return renderer_->backendName(); });
  }
  std::string device() {
    return locked([this] { return renderer_->deviceName(); });
  }

 private:
  template <class F>
  std::string locked(F&& f) {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    return f();
  }

  std::unique_ptr<Renderer> renderer_;
  std::mutex mutex_;
  std::shared_ptr<const Volume> current_;
  uint64_t currentVersion_ = 0;
};

PyImage renderWith(PyRenderer& r, const PyVolume& volume, py::object tf, py::object camera,
                   py::object size, const std::string& mode, float step,
                   std::optional<std::string> ess, std::optional<float> iso,
                   std::optional<std::pair<float, float>> window, float termination, bool shading,
                   std::optional<std::array<float, 3>> light,
                   std::optional<std::vector<float>> background, bool jitter, int threads, int k,
                   const std::string& dtype) {
  // The parameters are RenderArgs' fields in their order (the CLI-parity tests set each one).
  return r.render(volume, RenderArgs{std::move(tf), std::move(camera), std::move(size), mode, step,
                                     std::move(ess), iso, window, termination, shading, light,
                                     std::move(background), jitter, threads, k, dtype});
}

}  // namespace

void bindRenderer(py::module_& m) {
  py::class_<PyRenderer>(m, "Renderer", R"doc(
Renderer(backend="auto", gpu_memory_budget=None): "cpu", "cuda", or "auto" (CUDA when a device is
present). gpu_memory_budget: bytes for the volume on the GPU ("8G", "512M"; None: automatic);
larger volumes are rendered from bricks. One renderer renders one frame at a time; use one per
thread to render in parallel (render() releases the GIL).
)doc")
      .def(py::init<const std::string&, const std::optional<std::string>&>(),
           py::arg("backend") = "auto", py::arg("gpu_memory_budget") = py::none())
      .def("render", &renderWith, py::arg("volume"), py::kw_only(), py::arg("tf") = py::none(),
           py::arg("camera") = py::none(), py::arg("size") = py::none(), py::arg("mode") = "dvr",
           py::arg("step") = 0.5f, py::arg("ess") = py::none(), py::arg("iso") = py::none(),
           py::arg("window") = py::none(), py::arg("termination") = 0.99f,
           py::arg("shading") = true, py::arg("light") = py::none(),
           py::arg("background") = py::none(), py::arg("jitter") = false, py::arg("threads") = 0,
           py::arg("k") = 4, py::arg("dtype") = "float32", R"doc(
Renders one frame; the defaults are the CLI's (`volcast render`), so equal arguments give the
CLI's image bit for bit on the CPU.

tf: a TransferFunction, a preset name or a JSON path (default "ct-soft-bone"); camera: a Camera
(default Camera.orbit(volume, 30, 20)); size: N or (width, height) (512); mode: "dvr", "mip" or
"iso"; step: sample distance in voxels (0.5); ess: "conservative" (default for host volumes: the
image of "none", with empty space skipped), "corners" or "none" (default for device arrays);
iso: the isosurface value in stored units (default: mid-window); window: (lo, hi) overrides the
TF's; termination: early ray termination alpha (0.99); shading; light: a world direction (None:
headlight); background: (r, g, b[, a]); jitter; threads: CPU threads (0 = all); k: region size
for skipping; dtype: "float32" (linear premultiplied) or "uint8" (sRGB, straight alpha).
Returns an Image (image.array, image.stats).
)doc")
      .def_property_readonly("backend", &PyRenderer::backend, "\"cpu\" or \"cuda\".")
      .def_property_readonly("device", &PyRenderer::device, "CPU model or GPU name.");
}

}  // namespace volcast::python
