// CPU renderer benchmark: the demo volume (256^3 Shepp-Logan, phantom TF, the demo's camera) at
// 512 x 512, DVR shaded and unshaded, at each thread count. Per configuration: one warm-up
// frame, then the median (and min/max) ms/frame over --reps frames; samples/s counts volume
// reconstructions (gradient taps excluded) over the rendering stage; rays/s over the frame.
// The CPU time of the process per frame is kept too: on a shared machine wall time also counts
// the waits for a core, CPU time much less so (samples per CPU-second is the steadier figure).
// Prints a table and writes JSON.
//   bench_cpu_render_bench [--size 512] [--volume 256] [--reps 7] [--threads 1,2] [--step 0.5]
//                          [--json cpu_render_bench.json]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_stats.h"
#include "volcast/renderer.h"
#include "volcast_testing/procedural.h"

namespace {

using volcast::bench::loadAverage;
using volcast::bench::median;
using volcast::bench::processCpuMs;

struct Args {
  int size = 512, volume = 256, reps = 7;
  float step = 0.5f;
  std::vector<int> threads{1, 2};
  std::string json = "cpu_render_bench.json";
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "bench_cpu_render_bench: %s\nusage: bench_cpu_render_bench [--size N] "
               "[--volume N] [--reps N>=5] [--threads 1,2,...] [--step S] [--json PATH]\n",
               why.c_str());
  std::exit(1);
}

int toInt(const std::string& flag, const std::string& s, int lo, int hi) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end || v < lo || v > hi) {
    usage(flag + ": expected a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) +
          ", found '" + s + "'");
  }
  return int(v);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (i + 1 >= argc) usage(f + ": missing value");
    const std::string v = argv[++i];
    if (f == "--size") {
      a.size = toInt(f, v, 1, 16384);
    } else if (f == "--volume") {
      a.volume = toInt(f, v, 8, 1024);
    } else if (f == "--reps") {
      a.reps = toInt(f, v, 5, 1000);
    } else if (f == "--step") {
      a.step = std::strtof(v.c_str(), nullptr);
      if (!(a.step >= 0.01f && a.step <= 64.0f)) usage("--step: expected 0.01..64");
    } else if (f == "--threads") {
      a.threads.clear();
      std::stringstream ss(v);
      for (std::string t; std::getline(ss, t, ',');)
        a.threads.push_back(toInt(f, t, 1, 1024));
    } else if (f == "--json") {
      a.json = v;
    } else {
      usage("unknown option " + f);
    }
  }
  return a;
}

std::string isoDate() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace volcast;
  const Args args = parse(argc, argv);
  auto volume = std::make_shared<Volume>(testing::sheppLogan(args.volume));
  auto renderer = Renderer::create(Backend::Cpu);
  renderer->setVolume(volume);
  const Camera camera = Camera::orbit(*volume, 30, 20, 0.8f);  // what scripts/demo.sh shows
  const TransferFunction tf = TransferFunction::preset("phantom");

  nlohmann::json runs = nlohmann::json::array();
  std::printf("volume: shepp-logan %d^3 u8, TF phantom, camera 30,20,0.8, step %.2f voxels\n",
              args.volume, args.step);
  std::printf("device: %s; load average at start: %s\n\n", renderer->deviceName().c_str(),
              loadAverage().c_str());
  std::printf("%-14s %7s %10s %10s %10s %12s %11s %10s %14s\n", "mode", "threads", "ms/frame",
              "min ms", "max ms", "Msamples/s", "Mrays/s", "CPU ms", "Msamples/CPUs");
  for (const bool shaded : {true, false}) {
    for (const int threads : args.threads) {
      RenderOptions o;
      o.width = o.height = args.size;
      o.stepVoxels = args.step;
      o.shading = shaded;
      o.jitter = true;  // as the demo renders it
      o.threads = threads;
      RenderStats warm;
      renderer->render(camera, tf, o, &warm);
      std::vector<double> total, stage1, stage2, cpuMs;
      RenderStats s;
      for (int r = 0; r < args.reps; ++r) {
        const double cpu0 = processCpuMs();
        renderer->render(camera, tf, o, &s);
        cpuMs.push_back(processCpuMs() - cpu0);
        total.push_back(s.totalMs);
        stage1.push_back(s.stage1Ms);
        stage2.push_back(s.stage2Ms);
      }
      const double ms = median(total), ms2 = median(stage2);
      const double samplesPerS = double(s.samples) / (ms2 * 1e-3);
      const double raysPerS = double(s.rays) / (ms * 1e-3);
      const double cpu = median(cpuMs), samplesPerCpuS = double(s.samples) / (cpu * 1e-3);
      const char* mode = shaded ? "dvr-shaded" : "dvr-unshaded";
      std::printf("%-14s %7d %10.1f %10.1f %10.1f %12.2f %11.3f %10.1f %14.2f\n", mode, s.threads,
                  ms, *std::min_element(total.begin(), total.end()),
                  *std::max_element(total.begin(), total.end()), samplesPerS * 1e-6,
                  raysPerS * 1e-6, cpu, samplesPerCpuS * 1e-6);
      runs.push_back({{"mode", mode},
                      {"threads", s.threads},
                      {"ms_per_frame_median", ms},
                      {"ms_per_frame_all", total},
                      {"stage1_ms_median", median(stage1)},
                      {"stage2_ms_median", ms2},
                      {"samples_per_frame", s.samples},
                      {"samples_per_s", samplesPerS},
                      {"rays_per_frame", s.rays},
                      {"rays_per_s", raysPerS},
                      {"cpu_ms_per_frame_median", cpu},
                      {"samples_per_cpu_s", samplesPerCpuS},
                      {"skipped_fraction", s.skippedFraction}});
    }
  }
  const nlohmann::json doc = {{"benchmark", "cpu_render_bench"},
                              {"date", isoDate()},
                              {"backend", "cpu"},
                              {"cpu", renderer->deviceName()},
                              {"hardware_threads", std::thread::hardware_concurrency()},
                              {"load_average_at_end", loadAverage()},
                              {"volume",
                               {{"name", "shepp-logan"},
                                {"dims", {args.volume, args.volume, args.volume}},
                                {"type", "u8"}}},
                              {"transfer_function", "phantom"},
                              {"camera", "orbit 30,20,0.8"},
                              {"image", {args.size, args.size}},
                              {"step_voxels", args.step},
                              {"jitter", true},
                              {"ess", "none"},  // the no-skip baseline (RenderOptions' default)
                              {"warmup_frames", 1},
                              {"reps", args.reps},
                              {"runs", runs}};
  std::ofstream out(args.json);
  out << doc.dump(2) << "\n";
  if (!out) {
    std::fprintf(stderr, "bench_cpu_render_bench: cannot write %s\n", args.json.c_str());
    return 3;
  }
  std::printf("\nwrote %s\n", args.json.c_str());
  return 0;
}
