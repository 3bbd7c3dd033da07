// volcast render: one image of a volume to PNG.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "arg_parsing.h"
#include "commands.h"
#include "mapped_source.h"
#include "render_distributed.h"
#include "volcast/distributed.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"
#include "volcast/io.h"
#include "volcast/mapped_volume.h"
#include "volcast/output_file.h"
#include "volcast/renderer.h"
#include "volume_source.h"

namespace volcast::cli {

namespace {

struct RenderArgs {
  VolumeSourceArgs source;
  std::string output = "volcast.png";
  std::string tf;  // empty: "phantom" for the built-in demo volume, else "ct-soft-bone"
  std::string window, size = "512x512", camera = "30,20", background, light;
  std::string mode = "dvr", backend = "auto", ess = "conservative", cpuPath = "fast";
  std::string essOn = "auto", schedule = "pipelined", timeline;  // the GPU pipeline
  int unitTiles = 0, workers = 0;
  double iso = std::numeric_limits<double>::quiet_NaN();
  float step = 0.5f, termination = 0.99f, fov = 30.0f;
  int threads = 0, bits = 8, k = 4;
  bool jitter = false, noShading = false, ortho = false, stats = false;
  std::string gpuMemoryBudget = "auto";  // out of core (issue 7)
  bool mmap = false;
};

std::string presetList() {
  std::string names;
  for (const std::string& n : TransferFunction::presetNames())
    names += (names.empty() ? "" : ", ") + n;
  return names;
}

// The outputs, checked before the volume loads (paths, formats) and again once it has, before
// rendering (no output may be a file the load read, detached data included).
void checkOutputs(const RenderArgs& a) {
  imageFormatFor(a.output, "-o");
  checkOutputPath(a.output, "-o");
  if (!a.timeline.empty()) {
    const std::string ext = outputExtension(a.timeline);
    if (ext != ".json" && ext != ".csv") {
      throw Error(ErrorKind::Usage,
                  "--timeline: expected a .json or .csv path, found '" + a.timeline + "'");
    }
    checkOutputPath(a.timeline, "--timeline");
  }
}

Backend parseBackend(const std::string& s) {
  if (s == "cpu") return Backend::Cpu;
  if (s == "cuda") return Backend::Cuda;
  if (s == "auto") return Backend::Auto;
  throw Error(ErrorKind::Usage, "--backend: expected cpu|cuda|auto, found '" + s + "'");
}

int runRender(const RenderArgs& a) {
  RenderOptions o;
  const auto sz = parseSize("--size", a.size);
  o.width = sz[0];
  o.height = sz[1];
  o.stepVoxels = a.step;
  o.terminationAlpha = a.termination;
  o.threads = a.threads;
  o.jitter = a.jitter;
  o.shading = !a.noShading;
  o.regionSize = a.k;
  const auto mode = parseRenderMode(a.mode);
  if (!mode) throw Error(ErrorKind::Usage, "--mode: expected dvr|mip|iso, found '" + a.mode + "'");
  o.mode = *mode;
  const auto ess = parseEssMode(a.ess);
  if (!ess) {
    throw Error(ErrorKind::Usage,
                "--ess: expected none|corners|conservative, found '" + a.ess + "'");
  }
  o.ess = *ess;
  const auto cpuPath = parseCpuPath(a.cpuPath);
  if (!cpuPath) {
    throw Error(ErrorKind::Usage, "--cpu-path: expected fast|reference, found '" + a.cpuPath + "'");
  }
  o.cpuPath = *cpuPath;
  const auto essOn = parseEssPlacement(a.essOn);
  if (!essOn)
    throw Error(ErrorKind::Usage, "--ess-on: expected cpu|gpu|auto, found '" + a.essOn + "'");
  o.streaming.essOn = *essOn;
  const auto schedule = parseStreamSchedule(a.schedule);
  if (!schedule) {
    throw Error(ErrorKind::Usage,
                "--schedule: expected pipelined|serial, found '" + a.schedule + "'");
  }
  o.streaming.schedule = *schedule;
  o.streaming.unitTiles = a.unitTiles;
  o.streaming.workers = a.workers;
  if (!a.background.empty()) {
    const auto b = parseNumberList("--background", a.background, 3, 4);
    o.background = {float(b[0]), float(b[1]), float(b[2]), b.size() > 3 ? float(b[3]) : 1.0f};
  }
  if (!a.light.empty()) {
    const auto l = parseNumberList("--light", a.light, 3, 3);
    o.lightDirection = std::array<float, 3>{float(l[0]), float(l[1]), float(l[2])};
  }
  o.validate();  // refuse bad options before loading a large volume
  checkOutputs(a);
  const auto cam = parseNumberList("--camera", a.camera, 2, 3);
  if (cam.size() == 3 && !(cam[2] > 0)) {
    throw Error(ErrorKind::Usage,
                "--camera: distance must be positive, found " + std::to_string(cam[2]));
  }

  const std::string tfSpec =
      !a.tf.empty() ? a.tf : (a.source.file.empty() ? "phantom" : "ct-soft-bone");
  TransferFunction tf = TransferFunction::fromSpec(tfSpec);
  if (!a.window.empty()) {
    const auto w = parseNumberList("--window", a.window, 2, 2);
    if (!(w[1] > w[0])) throw Error(ErrorKind::Usage, "--window: expected lo,hi with hi > lo");
    tf.window = std::pair<float, float>{float(w[0]), float(w[1])};
  }
  if (launchedUnderMpi()) {  // mpirun -np N volcast render: this rank's part (docs/distributed.md)
    if (!a.timeline.empty() || a.gpuMemoryBudget != "auto") {
      throw Error(ErrorKind::Usage, "--timeline, --gpu-memory-budget: not available under mpirun");
    }
    return renderDistributed({a.source, a.output, a.bits, a.stats, tf, o, a.iso, cam, a.ortho,
                              a.fov, parseBackend(a.backend)});
  }
  GpuMemoryOptions memory;
  memory.budgetBytes = parseGpuMemoryBudget(a.gpuMemoryBudget);
  memory.threads = a.threads;
  std::unique_ptr<Renderer> renderer = Renderer::create(parseBackend(a.backend), memory);

  std::shared_ptr<Volume> volume = a.mmap ? mapVolumeSource(a.source) : loadVolumeSource(a.source);
  checkOutputs(a);
  if (o.mode == RenderMode::Iso) {
    // Default iso value: the middle of the TF window.
    const auto [lo, hi] = tf.resolveWindow(*volume);
    o.isoValue = std::isnan(a.iso) ? 0.5f * (lo + hi) : float(a.iso);
  }
  const Camera camera =
      Camera::orbit(*volume, float(cam[0]), float(cam[1]), cam.size() > 2 ? float(cam[2]) : 1.0f,
                    a.ortho ? Projection::Orthographic : Projection::Perspective, a.fov);
  renderer->setVolume(volume);
  RenderStats stats;
  const Image image = renderer->render(camera, tf, o, &stats);
  checkMappedFilesIntact();  // --mmap: a file truncated while rendering is an error, not an image
  writeImage(a.output, image, a.bits);  // .exr: OpenEXR float (half with --bits 16)
  const std::string path = std::filesystem::absolute(a.output).string();
  // Which backend ran and on what: CPU threads, or the GPU card.
  const std::string where = stats.backend == "cpu"
                                ? stats.device + ", " + std::to_string(stats.threads) +
                                      " threads, " + stats.cpuPath + " path"
                                : stats.device;
  std::printf("wrote %s\n  image %dx%d, backend %s (%s), render %.1f ms\n", path.c_str(), o.width,
              o.height, stats.backend.c_str(), where.c_str(), stats.totalMs);
  if (const ResidencyReport* r = residencyOf(*renderer)) {
    std::printf("  %s\n", r->describe().c_str());
    const BrickedFrameReport* b = lastBrickedFrame(*renderer);
    if (b && a.stats) std::printf("  %s\n", b->describe().c_str());
  }
  if (a.stats) {
    std::printf(
        "  volume %s %lldx%lldx%lld %s; samples %llu (%.1f M/s); stage 1 %.2f ms, stage 2 %.2f "
        "ms\n",
        volume->source.c_str(), (long long)volume->dims().x, (long long)volume->dims().y,
        (long long)volume->dims().z, std::string(toString(volume->type())).c_str(),
        (unsigned long long)stats.samples, stats.samples / (stats.stage2Ms * 1e3), stats.stage1Ms,
        stats.stage2Ms);
    const StreamingStats& p = stats.streaming;
    if (!p.schedule.empty() && p.schedule != "single-shot") {
      std::printf(
          "  pipeline: stage 1 on %s (%s%s), %d units of %d tiles (%d launched), %d workers, "
          "k=%d\n  stage 1 %.2f ms wall (%.2f ms summed), stage 2 %.2f ms, copies %.3f ms, "
          "image %.3f ms\n  GPU waiting for work lists %.3f ms, overlap %.0f%%, skipped %.1f%%\n",
          p.essOn.c_str(), p.schedule.c_str(), p.reused ? ", lists reused" : "", p.units,
          p.unitTiles, p.unitsLaunched, p.workers, p.regionSize, p.stage1WallMs, p.stage1CpuMs,
          p.stage2Ms, p.copyMs, p.downloadMs, p.gpuWaitMs, 100.0 * p.overlapFraction,
          100.0 * stats.skippedFraction);
    }
  }
  if (!a.timeline.empty()) {
    const bool csv = outputExtension(a.timeline) == ".csv";
    writeFileAtomically(a.timeline,
                        csv ? stats.streaming.timelineCsv() : stats.streaming.timelineJson(),
                        "--timeline");
    std::printf("wrote %s\n", a.timeline.c_str());
  }
  return 0;
}

}  // namespace

namespace {
void addRenderCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a volume to a PNG image");
  // A flag given twice takes the last value (scripts pass defaults that users may override).
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  addVolumeSourceOptions(*cmd, args->source);
  cmd->add_option("-o,--output", args->output, "Output image: .png, or .exr (OpenEXR)")
      ->capture_default_str();
  cmd->add_option("--tf", args->tf,
                  "Transfer function: a preset (" + presetList() +
                      ") or a JSON file (default: phantom for the built-in volume, ct-soft-bone "
                      "for files)");
  cmd->add_option("--window", args->window,
                  "Value window lo,hi of the TF (default: the volume's range)");
  cmd->add_option("--size", args->size, "Image size WxH (or N for NxN)")->capture_default_str();
  cmd->add_option("--camera", args->camera,
                  "Orbit camera AZ,EL[,DIST] in degrees; DIST 1 frames the volume")
      ->capture_default_str();
  cmd->add_option("--fov", args->fov, "Vertical field of view in degrees")->capture_default_str();
  cmd->add_flag("--ortho", args->ortho, "Orthographic projection");
  cmd->add_option("--step", args->step, "Sample distance in voxels (of the smallest spacing)")
      ->capture_default_str();
  cmd->add_option("--termination", args->termination, "Early ray termination alpha (1 = off)")
      ->capture_default_str();
  cmd->add_option("--mode", args->mode, "dvr | mip | iso")->capture_default_str();
  cmd->add_option("--iso", args->iso, "Isosurface value in stored units (default: mid-window)");
  cmd->add_flag("--no-shading", args->noShading, "Disable gradient shading");
  cmd->add_option("--light", args->light,
                  "Light direction x,y,z in world space (default: headlight)");
  cmd->add_option("--background", args->background, "Background r,g,b[,a] in [0,1]");
  cmd->add_option("--backend", args->backend, "cpu | cuda | auto")->capture_default_str();
  cmd->add_option("--threads", args->threads, "CPU threads (0 = all)")->capture_default_str();
  cmd->add_option("--cpu-path", args->cpuPath,
                  "CPU backend: fast (SIMD ray packets) or reference (the scalar core march); "
                  "within 1/255 per channel of each other")
      ->capture_default_str();
  cmd->add_flag("--jitter", args->jitter, "Jitter ray starts per pixel (against wood-grain)");
  cmd->add_option("--ess", args->ess,
                  "Empty-space skipping from a min-max octree: conservative (default: the image "
                  "of none, bit for bit, with the empty space skipped), corners (the seed's "
                  "approximation: each k x k region takes the union of its 4 corner rays' "
                  "segments; may miss thin features) or none")
      ->capture_default_str();
  cmd->add_option("--k", args->k, "Region size k: work lists per k x k pixels")
      ->capture_default_str();
  cmd->add_option("--ess-on", args->essOn, "GPU backend: where stage 1 runs: cpu | gpu | auto")
      ->capture_default_str();
  cmd->add_option("--schedule", args->schedule,
                  "GPU backend, stage 1 on the CPU: pipelined | serial (baseline)")
      ->capture_default_str();
  cmd->add_option("--unit-tiles", args->unitTiles,
                  "GPU pipeline: tiles per streamed unit (0 = automatic)")
      ->capture_default_str();
  cmd->add_option("--workers", args->workers, "GPU pipeline: stage-1 threads (0 = automatic)")
      ->capture_default_str();
  cmd->add_option("--timeline", args->timeline,
                  "GPU pipeline: write the per-unit timeline (.json, or .csv)");
  cmd->add_option("--bits", args->bits, "PNG bit depth 8 (sRGB) or 16 (linear)")
      ->check(CLI::IsMember({8, 16}));
  cmd->add_flag("--stats", args->stats, "Print samples and stage times");
  cmd->add_option("--gpu-memory-budget", args->gpuMemoryBudget,
                  "GPU backend: bytes for the volume on the GPU (e.g. 8G, 512M) or auto (a "
                  "fraction of the free memory); a volume that does not fit is rendered from "
                  "bricks, and the output says so")
      ->capture_default_str();
  cmd->add_flag("--mmap", args->mmap,
                "Memory-map the raw or NRRD file read-only instead of loading it (volumes "
                "larger than host memory; bricks are read on demand)");
  cmd->callback([&action, args] { action = [args] { return runRender(*args); }; });
}

const CommandRegistration kRegisterRender(10, addRenderCommand);
}  // namespace

}  // namespace volcast::cli
