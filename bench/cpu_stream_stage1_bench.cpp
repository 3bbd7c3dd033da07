// bench_cpu_stream_stage1: the CPU side of the pipeline's balance, on any machine (no GPU): the
// streaming scheduler (src/stream/pipeline_scheduler.h) with 1..T workers filling units of the
// automatic size (planned for an H100's 132 SMs) into a ring, consumed by a GPU that takes no
// time. Work-list regions/s and traversals/s per worker count, per dataset and mode: what the
// GPU's stage 2 must not outrun (compare with `volcast bench`'s balance table on the GPU host).
//
//   bench_cpu_stream_stage1 [--data DIR] [--size N] [--threads 1,2,4] [--frames N] [--json FILE]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "model/frame_setup.h"
#include "stream/pipeline_plan.h"
#include "stream/pipeline_scheduler.h"
#include "volcast/io.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the calling thread: on a loaded machine the wall rate says little, the CPU-time
// rate (regions per CPU-second of one worker) says what a free core would do.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = 0;
  in >> l;
  return l;
}

struct Set {
  std::string name;
  Volume volume;
  std::string tf;
};

std::vector<int> parseInts(const std::string& s) {
  std::vector<int> v;
  size_t p = 0;
  while (p < s.size()) {
    v.push_back(std::atoi(s.c_str() + p));
    p = s.find(',', p);
    if (p == std::string::npos) break;
    ++p;
  }
  return v;
}

std::string cpuName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "CPU";
}

int run(int argc, char** argv) {
  std::string data = "../shared/data", json = "bench_cpu_stream_stage1.json";
  int size = 1024, frames = 3;
  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<int> threads{1, hw};
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const std::string v = i + 1 < argc ? argv[i + 1] : "";
    if (k == "--data") {
      data = v;
    } else if (k == "--size") {
      size = std::max(16, std::atoi(v.c_str()));
    } else if (k == "--threads") {
      threads = parseInts(v);
    } else if (k == "--frames") {
      frames = std::max(1, std::atoi(v.c_str()));
    } else if (k == "--json") {
      json = v;
    } else {
      std::fprintf(stderr,
                   "usage: bench_cpu_stream_stage1 [--data DIR] [--size N] [--threads 1,2,4] "
                   "[--frames N] [--json FILE]\n");
      return 1;
    }
    ++i;
  }
  std::vector<Set> sets;
  sets.push_back({"phantom256", testing::sheppLogan(256), "phantom"});
  sets.push_back({"blobs256", testing::sparseBlobs(256, 24, 7), "cool-warm"});
  const std::pair<const char*, const char*> real[] = {
      {"bonsai", "VolumeRenderingData/OpenSciVis/bonsai.nii.gz"},
      {"AVM", "VolumeRenderingData/Prism/AVM.nii.gz"},
      {"engine", "VolumeRenderingData/OpenSciVis/engine.nii.gz"}};
  for (const auto& [name, rel] : real) {
    const std::string path = data + "/" + rel;
    if (!std::filesystem::exists(path)) continue;
    try {
      LoadOptions lo;
      lo.progress = false;
      sets.push_back(
          {name, loadVolume(path, lo), name == std::string("bonsai") ? "ct-soft-bone" : "ct-bone"});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "skipping %s: %s\n", name, e.what());
    }
  }
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::printf("cpu: %s (%d hardware threads)\ndate: %s\nimage %dx%d, units planned for 132 SMs\n",
              cpuName().c_str(), hw, date, size, size);
  std::printf("%-11s %-13s %7s %6s %9s %12s %14s %16s %10s %5s\n", "dataset", "mode", "workers",
              "units", "ms/frame", "regions/s", "traversals/s", "regions/CPU-s", "segs/reg",
              "load");
  nlohmann::json out;
  out["cpu"] = cpuName();
  out["hardwareThreads"] = hw;
  out["date"] = date;
  out["image"] = size;
  out["rows"] = nlohmann::json::array();
  for (const Set& s : sets) {
    const accel::MinMaxOctree tree = accel::MinMaxOctree::build(s.volume);
    RenderOptions o;
    o.width = o.height = size;
    const TransferFunction tf = TransferFunction::fromSpec(s.tf);
    const core::FrameParams f = makeFrameParams(s.volume, Camera::orbit(s.volume, 30, 20), tf, o);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
    const auto ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march,
                                                        tree.finiteMagnitude());
    for (EssMode mode : {EssMode::Conservative, EssMode::Corners}) {
      for (int t : threads) {
        if (t < 1) continue;
        stream::PlanInput in;
        in.tileCount = f.tiles.tileCount();
        in.smCount = 132;
        in.hardwareThreads = t;
        in.requestedWorkers = t;
        const stream::PipelinePlan plan = stream::planPipeline(in);
        std::vector<std::unique_ptr<accel::WorklistBuilder>> builders;
        std::vector<accel::Worklist> lists(static_cast<size_t>(plan.workers));
        std::vector<uint64_t> rays(static_cast<size_t>(plan.workers)),
            segs(static_cast<size_t>(plan.workers));
        std::vector<double> cpuMs(static_cast<size_t>(plan.workers));
        for (int w = 0; w < plan.workers; ++w)
          builders.push_back(std::make_unique<accel::WorklistBuilder>(tree));
        accel::WorklistBuildOptions wo;
        wo.mode = mode;
        wo.threads = 1;
        stream::UnitScheduler sched(plan.workers);
        std::vector<double> ms, cpu;
        for (int frame = 0; frame < frames + 1; ++frame) {
          std::fill(rays.begin(), rays.end(), 0);
          std::fill(segs.begin(), segs.end(), 0);
          std::fill(cpuMs.begin(), cpuMs.end(), 0.0);
          const auto t0 = Clock::now();
          sched.run(
              plan.units, plan.ringSlots,
              [&](int w, int u, int) {
                const stream::UnitRange r = stream::unitRange(u, in.tileCount, plan.unitTiles);
                const double c0 = threadCpuMs();
                const accel::WorklistBuildStats st = builders[size_t(w)]->build(
                    f, ranges, r.tileBegin, r.tileEnd, wo, lists[size_t(w)]);
                cpuMs[size_t(w)] += threadCpuMs() - c0;
                rays[size_t(w)] += st.rays;
                segs[size_t(w)] += st.segments;
              },
              [](int) {}, [](int, int) {});
          if (frame > 0) {
            ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            double c = 0;
            for (double x : cpuMs)
              c += x;
            cpu.push_back(c);
          }
        }
        std::sort(ms.begin(), ms.end());
        std::sort(cpu.begin(), cpu.end());
        const double med = ms[ms.size() / 2], medCpu = cpu[cpu.size() / 2];
        uint64_t allRays = 0, allSegs = 0;
        for (int w = 0; w < plan.workers; ++w) {
          allRays += rays[size_t(w)];
          allSegs += segs[size_t(w)];
        }
        const double regions = double(in.tileCount) * f.tiles.regionsPerTile();
        const char* m = mode == EssMode::Conservative ? "conservative" : "corners";
        std::printf("%-11s %-13s %7d %6d %9.2f %12.3g %14.3g %16.3g %10.2f %5.1f\n", s.name.c_str(),
                    m, plan.workers, plan.units, med, regions / (med * 1e-3),
                    double(allRays) / (med * 1e-3), regions / (medCpu * 1e-3),
                    double(allSegs) / regions, loadAverage());
        std::fflush(stdout);
        out["rows"].push_back({{"dataset", s.name},
                               {"mode", m},
                               {"workers", plan.workers},
                               {"units", plan.units},
                               {"unitTiles", plan.unitTiles},
                               {"msPerFrame", med},
                               {"cpuMsPerFrame", medCpu},
                               {"regionsPerCpuS", regions / (medCpu * 1e-3)},
                               {"loadAverage", loadAverage()},
                               {"regionsPerS", regions / (med * 1e-3)},
                               {"traversalsPerS", double(allRays) / (med * 1e-3)},
                               {"segmentsPerRegion", double(allSegs) / regions}});
      }
    }
  }
  std::ofstream(json) << out.dump(1) << "\n";
  std::printf("wrote %s\n", json.c_str());
  return 0;
}

}  // namespace
}  // namespace volcast

int main(int argc, char** argv) {
  return volcast::run(argc, argv);
}
