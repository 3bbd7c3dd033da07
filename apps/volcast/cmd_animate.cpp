// volcast animate: a movie — MP4 (H.264) or a PNG sequence — of a volume or a series: turntable
// or keyframed orbit, a time range, TF keyframes, from flags or a JSON script. Each frame is the
// image `render` gives for its step and camera; the next step is read (and its octree built) on
// the prefetch thread while the current one renders.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "animation_flags.h"
#include "arg_parsing.h"
#include "commands.h"
#include "movie_output.h"
#include "render_flags.h"
#include "render_slot.h"
#include "series_source.h"
#include "volcast/animation.h"
#include "volcast/error.h"
#include "volcast/progress.h"
#include "volcast/series_prefetcher.h"
#include "volcast/video.h"
#include "volume_source.h"

namespace volcast::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct AnimateArgs {
  VolumeSourceArgs source;
  RenderFlags look;
  AnimationFlags timeline;
  std::string output;
  int crf = 16, bits = 8;
};

// For each frame, the next frame's step that differs from its own (-1: none): what to prefetch.
std::vector<int64_t> nextSteps(const AnimationPlan& plan) {
  std::vector<int64_t> next(std::size_t(plan.frames()), -1);
  for (int64_t i = plan.frames() - 2; i >= 0; --i) {
    const int64_t s = plan.step(i + 1);
    next[std::size_t(i)] = s != plan.step(i) ? s : next[std::size_t(i + 1)];
  }
  return next;
}

struct MovieTimes {
  double renderMs = 0, writeMs = 0, wallMs = 0;
  PrefetchStats prefetch;
  std::string backend;
};

MovieTimes renderMovie(const AnimateArgs& a, const SourceSteps& steps, const AnimationPlan& plan,
                       const RenderOptions& options, MovieOutput& out) {
  const TransferFunction tf0 = plan.tf(0);
  SeriesPrefetcher prefetcher(
      std::make_unique<RenderSlot>(steps, rendererFrom(a.look), options, tf0),
      std::make_unique<RenderSlot>(steps, rendererFrom(a.look), options, tf0));
  const std::vector<int64_t> next = nextSteps(plan);
  ProgressBar bar =
      ProgressBar::onStderr("animate", uint64_t(plan.frames()), !a.source.quiet, "frames");
  MovieTimes t;
  const auto start = Clock::now();
  for (int64_t i = 0; i < plan.frames(); ++i) {
    const FrameView f = plan.frame(i);
    const int64_t n = next[std::size_t(i)];
    auto& slot = static_cast<RenderSlot&>(
        prefetcher.acquire(f.step, n >= 0 ? std::optional<int64_t>(n) : std::nullopt));
    RenderOptions o = options;
    setIsoValue(o, a.look, f.tf, *slot.volume());
    const OrbitView view{f.camera.azimuth, f.camera.elevation, f.camera.distance};
    const auto r0 = Clock::now();
    RenderStats stats;
    const Image image =
        slot.renderer().render(cameraFor(*slot.volume(), a.look, view), f.tf, o, &stats);
    const auto r1 = Clock::now();
    out.write(image, i);
    t.renderMs += std::chrono::duration<double, std::milli>(r1 - r0).count();
    t.writeMs += std::chrono::duration<double, std::milli>(Clock::now() - r1).count();
    if (t.backend.empty()) t.backend = stats.backend + " (" + stats.device + ")";
    bar.update(uint64_t(i + 1));
  }
  out.finish();
  bar.finish();
  t.wallMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  t.prefetch = prefetcher.stats();
  return t;
}

void printSummary(const AnimateArgs& a, const MovieFormat& format, const AnimationPlan& plan,
                  const RenderOptions& options, const MovieOutput& out, const MovieTimes& t) {
  namespace fs = std::filesystem;
  const std::string what =
      format.mp4 ? fs::absolute(a.output).string()
                 : fs::absolute(framePath(a.output, 0)).string() + " .. " +
                       fs::path(framePath(a.output, plan.frames() - 1)).filename().string();
  const double n = double(plan.frames());
  std::printf("wrote %s\n  %lld frames %dx%d at %.6g fps, %s, backend %s\n", what.c_str(),
              (long long)plan.frames(), options.width, options.height, plan.fps(),
              out.describe().c_str(), t.backend.c_str());
  std::printf("  %.2f frames/s: render %.1f ms/frame, %s %.1f ms/frame\n", 1000.0 * n / t.wallMs,
              t.renderMs / n, format.mp4 ? "encode" : "write", t.writeMs / n);
  const PrefetchStats& p = t.prefetch;
  if (p.hits > 0) {
    std::printf(
        "  steps: %d prefetched (read and prepared while the step before rendered: %.1f ms, "
        "%.0f%% hidden), %d read in line (%.1f ms)\n",
        p.hits, p.prefetchMs, 100.0 * p.hiddenFraction(), p.misses, p.inlineMs);
  }
}

int runAnimate(const AnimateArgs& a) {
  RenderOptions options = renderOptionsFrom(a.look);
  const MovieFormat format = movieFormatFor(a.output, options.width, options.height);
  const AnimationSpec spec = animationSpecFrom(a.timeline);
  const OrbitView view = orbitFrom(a.look);
  TransferFunction tf = transferFunctionFrom(a.look, a.source.file.empty());
  checkMovieOutputs(format, 1);  // the first frame's path before anything is read

  const SourceSteps steps = SourceSteps::open(a.source);
  tf.window = steps.window(tf);  // every frame: the window `render` gives that step
  const AnimationPlan plan(spec, steps.size(), {0, view.azimuth, view.elevation, view.distance},
                           tf);
  checkMovieOutputs(format, plan.frames());  // every path, now that the inputs are known
  std::unique_ptr<MovieOutput> out =
      openMovieOutput(format, options.width, options.height, plan.fps(), a.crf, a.bits);
  if (format.mp4 && videoSupport().codec != "H.264") {
    std::fprintf(stderr, "volcast: note: this libavcodec has no H.264 encoder: %s instead\n",
                 out->describe().c_str());
  }
  const MovieTimes t = renderMovie(a, steps, plan, options, *out);
  printSummary(a, format, plan, options, *out, t);
  return 0;
}

void addAnimateCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "animate", "Write a movie (MP4 or PNG sequence): turntable, orbit, time series, TF keys");
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  addSeriesSourceOptions(*cmd, args->source);
  cmd->add_option("-o,--output", args->output,
                  "movie.mp4 (H.264), or a PNG sequence: frames_%04d.png")
      ->required();
  addAnimationFlags(*cmd, args->timeline);
  addRenderFlags(*cmd, args->look);
  addRangedOption(*cmd, "--crf", args->crf,
                  "MP4: H.264 quality, 0 (lossless) to 51 (16: frames within 40 dB of render's)", 0,
                  51);
  cmd->add_option("--bits", args->bits, "PNG sequence: bit depth 8 (sRGB) or 16 (linear)")
      ->check(CLI::IsMember({8, 16}));
  addQuietFlag(*cmd, args->source.quiet);
  cmd->callback([&action, args] { action = [args] { return runAnimate(*args); }; });
}

const CommandRegistration kRegisterAnimate(15, addAnimateCommand);

}  // namespace

}  // namespace volcast::cli
