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
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "bench_stats.h"
#include "model/frame_setup.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using bench::loadAverage;
using bench::median;
using bench::processCpuMs;
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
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

// Thin random tubes (radius ~0.8 voxel) in an empty u8 volume: features narrower than a k x k
// region's footprint, where the corners approximation can miss what lies between corner rays.
Volume thinTubes(int n, int count, uint32_t seed) {
  Volume v = Volume::allocate({n, n, n}, VoxelType::U8, "thin tubes");
  uint8_t* d = v.mutableAs<uint8_t>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f * float(n), 0.9f * float(n));
  const float r = 0.8f;
  for (int i = 0; i < count; ++i) {
    const float a[3] = {u(rng), u(rng), u(rng)}, b[3] = {u(rng), u(rng), u(rng)};
    float ab[3], len2 = 0;
    for (int k = 0; k < 3; ++k) {
      ab[k] = b[k] - a[k];
      len2 += ab[k] * ab[k];
    }
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::max(0, int(std::floor(std::min(a[k], b[k]) - 2)));
      hi[k] = std::min(n - 1, int(std::ceil(std::max(a[k], b[k]) + 2)));
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const float p[3] = {float(x) - a[0], float(y) - a[1], float(z) - a[2]};
          const float t =
              std::clamp((p[0] * ab[0] + p[1] * ab[1] + p[2] * ab[2]) / len2, 0.0f, 1.0f);
          float d2 = 0;
          for (int k = 0; k < 3; ++k)
            d2 += (p[k] - t * ab[k]) * (p[k] - t * ab[k]);
          const float w = 1.0f - std::sqrt(d2) / (2.0f * r);
          if (w > 0) {
            uint8_t& q = d[(size_t(z) * n + y) * size_t(n) + x];
            q = std::max(q, uint8_t(std::lround(230.0f * std::min(1.0f, 1.5f * w))));
          }
        }
      }
    }
  }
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
  std::printf("%8s %8s %12s %12s %12s %12s %10s\n", "side", "threads", "build ms", "cpu ms", "MB",
              "nodes", "GB/s");
  std::ostringstream js;
  js << "[";
  bool first = true;
  std::vector<int> sides = a.quick ? std::vector<int>{256} : std::vector<int>{256, 512, 1024};
  for (int n : sides) {
    const Volume v = patternVolume(n);
    for (int threads : {1, 2}) {
      std::vector<double> ms, cpu;
      accel::MinMaxOctree t;
      const int runs = n >= 1024 ? 3 : 5;
      for (int r = 0; r < runs; ++r) {
        const double c0 = processCpuMs();
        t = accel::MinMaxOctree::build(v, 8, threads);
        cpu.push_back(processCpuMs() - c0);
        ms.push_back(t.buildMs());
      }
      const double m = median(ms), c = median(cpu);
      const double mb = double(t.memoryBytes()) / (1024.0 * 1024.0);
      const double gbs = double(v.byteSize()) / (m * 1e6);
      std::printf("%8d %8d %12.1f %12.1f %12.2f %12zu %10.2f\n", n, threads, m, c, mb,
                  t.nodeCount(), gbs);
      js << (first ? "" : ",") << "\n    {\"side\": " << n << ", \"threads\": " << threads
         << ", \"build_ms\": " << m << ", \"build_cpu_ms\": " << c
         << ", \"memory_bytes\": " << t.memoryBytes() << ", \"nodes\": " << t.nodeCount()
         << ", \"volume_bytes\": " << v.byteSize() << "}";
      first = false;
    }
  }
  js << "\n  ]";
  jsonSection("octree_build", js.str());
}

// 2. Opacity range table rebuild (a TF edit).
void benchRangeTable() {
  std::printf("\n== Opacity range table rebuild (a TF edit; the octree is untouched)\n");
  std::printf("%10s %14s %14s\n", "entries", "median us", "p99 us");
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
    const double med = median(us), p99 = percentile(us, 0.99);
    std::printf("%10d %14.2f %14.2f%s\n", entries, med, p99, sink == -1 ? " " : "");
    js << (first ? "" : ",") << "\n    {\"entries\": " << entries << ", \"median_us\": " << med
       << ", \"p99_us\": " << p99 << "}";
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
      "thin-tubes-256", "sparse", [] { return thinTubes(256, 40, 3); }, "ct-bone");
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

// Stage 1 alone at a thread count: median wall rate and CPU-time rate over runs.
struct Stage1 {
  double raysPerSecPerThread = 0;  // rays / (wall seconds * threads)
  double raysPerCpuSecond = 0;     // rays / CPU seconds of the process (robust to other load)
  double ms = 0;
  accel::WorklistBuildStats stats;
};

Stage1 timeStage1(const accel::MinMaxOctree& tree, const core::FrameParams& f,
                  const accel::OpacityRangeTable& ranges, EssMode ess, int threads, int runs) {
  accel::WorklistBuilder builder(tree);
  accel::Worklist wl;
  accel::WorklistBuildOptions wo;
  wo.mode = ess;
  wo.threads = threads;
  std::vector<double> wall, cpu, ms;
  Stage1 out;
  for (int r = 0; r < runs + 1; ++r) {
    const double c0 = processCpuMs();
    out.stats = builder.build(f, ranges, 0, f.tiles.tileCount(), wo, wl);
    const double c = processCpuMs() - c0;
    if (r == 0) continue;  // warm-up
    wall.push_back(double(out.stats.rays) / (out.stats.ms * 1e-3) / threads);
    cpu.push_back(double(out.stats.rays) / (c * 1e-3));
    ms.push_back(out.stats.ms);
  }
  out.raysPerSecPerThread = median(wall);
  out.raysPerCpuSecond = median(cpu);
  out.ms = median(ms);
  return out;
}

// 3-6. Per dataset: generation rate, segments, skipped samples, render times, corner errors.
void benchDatasets(const Args& a) {
  std::printf("\n== Datasets (%dx%d, step 0.5, DVR, k = 4, tile 32x4, B = 8, all threads)\n",
              a.size, a.size);
  const std::vector<Dataset> sets = loadDatasets(a);
  std::filesystem::create_directories(a.diffDir);
  std::ostringstream js;
  js << "[";
  bool first = true;
  std::printf("%-17s %-12s %8s %8s %8s | %9s %9s %9s %7s | %7s %5s %6s %6s | %7s %8s\n", "dataset",
              "ess", "stage1", "stage2", "total", "r/s/thr1", "r/s/thr2", "r/cpu-s", "nodes/r",
              "seg/reg", "max", "skip", "estim", "PSNR", "maxdiff");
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
      std::vector<double> s1, s2, tot, cpu;
      Frame fr;
      for (int r = 0; r < a.runs + 1; ++r) {
        const double c0 = processCpuMs();
        fr.image = renderer->render(cam, d.tf, o, &fr.stats);
        const double c = processCpuMs() - c0;
        if (r == 0) continue;  // warm-up
        s1.push_back(fr.stats.stage1Ms);
        s2.push_back(fr.stats.stage2Ms);
        tot.push_back(fr.stats.totalMs);
        cpu.push_back(c);
      }
      if (ess == EssMode::None) none = fr;
      Stage1 one, two;
      if (ess != EssMode::None) {
        const core::FrameParams f = makeFrameParams(*d.volume, cam, d.tf, o);
        const auto table = bakeTransferTable(d.tf, o);
        const auto ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()),
                                                            f.march, tree.finiteMagnitude());
        one = timeStage1(tree, f, ranges, ess, 1, a.runs);
        two = timeStage1(tree, f, ranges, ess, 2, a.runs);
      }
      const accel::WorklistBuildStats& st = two.stats;
      const double segPerRegion = double(st.segments) / double(std::max<uint64_t>(st.regions, 1));
      const double nodesPerRay = double(st.nodesVisited) / double(std::max<uint64_t>(st.rays, 1));
      const double skip =
          ess == EssMode::None ? 0.0 : 1.0 - double(fr.stats.samples) / double(none.stats.samples);
      const testing::ImageDiff diff = testing::compareImages(fr.image, none.image);
      std::string diffPng;
      const std::string stem = a.diffDir + "/" + d.name + "_" + std::string(toString(ess));
      if (ess != EssMode::None && diff.maxAbs > 0) {
        diffPng = stem + "_diff.png";
        testing::writeDiffImage(diffPng, fr.image, none.image, 10.0f);
        writePng(stem + ".png", fr.image);
      }
      if (ess == EssMode::None) writePng(stem + ".png", fr.image);
      std::printf(
          "%-17s %-12s %8.2f %8.2f %8.2f %8.1f | %9.3g %9.3g %9.3g %7.1f | %7.2f %5d %6.3f %6.3f | "
          "%7.2f %8.2g\n",
          d.name.c_str(), std::string(toString(ess)).c_str(), median(s1), median(s2), median(tot),
          median(cpu), one.raysPerSecPerThread, two.raysPerSecPerThread, one.raysPerCpuSecond,
          nodesPerRay, segPerRegion, st.maxSegmentsInRegion, skip, st.skippedEstimate(), diff.psnr,
          diff.maxAbs);
      const Dims dims = d.volume->dims();
      js << (first ? "" : ",") << "\n    {\"dataset\": \"" << d.name << "\", \"kind\": \"" << d.kind
         << "\", \"dims\": [" << dims.x << ", " << dims.y << ", " << dims.z << "], \"type\": \""
         << toString(d.volume->type()) << "\", \"tf\": \"" << d.tf.name() << "\", \"ess\": \""
         << toString(ess) << "\", \"image\": " << a.size << ", \"stage1_ms\": " << median(s1)
         << ", \"stage2_ms\": " << median(s2) << ", \"total_ms\": " << median(tot)
         << ", \"total_cpu_ms\": " << median(cpu) << ", \"samples\": " << fr.stats.samples
         << ", \"rays\": " << st.rays << ", \"stage1_only_ms_1_thread\": " << one.ms
         << ", \"stage1_only_ms_2_threads\": " << two.ms
         << ", \"rays_per_s_per_thread_1\": " << one.raysPerSecPerThread
         << ", \"rays_per_s_per_thread_2\": " << two.raysPerSecPerThread
         << ", \"rays_per_cpu_s_1\": " << one.raysPerCpuSecond
         << ", \"rays_per_cpu_s_2\": " << two.raysPerCpuSecond
         << ", \"nodes_per_ray\": " << nodesPerRay << ", \"segments_per_region\": " << segPerRegion
         << ", \"max_segments_in_region\": " << st.maxSegmentsInRegion
         << ", \"capped_regions\": " << st.cappedRegions << ", \"skipped_fraction\": " << skip
         << ", \"skipped_estimate\": " << st.skippedEstimate() << ", \"psnr_vs_none\": "
         << (std::isinf(diff.psnr) ? std::string("null") : std::to_string(diff.psnr))
         << ", \"max_abs_vs_none\": " << diff.maxAbs << ", \"differing_pixels\": " << diff.differing
         << ", \"diff_png\": \"" << diffPng << "\", \"threads\": " << fr.stats.threads << "}";
      first = false;
    }
  }
  js << "\n  ]";
  jsonSection("datasets", js.str());
}

// The leaf size B trades octree size and traversal work against how tightly lists hug the data.
void benchLeafSize(const Args& a) {
  std::printf("\n== Leaf size B (conservative, %dx%d, 1 thread)\n", a.size, a.size);
  std::printf("%-17s %4s %10s %10s %12s %9s %9s %9s\n", "dataset", "B", "build ms", "MB",
              "rays/cpu-s", "nodes/r", "seg/reg", "skipEst");
  std::vector<Dataset> sets = loadDatasets(a);
  std::ostringstream js;
  js << "[";
  bool first = true;
  for (const Dataset& d : sets) {
    if (d.name != "sparse-blobs-256" && d.name != "shepp-logan-256" && d.name != "AVM" &&
        d.name != "bonsai") {
      continue;
    }
    const Camera cam = Camera::orbit(*d.volume, d.azimuth, d.elevation);
    RenderOptions o;
    o.width = o.height = a.size;
    const core::FrameParams f = makeFrameParams(*d.volume, cam, d.tf, o);
    const auto table = bakeTransferTable(d.tf, o);
    for (int B : {4, 8, 16}) {
      const accel::MinMaxOctree tree = accel::MinMaxOctree::build(*d.volume, B);
      const auto ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march,
                                                          tree.finiteMagnitude());
      const Stage1 s1 = timeStage1(tree, f, ranges, EssMode::Conservative, 1, a.runs);
      const double nodes = double(s1.stats.nodesVisited) / double(s1.stats.rays);
      const double seg = double(s1.stats.segments) / double(s1.stats.regions);
      std::printf("%-17s %4d %10.1f %10.2f %12.3g %9.1f %9.2f %9.3f\n", d.name.c_str(), B,
                  tree.buildMs(), double(tree.memoryBytes()) / 1048576.0, s1.raysPerCpuSecond,
                  nodes, seg, s1.stats.skippedEstimate());
      js << (first ? "" : ",") << "\n    {\"dataset\": \"" << d.name << "\", \"leaf_size\": " << B
         << ", \"build_ms\": " << tree.buildMs() << ", \"memory_bytes\": " << tree.memoryBytes()
         << ", \"rays_per_cpu_s\": " << s1.raysPerCpuSecond << ", \"nodes_per_ray\": " << nodes
         << ", \"segments_per_region\": " << seg
         << ", \"skipped_estimate\": " << s1.stats.skippedEstimate() << "}";
      first = false;
    }
  }
  js << "\n  ]";
  jsonSection("leaf_size", js.str());
}

// The corners approximation against none as regions grow relative to the octree's leaves: larger
// k at the main size, and k = 4 at 128^2 (a region then spans several voxels).
void benchCornerErrors(const Args& a) {
  std::printf("\n== Corners vs none: image error as regions grow (DVR, step 0.5)\n");
  std::printf("%-17s %6s %4s %9s %9s %10s %9s %9s\n", "dataset", "size", "k", "PSNR", "maxdiff",
              "differing", "skip", "skipCons");
  const std::vector<Dataset> sets = loadDatasets(a);
  std::ostringstream js;
  js << "[";
  bool first = true;
  for (const Dataset& d : sets) {
    auto renderer = Renderer::create(Backend::Cpu);
    renderer->setVolume(d.volume);
    const Camera cam = Camera::orbit(*d.volume, d.azimuth, d.elevation);
    const std::pair<int, int> cases[] = {{a.size, 8}, {a.size, 16}, {128, 4}, {128, 8}};
    for (auto [size, k] : cases) {
      RenderOptions o;
      o.width = o.height = size;
      o.regionSize = k;
      RenderStats sn, sc, sk;
      o.ess = EssMode::None;
      const Image none = renderer->render(cam, d.tf, o, &sn);
      o.ess = EssMode::Corners;
      const Image corners = renderer->render(cam, d.tf, o, &sc);
      o.ess = EssMode::Conservative;
      const Image cons = renderer->render(cam, d.tf, o, &sk);
      const testing::ImageDiff diff = testing::compareImages(corners, none);
      const testing::ImageDiff exact = testing::compareImages(cons, none);
      if (exact.maxAbs > 1e-6) {
        std::printf("  !! conservative differs from none: max %g\n", exact.maxAbs);
      }
      std::string png;
      if (diff.maxAbs > 0) {
        png = a.diffDir + "/" + d.name + "_corners_" + std::to_string(size) + "_k" +
              std::to_string(k) + "_diff.png";
        testing::writeDiffImage(png, corners, none, 10.0f);
      }
      const double skip = 1.0 - double(sc.samples) / double(sn.samples);
      const double skipCons = 1.0 - double(sk.samples) / double(sn.samples);
      std::printf("%-17s %6d %4d %9.2f %9.2g %10ld %9.3f %9.3f\n", d.name.c_str(), size, k,
                  diff.psnr, diff.maxAbs, diff.differing, skip, skipCons);
      js << (first ? "" : ",") << "\n    {\"dataset\": \"" << d.name << "\", \"image\": " << size
         << ", \"k\": " << k << ", \"psnr\": "
         << (std::isinf(diff.psnr) ? std::string("null") : std::to_string(diff.psnr))
         << ", \"max_abs\": " << diff.maxAbs << ", \"differing_pixels\": " << diff.differing
         << ", \"skipped_corners\": " << skip << ", \"skipped_conservative\": " << skipCons
         << ", \"conservative_max_abs\": " << exact.maxAbs << ", \"diff_png\": \"" << png << "\"}";
      first = false;
    }
  }
  js << "\n  ]";
  jsonSection("corner_errors", js.str());
}

int run(int argc, char** argv) {
  const Args a = parseArgs(argc, argv);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
  auto cpu = Renderer::create(Backend::Cpu);
  std::printf("bench_cpu_ess: %s, %d hardware threads, %s\n", cpu->deviceName().c_str(),
              int(std::thread::hardware_concurrency()), date);
  const std::string loadStart = loadAverage();
  std::printf("load average (1/5/15 min) at start: %s\n", loadStart.c_str());
  gJson << "{\n  \"bench\": \"cpu_ess\",\n  \"cpu\": \"" << cpu->deviceName()
        << "\",\n  \"hardware_threads\": " << int(std::thread::hardware_concurrency())
        << ",\n  \"date\": \"" << date << "\",\n  \"quick\": " << (a.quick ? "true" : "false")
        << ",\n";
  gFirstSection = true;
  benchOctreeBuild(a);
  benchRangeTable();
  benchDatasets(a);
  benchLeafSize(a);
  benchCornerErrors(a);
  const std::string loadEnd = loadAverage();
  std::printf("load average at end: %s\n", loadEnd.c_str());
  gJson << ",\n  \"load_average_end\": \"" << loadEnd << "\"\n}\n";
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
