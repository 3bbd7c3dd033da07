// Empty-space skipping on the CPU (issue 4): octree build time and memory, opacity-range-table
// rebuild time, work-list generation rate, segments per region, skipped samples, CPU render time
// with and without skipping, and the image error of the corners approximation.
//
//   bench_cpu_ess [--quick] [--data DIR] [--json FILE] [--diff-dir DIR] [--size N] [--runs N]
//
// Prints tables and writes JSON (default bench_cpu_ess.json). --data defaults to ../shared/data
// (datasets that are missing or unreadable are reported and skipped).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "model/frame_setup.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Args {
  bool quick = false;
  std::string data = "../shared/data";
  std::string json = "bench_cpu_ess.json";
  std::string diffDir = "bench_cpu_ess_diffs";
  int size = 512;
  int runs = 5;
};

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(ErrorKind::Usage, s + ": expected a value");
      return argv[++i];
    };
    if (s == "--quick") {
      a.quick = true;
    } else if (s == "--data") {
      a.data = next();
    } else if (s == "--json") {
      a.json = next();
    } else if (s == "--diff-dir") {
      a.diffDir = next();
    } else if (s == "--size") {
      a.size = std::stoi(next());
    } else if (s == "--runs") {
      a.runs = std::stoi(next());
    } else {
      throw Error(ErrorKind::Usage, "unknown argument '" + s + "'");
    }
  }
  return a;
}

// A cheap-to-make u8 volume of the given side (sparse balls on a lattice), for build timings.
Volume patternVolume(int n) {
  Volume v = Volume::allocate({n, n, n}, VoxelType::U8, "pattern");
  uint8_t* d = v.mutableAs<uint8_t>();
  const int cell = std::max(8, n / 8);
  auto slab = [&](int z0, int z1) {
    for (int z = z0; z < z1; ++z) {
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const int dx = x % cell - cell / 2, dy = y % cell - cell / 2, dz = z % cell - cell / 2;
          const int r2 = dx * dx + dy * dy + dz * dz, R = cell / 4;
          d[(size_t(z) * n + y) * size_t(n) + x] = uint8_t(r2 < R * R ? 200 - r2 % 50 : 0);
        }
      }
    }
  };
  std::thread half(slab, 0, n / 2);
  slab(n / 2, n);
  half.join();
  return v;
}

std::ostringstream gJson;
bool gFirstSection = true;
void jsonSection(const std::string& name, const std::string& body) {
  gJson << (gFirstSection ? "" : ",\n") << "  \"" << name << "\": " << body;
  gFirstSection = false;
}

// 1. Octree build time and memory.
void benchOctreeBuild(const Args& a) {
  std::printf("\n== Min-max octree build (B = 8, u8 volumes)\n");
  std::printf("%8s %8s %12s %12s %12s %10s\n", "side", "threads", "build ms", "MB", "nodes",
              "GB/s");
  std::ostringstream js;
  js << "[";
  bool first = true;
  std::vector<int> sides = a.quick ? std::vector<int>{256} : std::vector<int>{256, 512, 1024};
  for (int n : sides) {
    const Volume v = patternVolume(n);
    for (int threads : {1, 2}) {
      std::vector<double> ms;
      accel::MinMaxOctree t;
      const int runs = n >= 1024 ? 2 : 3;
      for (int r = 0; r < runs; ++r) {
        t = accel::MinMaxOctree::build(v, 8, threads);
        ms.push_back(t.buildMs());
      }
      const double m = median(ms);
      const double mb = double(t.memoryBytes()) / (1024.0 * 1024.0);
      const double gbs = double(v.byteSize()) / (m * 1e6);
      std::printf("%8d %8d %12.1f %12.2f %12zu %10.2f\n", n, threads, m, mb, t.nodeCount(), gbs);
      js << (first ? "" : ",") << "\n    {\"side\": " << n << ", \"threads\": " << threads
         << ", \"build_ms\": " << m << ", \"memory_bytes\": " << t.memoryBytes()
         << ", \"nodes\": " << t.nodeCount() << ", \"volume_bytes\": " << v.byteSize() << "}";
      first = false;
    }
  }
  js << "\n  ]";
  jsonSection("octree_build", js.str());
}

// 2. Opacity range table rebuild (a TF edit).
void benchRangeTable() {
  std::printf("\n== Opacity range table rebuild (a TF edit; the octree is untouched)\n");
  std::printf("%10s %14s %14s\n", "entries", "median us", "max us");
  std::ostringstream js;
  js << "[";
  bool first = true;
  const Volume v = testing::sparseBlobs(16, 2, 1);
  for (int entries : {1024, 4096}) {
    RenderOptions o;
    o.tableSize = entries;
    const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
    const auto table = bakeTransferTable(tf, o);
    const core::FrameParams f = makeFrameParams(v, Camera::orbit(v, 0, 0), tf, o);
    std::vector<double> us;
    int sink = 0;
    for (int i = 0; i < 2000; ++i) {
      const auto t0 = Clock::now();
      const auto r = accel::OpacityRangeTable::build(table.data(), entries, f.march);
      us.push_back(msSince(t0) * 1e3);
      sink += r.firstVisible();
    }
    const double med = median(us), mx = *std::max_element(us.begin(), us.end());
    std::printf("%10d %14.2f %14.2f%s\n", entries, med, mx, sink == -1 ? " " : "");
    js << (first ? "" : ",") << "\n    {\"entries\": " << entries << ", \"median_us\": " << med
       << ", \"max_us\": " << mx << "}";
    first = false;
  }
  js << "\n  ]";
  jsonSection("range_table_rebuild", js.str());
}

struct Dataset {
  std::string name, kind;  // kind: sparse | dense
  std::shared_ptr<Volume> volume;
  TransferFunction tf;
  float azimuth = 30, elevation = 20;
};

std::vector<Dataset> loadDatasets(const Args& a) {
  std::vector<Dataset> out;
  auto add = [&](const std::string& name, const std::string& kind, std::function<Volume()> make,
                 const std::string& tf) {
    try {
      Dataset d{name, kind, std::make_shared<Volume>(make()), TransferFunction::preset(tf)};
      out.push_back(std::move(d));
    } catch (const std::exception& e) {
      std::printf("  (skipping %s: %s)\n", name.c_str(), e.what());
    }
  };
  const std::string dir = a.data + "/";
  add(
      "sparse-blobs-256", "sparse", [] { return testing::sparseBlobs(256, 10, 7); }, "ct-bone");
  add(
      "shepp-logan-256", "dense", [] { return testing::sheppLogan(256); }, "ct-soft-bone");
  add(
      "nucleon-41", "dense",
      [&] {
        RawParams p;
        p.dims = {41, 41, 41};
        LoadOptions lo;
        lo.raw = p;
        lo.progress = false;
        return loadVolume(dir + "kan_inr/nucleon_41x41x41_uint8.raw", lo);
      },
      "ct-soft-bone");
  if (!a.quick) {
    LoadOptions lo;
    lo.progress = false;
    add(
        "AVM", "sparse",
        [&] { return loadVolume(dir + "VolumeRenderingData/Prism/AVM.nii.gz", lo); }, "ct-bone");
    add(
        "bonsai", "dense",
        [&] { return loadVolume(dir + "VolumeRenderingData/OpenSciVis/bonsai.nii.gz", lo); },
        "ct-soft-bone");
  }
  return out;
}

struct Frame {
  Image image;
  RenderStats stats;
};

// 3-6. Per dataset: generation rate, segments, skipped samples, render times, corner errors.
void benchDatasets(const Args& a) {
  std::printf("\n== Datasets (%dx%d, step 0.5, DVR, k = 4, tile 32x4)\n", a.size, a.size);
  const std::vector<Dataset> sets = loadDatasets(a);
  std::filesystem::create_directories(a.diffDir);
  std::ostringstream js;
  js << "[";
  bool first = true;
  std::printf("%-18s %-13s %9s %9s %9s %11s %11s %9s %9s %8s %8s %9s %9s\n", "dataset", "ess",
              "stage1", "stage2", "total", "rays/s/thr1", "rays/s/thr2", "seg/reg", "max seg",
              "skip", "skipEst", "PSNR", "maxdiff");
  for (const Dataset& d : sets) {
    const Camera cam = Camera::orbit(*d.volume, d.azimuth, d.elevation);
    RenderOptions o;
    o.width = o.height = a.size;
    auto renderer = Renderer::create(Backend::Cpu);
    renderer->setVolume(d.volume);
    // The octree and table the renderer uses, rebuilt here to time stage 1 on its own.
    const accel::MinMaxOctree tree = accel::MinMaxOctree::build(*d.volume);
    Frame none;
    for (EssMode ess : {EssMode::None, EssMode::Corners, EssMode::Conservative}) {
      o.ess = ess;
      std::vector<double> s1, s2, tot;
      Frame fr;
      for (int r = 0; r < a.runs + 1; ++r) {
        fr.image = renderer->render(cam, d.tf, o, &fr.stats);
        if (r == 0) continue;  // warm-up
        s1.push_back(fr.stats.stage1Ms);
        s2.push_back(fr.stats.stage2Ms);
        tot.push_back(fr.stats.totalMs);
      }
      if (ess == EssMode::None) none = fr;
      double rate[2] = {0, 0}, segPerRegion = 0;
      int maxSeg = 0;
      double skipEst = 0;
      if (ess != EssMode::None) {
        const core::FrameParams f = makeFrameParams(*d.volume, cam, d.tf, o);
        const auto table = bakeTransferTable(d.tf, o);
        const auto ranges =
            accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march);
        accel::WorklistBuilder builder(tree);
        accel::Worklist wl;
        for (int threads : {1, 2}) {
          accel::WorklistBuildOptions wo;
          wo.mode = ess;
          wo.threads = threads;
          std::vector<double> rps;
          accel::WorklistBuildStats st;
          for (int r = 0; r < a.runs + 1; ++r) {
            st = builder.build(f, ranges, 0, f.tiles.tileCount(), wo, wl);
            if (r > 0) rps.push_back(double(st.rays) / (st.ms * 1e-3) / threads);
          }
          rate[threads - 1] = median(rps);
          segPerRegion = double(st.segments) / double(std::max<uint64_t>(st.regions, 1));
          maxSeg = st.maxSegmentsInRegion;
          skipEst = st.skippedEstimate();
        }
      }
      const double skip =
          ess == EssMode::None ? 0.0 : 1.0 - double(fr.stats.samples) / double(none.stats.samples);
      const testing::ImageDiff diff = testing::compareImages(fr.image, none.image);
      std::string diffPng;
      if (ess != EssMode::None && diff.maxAbs > 0) {
        diffPng = a.diffDir + "/" + d.name + "_" + std::string(toString(ess)) + "_diff.png";
        testing::writeDiffImage(diffPng, fr.image, none.image, 10.0f);
        writePng(a.diffDir + "/" + d.name + "_" + std::string(toString(ess)) + ".png", fr.image);
      }
      if (ess == EssMode::None) writePng(a.diffDir + "/" + d.name + "_none.png", fr.image);
      std::printf("%-18s %-13s %9.2f %9.2f %9.2f %11.3g %11.3g %9.2f %9d %8.3f %8.3f %9.2f %9.2g\n",
                  d.name.c_str(), std::string(toString(ess)).c_str(), median(s1), median(s2),
                  median(tot), rate[0], rate[1], segPerRegion, maxSeg, skip, skipEst, diff.psnr,
                  diff.maxAbs);
      const Dims dims = d.volume->dims();
      js << (first ? "" : ",") << "\n    {\"dataset\": \"" << d.name << "\", \"kind\": \"" << d.kind
         << "\", \"dims\": [" << dims.x << ", " << dims.y << ", " << dims.z << "], \"type\": \""
         << toString(d.volume->type()) << "\", \"tf\": \"" << d.tf.name() << "\", \"ess\": \""
         << toString(ess) << "\", \"image\": " << a.size << ", \"stage1_ms\": " << median(s1)
         << ", \"stage2_ms\": " << median(s2) << ", \"total_ms\": " << median(tot)
         << ", \"samples\": " << fr.stats.samples << ", \"rays_per_s_per_thread_1\": " << rate[0]
         << ", \"rays_per_s_per_thread_2\": " << rate[1]
         << ", \"segments_per_region\": " << segPerRegion
         << ", \"max_segments_in_region\": " << maxSeg << ", \"skipped_fraction\": " << skip
         << ", \"skipped_estimate\": " << skipEst << ", \"psnr_vs_none\": "
         << (std::isinf(diff.psnr) ? std::string("null") : std::to_string(diff.psnr))
         << ", \"max_abs_vs_none\": " << diff.maxAbs << ", \"differing_pixels\": " << diff.differing
         << ", \"diff_png\": \"" << diffPng << "\", \"threads\": " << fr.stats.threads << "}";
      first = false;
    }
  }
  js << "\n  ]";
  jsonSection("datasets", js.str());
}

int run(int argc, char** argv) {
  const Args a = parseArgs(argc, argv);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
  auto cpu = Renderer::create(Backend::Cpu);
  std::printf("bench_cpu_ess: %s, %d hardware threads, %s\n", cpu->deviceName().c_str(),
              int(std::thread::hardware_concurrency()), date);
  gJson << "{\n  \"bench\": \"cpu_ess\",\n  \"cpu\": \"" << cpu->deviceName()
        << "\",\n  \"hardware_threads\": " << int(std::thread::hardware_concurrency())
        << ",\n  \"date\": \"" << date << "\",\n  \"quick\": " << (a.quick ? "true" : "false")
        << ",\n";
  gFirstSection = true;
  benchOctreeBuild(a);
  benchRangeTable();
  benchDatasets(a);
  gJson << "\n}\n";
  std::ofstream(a.json) << gJson.str();
  std::printf("\nwrote %s\n", a.json.c_str());
  return 0;
}

}  // namespace
}  // namespace volcast

int main(int argc, char** argv) {
  try {
    return volcast::run(argc, argv);
  } catch (const volcast::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
