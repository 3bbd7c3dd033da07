// volcast render: one image of a volume (or of one step of a series) to PNG or EXR.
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
#include "render_flags.h"
#include "series_source.h"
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
  RenderFlags look;
  std::string output = "volcast.png";
  std::string timeline;  // the GPU pipeline
  int64_t time = 0;      // a series' step
  int bits = 8;
  bool stats = false;
  bool mmap = false;
};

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

// The step to render and the TF: --mmap maps one file; a series gives step --time with the
// series' one window (the image `animate` gives for that step).
std::shared_ptr<Volume> loadStep(const RenderArgs& a, TransferFunction& tf) {
  if (a.mmap) {
    if (a.source.files.size() > 1 || a.time != 0) {
      throw Error(ErrorKind::Usage, "--mmap: maps one 3-D file (no series, no --time)");
    }
    return mapVolumeSource(a.source);
  }
  const SourceSteps steps = SourceSteps::open(a.source);
  const std::shared_ptr<Volume> volume = steps.load(steps.checkedStep(a.time, "--time"));
  if (steps.size() > 1) tf.window = steps.window(tf);  // the series' one window
  return volume;
}

void printStats(const Volume& volume, const RenderStats& stats) {
  std::printf(
      "  volume %s %lldx%lldx%lld %s; samples %llu (%.1f M/s); stage 1 %.2f ms, stage 2 %.2f "
      "ms\n",
      volume.source.c_str(), (long long)volume.dims().x, (long long)volume.dims().y,
      (long long)volume.dims().z, std::string(toString(volume.type())).c_str(),
      (unsigned long long)stats.samples, stats.samples / (stats.stage2Ms * 1e3), stats.stage1Ms,
      stats.stage2Ms);
  const StreamingStats& p = stats.streaming;
  if (!p.schedule.empty() && p.schedule != "single-shot") {
    std::printf(
        "  pipeline: stage 1 on %s (%s%s), %d units of %d tiles (%d launched), %d workers, "
        "k=%d\n  stage 1 %.2f ms wall (%.2f ms summed), stage 2 %.2f ms, copies %.3f ms, "
        "image %.3f ms\n  GPU waiting for work lists %.3f ms, overlap %.0f%%, skipped %.1f%%\n",
        p.essOn.c_str(), p.schedule.c_str(), p.reused ? ", lists reused" : "", p.units, p.unitTiles,
        p.unitsLaunched, p.workers, p.regionSize, p.stage1WallMs, p.stage1CpuMs, p.stage2Ms,
        p.copyMs, p.downloadMs, p.gpuWaitMs, 100.0 * p.overlapFraction,
        100.0 * stats.skippedFraction);
  }
}

int runRender(const RenderArgs& a) {
  RenderOptions o = renderOptionsFrom(a.look);
  checkOutputs(a);
  const OrbitView view = orbitFrom(a.look);
  TransferFunction tf = transferFunctionFrom(a.look, a.source.file.empty());
  if (launchedUnderMpi()) {  // mpirun -np N volcast render: this rank's part (docs/distributed.md)
    if (!a.timeline.empty() || a.look.gpuMemoryBudget != "auto" || a.mmap ||
        a.source.files.size() > 1 || a.time != 0) {
      throw Error(ErrorKind::Usage,
                  "--timeline, --gpu-memory-budget, --mmap, series: not available under mpirun");
    }
    const RenderFlags& f = a.look;
    return renderDistributed({a.source,
                              a.output,
                              a.bits,
                              a.stats,
                              tf,
                              o,
                              f.iso,
                              {view.azimuth, view.elevation, view.distance},
                              f.ortho,
                              f.fov,
                              backendFrom(f)});
  }
  std::unique_ptr<Renderer> renderer = rendererFrom(a.look);

  std::shared_ptr<Volume> volume = loadStep(a, tf);
  checkOutputs(a);
  setIsoValue(o, a.look, tf, *volume);
  const Camera camera = cameraFor(*volume, a.look, view);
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
  if (a.stats) printStats(*volume, stats);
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
  CLI::App* cmd = app.add_subcommand("render", "Render a volume (or one step of a series) to PNG");
  // A flag given twice takes the last value (scripts pass defaults that users may override).
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  addSeriesSourceOptions(*cmd, args->source);
  cmd->add_option("-o,--output", args->output, "Output image: .png, or .exr (OpenEXR)")
      ->capture_default_str();
  cmd->add_option("--time", args->time, "A series: the step to render (0 = the first)")
      ->capture_default_str();
  addRenderFlags(*cmd, args->look);
  cmd->add_option("--timeline", args->timeline,
                  "GPU pipeline: write the per-unit timeline (.json, or .csv)");
  cmd->add_option("--bits", args->bits, "PNG bit depth 8 (sRGB) or 16 (linear)")
      ->check(CLI::IsMember({8, 16}));
  cmd->add_flag("--stats", args->stats, "Print samples and stage times");
  cmd->add_flag("--mmap", args->mmap,
                "Memory-map the raw, NRRD or .nii file read-only instead of loading it (volumes "
                "larger than host memory; bricks are read on demand)");
  addQuietFlag(*cmd, args->source.quiet);
  cmd->callback([&action, args] { action = [args] { return runRender(*args); }; });
}

const CommandRegistration kRegisterRender(10, addRenderCommand);
}  // namespace

}  // namespace volcast::cli
