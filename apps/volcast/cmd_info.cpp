// volcast info: what a volume file holds — geometry, voxel type, value statistics, histogram,
// memory and how empty it is (the fraction of voxels at or below a threshold); for a series,
// the step count and every step's value range.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "arg_parsing.h"
#include "commands.h"
#include "series_source.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/progress.h"
#include "volcast/video.h"
#include "volume_source.h"

namespace volcast::cli {

namespace {

struct InfoArgs {
  VolumeSourceArgs source;
  int64_t time = 0;  // a series: the step summarised in full
  double threshold = std::nan("");
  int bins = 16;
  bool json = false, formats = false;
};

std::string bytesText(uint64_t b) {
  char buf[64];
  if (b >= (uint64_t(1) << 30)) {
    std::snprintf(buf, sizeof buf, "%.2f GiB", double(b) / double(uint64_t(1) << 30));
  } else if (b >= (uint64_t(1) << 20)) {
    std::snprintf(buf, sizeof buf, "%.2f MiB", double(b) / double(uint64_t(1) << 20));
  } else {
    std::snprintf(buf, sizeof buf, "%.1f KiB", double(b) / 1024.0);
  }
  return buf;
}

int printFormats() {
  std::printf("volume formats (--format NAME):\n");
  for (const FormatSupport& f : volumeFormats()) {
    std::printf("  %-10s %-58s %s\n", f.name.c_str(), f.extensions.c_str(),
                f.available ? (f.library.empty() ? "built in" : ("via " + f.library).c_str())
                            : ("OFF (built without " + f.library + ")").c_str());
  }
  std::printf("image outputs: .png (8-bit sRGB, 16-bit linear), .exr %s\n",
              exrAvailable() ? "(float/half, OpenEXR)" : "(OFF: built without OpenEXR)");
  const VideoSupport video = videoSupport();
  std::printf(
      "movies (animate): PNG sequences, .mp4 %s\n",
      video.available
          ? ("(" + video.codec + " via " + video.encoder + ", " + video.library + ")").c_str()
          : "(OFF: built without FFmpeg)");
  return 0;
}

// A series' steps and each one's value range (every step is read, one at a time).
struct StepRanges {
  std::vector<ValueRange> ranges;
  std::vector<std::string> names;
};

StepRanges readStepRanges(const SourceSteps& steps, const Volume& only, bool quiet) {
  StepRanges out;
  if (steps.size() < 2) {  // one volume: its own range (already read)
    out.ranges.push_back(only.valueRange());
    out.names.push_back(only.source);
    return out;
  }
  ProgressBar bar = ProgressBar::onStderr("reading steps", uint64_t(steps.size()), !quiet, "steps");
  for (int64_t t = 0; t < steps.size(); ++t) {
    out.ranges.push_back(steps.load(t, false)->valueRange());
    out.names.push_back(steps.name(t));
    bar.update(uint64_t(t + 1));
  }
  return out;
}

void printStepsText(const SourceSteps& steps, const StepRanges& r) {
  if (steps.size() < 2) return;
  const bool fourD = steps.kind().rfind("4-D", 0) == 0;
  std::printf("steps        %lld  (%s)\n", (long long)steps.size(), steps.kind().c_str());
  std::printf("  %6s  %14s  %14s%s\n", "step", "min", "max", fourD ? "" : "  file");
  for (std::size_t t = 0; t < r.ranges.size(); ++t) {
    std::printf("  %6zu  %14.6g  %14.6g%s%s\n", t, r.ranges[t].min, r.ranges[t].max,
                fourD ? "" : "  ", fourD ? "" : r.names[t].c_str());
  }
}

void printStepsJson(const SourceSteps& steps, const StepRanges& r) {
  std::printf(" \"steps\": %lld, \"series\": \"%s\", \"step_ranges\": [", (long long)steps.size(),
              steps.kind().c_str());
  for (std::size_t t = 0; t < r.ranges.size(); ++t)
    std::printf("%s[%.17g, %.17g]", t ? ", " : "", r.ranges[t].min, r.ranges[t].max);
  std::printf("],\n");
}

int runInfo(const InfoArgs& a) {
  if (a.formats) return printFormats();
  const auto t0 = std::chrono::steady_clock::now();
  const SourceSteps steps = SourceSteps::open(a.source);
  uint64_t replaced = 0;  // NaN/Inf voxels, replaced at load (the summary sees none)
  std::shared_ptr<Volume> v = steps.load(steps.checkedStep(a.time, "--time"), true, &replaced);
  const double loadMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const StepRanges ranges = readStepRanges(steps, *v, a.source.quiet);
  VolumeSummary s = summarizeVolume(
      *v, a.bins, std::isnan(a.threshold) ? std::nullopt : std::optional<double>(a.threshold));
  s.nonFinite += replaced;
  const Dims d = v->dims();
  LoadOptions detectOptions;
  if (!a.source.format.empty()) detectOptions.format = a.source.format;
  const std::string format = a.source.file.empty()
                                 ? "demo phantom"
                                 : detectVolumeFormat(steps.file(a.time), detectOptions);
  const std::string orient = orientationCode(v->direction);
  if (a.json) {
    std::printf(
        "{\"file\": \"%s\", \"format\": \"%s\", \"dims\": [%lld, %lld, %lld], "
        "\"type\": \"%s\",\n",
        v->source.c_str(), format.c_str(), (long long)d.x, (long long)d.y, (long long)d.z,
        std::string(toString(v->type())).c_str());
    std::printf(" \"spacing\": [%.9g, %.9g, %.9g], \"origin\": [%.9g, %.9g, %.9g],\n",
                v->spacing[0], v->spacing[1], v->spacing[2], v->origin[0], v->origin[1],
                v->origin[2]);
    std::printf(" \"direction\": [");
    for (int i = 0; i < 9; ++i)
      std::printf("%s%.9g", i ? ", " : "", v->direction[i]);
    std::printf("], \"orientation\": \"%s\",\n", orient.c_str());
    std::printf(" \"min\": %.17g, \"max\": %.17g, \"mean\": %.9g, \"stddev\": %.9g,\n", s.range.min,
                s.range.max, s.mean, s.stddev);
    std::printf(
        " \"percentiles\": {\"1\": %.9g, \"25\": %.9g, \"50\": %.9g, \"75\": %.9g, "
        "\"99\": %.9g},\n",
        s.percentiles[0], s.percentiles[1], s.percentiles[2], s.percentiles[3], s.percentiles[4]);
    std::printf(" \"histogram\": [");
    for (std::size_t i = 0; i < s.histogram.size(); ++i)
      std::printf("%s%llu", i ? ", " : "", (unsigned long long)s.histogram[i]);
    std::printf("],\n");
    printStepsJson(steps, ranges);
    std::printf(
        " \"bytes\": %llu, \"threshold\": %.9g, \"fraction_below\": %.9g, "
        "\"non_finite\": %llu, \"load_ms\": %.1f}\n",
        (unsigned long long)v->byteSize(), s.threshold, s.fractionBelow,
        (unsigned long long)s.nonFinite, loadMs);
    return 0;
  }
  std::printf("file         %s\n", v->source.c_str());
  std::printf("format       %s\n", format.c_str());
  std::printf("dims         %lld x %lld x %lld  (%llu voxels)\n", (long long)d.x, (long long)d.y,
              (long long)d.z, (unsigned long long)v->voxelCount());
  std::printf("type         %s\n", std::string(toString(v->type())).c_str());
  std::printf("spacing      %.6g, %.6g, %.6g\n", v->spacing[0], v->spacing[1], v->spacing[2]);
  std::printf("origin       %.6g, %.6g, %.6g  (world frame LPS)\n", v->origin[0], v->origin[1],
              v->origin[2]);
  std::printf("orientation  %s  (axes point towards these; lower case = oblique)\n",
              orient.c_str());
  for (int r = 0; r < 3; ++r) {
    std::printf("  direction  [% .6f % .6f % .6f]\n", v->direction[r * 3], v->direction[r * 3 + 1],
                v->direction[r * 3 + 2]);
  }
  std::printf("values       %.6g .. %.6g  (mean %.6g, std %.6g)\n", s.range.min, s.range.max,
              s.mean, s.stddev);
  std::printf("percentiles  1%%: %.6g  25%%: %.6g  50%%: %.6g  75%%: %.6g  99%%: %.6g\n",
              s.percentiles[0], s.percentiles[1], s.percentiles[2], s.percentiles[3],
              s.percentiles[4]);
  if (s.nonFinite > 0) {
    std::printf("non-finite   %llu voxels\n", (unsigned long long)s.nonFinite);
  }
  std::printf("histogram    %d bins over the value range\n", int(s.histogram.size()));
  uint64_t peak = 1;
  for (uint64_t c : s.histogram)
    peak = std::max(peak, c);
  const double binWidth = (s.range.max - s.range.min) / double(s.histogram.size());
  for (std::size_t i = 0; i < s.histogram.size(); ++i) {
    const int bar = int(std::lround(40.0 * double(s.histogram[i]) / double(peak)));
    std::printf("  %12.6g  %-40s %5.1f%%\n", s.range.min + binWidth * double(i),
                std::string(std::size_t(bar), '#').c_str(),
                100.0 * double(s.histogram[i]) / double(v->voxelCount()));
  }
  std::printf("memory       %s of voxels\n", bytesText(v->byteSize()).c_str());
  std::printf("empty        %.1f%% of voxels <= %.6g%s\n", 100.0 * s.fractionBelow, s.threshold,
              std::isnan(a.threshold) ? " (min + 1% of the range)" : "");
  std::printf("load time    %.1f ms\n", loadMs);
  printStepsText(steps, ranges);
  return 0;
}

void addInfoCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a volume: dims, type, spacing, orientation, values, emptiness");
  addSeriesSourceOptions(*cmd, args->source);
  cmd->add_option("--time", args->time,
                  "A series: the step summarised in full (every step's range is listed)")
      ->capture_default_str();
  cmd->add_option("--threshold", args->threshold,
                  "Emptiness threshold in stored units (default: min + 1% of the range)");
  addRangedOption(*cmd, "--bins", args->bins, "Histogram bins", 1, 256);
  cmd->add_flag("--json", args->json, "Print JSON instead of text");
  cmd->add_flag("--formats", args->formats, "List the supported formats and exit");
  addQuietFlag(*cmd, args->source.quiet);
  cmd->callback([&action, args] { action = [args] { return runInfo(*args); }; });
}

const CommandRegistration kRegisterInfo(20, addInfoCommand);

}  // namespace

}  // namespace volcast::cli
