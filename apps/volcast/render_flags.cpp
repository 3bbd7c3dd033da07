#include "render_flags.h"

#include <cmath>

#include "arg_parsing.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"

namespace volcast::cli {

namespace {

std::string presetList() {
  std::string names;
  for (const std::string& n : TransferFunction::presetNames())
    names += (names.empty() ? "" : ", ") + n;
  return names;
}

void addLookFlags(CLI::App& cmd, RenderFlags& f) {
  cmd.add_option("--tf", f.tf,
                 "Transfer function: a preset (" + presetList() +
                     ") or a JSON file (default: phantom for the built-in volume, ct-soft-bone "
                     "for files)");
  cmd.add_option("--window", f.window,
                 "Value window lo,hi of the TF (default: the volume's range; a series: its "
                 "first step's)");
  cmd.add_option("--size", f.size, "Image size WxH (or N for NxN)")->capture_default_str();
  cmd.add_option("--camera", f.camera,
                 "Orbit camera AZ,EL[,DIST] in degrees; DIST 1 frames the volume")
      ->capture_default_str();
  cmd.add_option("--fov", f.fov, "Vertical field of view in degrees")->capture_default_str();
  cmd.add_flag("--ortho", f.ortho, "Orthographic projection");
  cmd.add_option("--step", f.step, "Sample distance in voxels (of the smallest spacing)")
      ->capture_default_str();
  cmd.add_option("--termination", f.termination, "Early ray termination alpha (1 = off)")
      ->capture_default_str();
  cmd.add_option("--mode", f.mode, "dvr | mip | iso")->capture_default_str();
  cmd.add_option("--iso", f.iso, "Isosurface value in stored units (default: mid-window)");
  cmd.add_flag("--no-shading", f.noShading, "Disable gradient shading");
  cmd.add_option("--light", f.light, "Light direction x,y,z in world space (default: headlight)");
  cmd.add_option("--background", f.background, "Background r,g,b[,a] in [0,1]");
  cmd.add_flag("--jitter", f.jitter, "Jitter ray starts per pixel (against wood-grain)");
}

void addEngineFlags(CLI::App& cmd, RenderFlags& f) {
  cmd.add_option("--backend", f.backend, "cpu | cuda | auto")->capture_default_str();
  cmd.add_option("--threads", f.threads, "CPU threads (0 = all)")->capture_default_str();
  cmd.add_option("--cpu-path", f.cpuPath,
                 "CPU backend: fast (SIMD ray packets) or reference (the scalar core march); "
                 "within 1/255 per channel of each other")
      ->capture_default_str();
  cmd.add_option("--ess", f.ess,
                 "Empty-space skipping from a min-max octree: conservative (default: the image "
                 "of none, bit for bit, with the empty space skipped), corners (the seed's "
                 "approximation: each k x k region takes the union of its 4 corner rays' "
                 "segments; may miss thin features) or none")
      ->capture_default_str();
  cmd.add_option("--k", f.k, "Region size k: work lists per k x k pixels")->capture_default_str();
  cmd.add_option("--ess-on", f.essOn, "GPU backend: where stage 1 runs: cpu | gpu | auto")
      ->capture_default_str();
  cmd.add_option("--schedule", f.schedule,
                 "GPU backend, stage 1 on the CPU: pipelined | serial (baseline)")
      ->capture_default_str();
  cmd.add_option("--unit-tiles", f.unitTiles,
                 "GPU pipeline: tiles per streamed unit (0 = automatic)")
      ->capture_default_str();
  cmd.add_option("--workers", f.workers, "GPU pipeline: stage-1 threads (0 = automatic)")
      ->capture_default_str();
  cmd.add_option("--gpu-memory-budget", f.gpuMemoryBudget,
                 "GPU backend: bytes for the volume on the GPU (e.g. 8G, 512M) or auto (a "
                 "fraction of the free memory); a volume that does not fit is rendered from "
                 "bricks, and the output says so")
      ->capture_default_str();
}

// The GPU pipeline's flags into the options.
void setStreaming(RenderOptions& o, const RenderFlags& f) {
  const auto essOn = parseEssPlacement(f.essOn);
  if (!essOn)
    throw Error(ErrorKind::Usage, "--ess-on: expected cpu|gpu|auto, found '" + f.essOn + "'");
  o.streaming.essOn = *essOn;
  const auto schedule = parseStreamSchedule(f.schedule);
  if (!schedule) {
    throw Error(ErrorKind::Usage,
                "--schedule: expected pipelined|serial, found '" + f.schedule + "'");
  }
  o.streaming.schedule = *schedule;
  o.streaming.unitTiles = f.unitTiles;
  o.streaming.workers = f.workers;
}

}  // namespace

void addRenderFlags(CLI::App& cmd, RenderFlags& f) {
  addLookFlags(cmd, f);
  addEngineFlags(cmd, f);
}

RenderOptions renderOptionsFrom(const RenderFlags& f) {
  RenderOptions o;
  const auto sz = parseSize("--size", f.size);
  o.width = sz[0];
  o.height = sz[1];
  o.stepVoxels = f.step;
  o.terminationAlpha = f.termination;
  o.threads = f.threads;
  o.jitter = f.jitter;
  o.shading = !f.noShading;
  o.regionSize = f.k;
  const auto mode = parseRenderMode(f.mode);
  if (!mode) throw Error(ErrorKind::Usage, "--mode: expected dvr|mip|iso, found '" + f.mode + "'");
  o.mode = *mode;
  const auto ess = parseEssMode(f.ess);
  if (!ess) {
    throw Error(ErrorKind::Usage,
                "--ess: expected none|corners|conservative, found '" + f.ess + "'");
  }
  o.ess = *ess;
  const auto cpuPath = parseCpuPath(f.cpuPath);
  if (!cpuPath) {
    throw Error(ErrorKind::Usage, "--cpu-path: expected fast|reference, found '" + f.cpuPath + "'");
  }
  o.cpuPath = *cpuPath;
  setStreaming(o, f);
  if (!f.background.empty()) {
    const auto b = parseNumberList("--background", f.background, 3, 4);
    o.background = {float(b[0]), float(b[1]), float(b[2]), b.size() > 3 ? float(b[3]) : 1.0f};
  }
  if (!f.light.empty()) {
    const auto l = parseNumberList("--light", f.light, 3, 3);
    o.lightDirection = std::array<float, 3>{float(l[0]), float(l[1]), float(l[2])};
  }
  o.validate();  // refuse bad options before loading a large volume
  return o;
}

OrbitView orbitFrom(const RenderFlags& f) {
  const auto cam = parseNumberList("--camera", f.camera, 2, 3);
  if (cam.size() == 3 && !(cam[2] > 0)) {
    throw Error(ErrorKind::Usage,
                "--camera: distance must be positive, found " + std::to_string(cam[2]));
  }
  return {cam[0], cam[1], cam.size() > 2 ? cam[2] : 1.0};
}

Camera cameraFor(const Volume& volume, const RenderFlags& f, const OrbitView& view) {
  return Camera::orbit(volume, float(view.azimuth), float(view.elevation), float(view.distance),
                       f.ortho ? Projection::Orthographic : Projection::Perspective, f.fov);
}

TransferFunction transferFunctionFrom(const RenderFlags& f, bool demo) {
  TransferFunction tf = TransferFunction::fromSpec(!f.tf.empty() ? f.tf
                                                   : demo        ? "phantom"
                                                                 : "ct-soft-bone");
  if (!f.window.empty()) {
    const auto w = parseNumberList("--window", f.window, 2, 2);
    if (!(w[1] > w[0])) throw Error(ErrorKind::Usage, "--window: expected lo,hi with hi > lo");
    tf.window = std::pair<float, float>{float(w[0]), float(w[1])};
  }
  return tf;
}

void setIsoValue(RenderOptions& o, const RenderFlags& f, const TransferFunction& tf,
                 const Volume& volume) {
  if (o.mode != RenderMode::Iso) return;
  // Default iso value: the middle of the TF window.
  const auto [lo, hi] = tf.resolveWindow(volume);
  o.isoValue = std::isnan(f.iso) ? 0.5f * (lo + hi) : float(f.iso);
}

Backend backendFrom(const RenderFlags& f) {
  if (f.backend == "cpu") return Backend::Cpu;
  if (f.backend == "cuda") return Backend::Cuda;
  if (f.backend == "auto") return Backend::Auto;
  throw Error(ErrorKind::Usage, "--backend: expected cpu|cuda|auto, found '" + f.backend + "'");
}

std::unique_ptr<Renderer> rendererFrom(const RenderFlags& f) {
  GpuMemoryOptions memory;
  memory.budgetBytes = parseGpuMemoryBudget(f.gpuMemoryBudget);
  memory.threads = f.threads;
  return Renderer::create(backendFrom(f), memory);
}

}  // namespace volcast::cli
