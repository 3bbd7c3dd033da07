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

py::dict streamingDict(const StreamingStats& p) {
  using namespace py::literals;
  return py::dict("schedule"_a = p.schedule, "ess_on"_a = p.essOn, "units"_a = p.units,
                  "stage1_wall_ms"_a = p.stage1WallMs, "stage2_ms"_a = p.stage2Ms,
                  "copy_ms"_a = p.copyMs, "download_ms"_a = p.downloadMs,
                  "overlap_fraction"_a = p.overlapFraction);
}

}  // namespace

py::dict statsDict(const RenderStats& s) {
  using namespace py::literals;
  py::dict d("total_ms"_a = s.totalMs, "stage1_ms"_a = s.stage1Ms, "stage2_ms"_a = s.stage2Ms,
             "samples"_a = s.samples, "rays"_a = s.rays, "skipped_fraction"_a = s.skippedFraction,
             "backend"_a = s.backend, "device"_a = s.device, "threads"_a = s.threads);
  if (!s.streaming.schedule.empty()) d["streaming"] = streamingDict(s.streaming);  // GPU
  return d;
}

namespace {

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
    return lockedWithoutGil(mutex_, [this] { return renderer_->backendName(); });
  }
  std::string device() {
    return lockedWithoutGil(mutex_, [this] { return renderer_->deviceName(); });
  }

 private:
  std::unique_ptr<Renderer> renderer_;
  std::mutex mutex_;
  std::shared_ptr<const Volume> current_;
  uint64_t currentVersion_ = 0;
};

}  // namespace

void bindRenderer(py::module_& m) {
  py::class_<PyRenderer> cls(m, "Renderer", R"doc(
Renderer(backend="auto", gpu_memory_budget=None): "cpu", "cuda", or "auto" (CUDA when a device is
present). gpu_memory_budget: bytes for the volume on the GPU ("8G", "512M"; None: automatic);
larger volumes are rendered from bricks. One renderer renders one frame at a time; use one per
thread to render in parallel (render() releases the GIL).
)doc");
  cls.def(py::init<const std::string&, const std::optional<std::string>&>(),
          py::arg("backend") = "auto", py::arg("gpu_memory_budget") = py::none())
      .def_property_readonly("backend", &PyRenderer::backend, "\"cpu\" or \"cuda\".")
      .def_property_readonly("device", &PyRenderer::device, "CPU model or GPU name.");
  defRender<decltype(cls), PyRenderer, PyVolume>(cls, R"doc(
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
)doc");
}

}  // namespace volcast::python
