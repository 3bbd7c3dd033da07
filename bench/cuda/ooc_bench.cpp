// bench_cuda_ooc: out-of-core rendering on the GPU (issue 7).
//  1. The ceiling: a plain pinned host-to-device cudaMemcpy (best of 5, 256 MiB), this run.
//  2. A volume that fits (the 512^3 phantom, u8): in-core vs bricked (budget 2x the volume,
//     everything resident), a static and a moving camera.
//  3. A volume at least 4x the budget (the 1024^3 phantom, 1 GiB, budget 1/4 of it): in-core vs
//     bricked (several front-to-back passes per frame), static and moving camera; upload
//     bandwidth reached vs the ceiling.
//  4. A really large procedural volume (--large-gib, default 32) written to disk, memory-mapped
//     read-only and rendered end to end from bricks (budget --large-budget-gib, default 8); the
//     image is checked against the in-core render when the card can hold the volume.
// ms/frame: median over --frames (default 20) render() calls after --warmup (3), host wall time
// through the public Renderer (plan, uploads, passes, image download). Prints a table; --json
// PATH writes every number with the card, date and command.
#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bench_args.h"
#include "cuda/brick_renderer.h"
#include "volcast/camera.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"
#include "volcast/mapped_volume.h"
#include "volcast/renderer.h"
#include "volcast/transfer_function.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast::bench {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Args {
  int frames = 20, warmup = 3;
  int fit = 512, big = 1024;
  double bigBudgetFraction = 0.25;
  int image = 1024;
  double largeGib = 32, largeBudgetGib = 8;
  std::string largePath = "/tmp/volcast_ooc_large.raw";
  bool large = true, keepLarge = false, largeInCore = true;
  std::string json, command;
};

constexpr const char* kUsage =
    "usage: bench_cuda_ooc [--frames 20] [--warmup 3] [--fit 512] [--big 1024] "
    "[--big-budget-fraction 0.25] [--image 1024] [--large-gib 32] "
    "[--large-budget-gib 8] [--large-path P] [--no-large] [--keep-large] "
    "[--no-large-in-core] [--json PATH]\n";

Args parseArgs(int argc, char** argv) {
  using F = Flag<Args>;
  static const std::vector<F> kFlags = {
      {"--frames", [](Args& a, const char* v) { a.frames = std::max(1, std::atoi(v)); }},
      {"--warmup", [](Args& a, const char* v) { a.warmup = std::max(0, std::atoi(v)); }},
      {"--fit", [](Args& a, const char* v) { a.fit = std::atoi(v); }},
      {"--big", [](Args& a, const char* v) { a.big = std::atoi(v); }},
      {"--big-budget-fraction", [](Args& a, const char* v) { a.bigBudgetFraction = std::atof(v); }},
      {"--image", [](Args& a, const char* v) { a.image = std::atoi(v); }},
      {"--large-gib", [](Args& a, const char* v) { a.largeGib = std::atof(v); }},
      {"--large-budget-gib", [](Args& a, const char* v) { a.largeBudgetGib = std::atof(v); }},
      {"--large-path", [](Args& a, const char* v) { a.largePath = v; }},
      {"--no-large", [](Args& a) { a.large = false; }},
      {"--keep-large", [](Args& a) { a.keepLarge = true; }},
      {"--no-large-in-core", [](Args& a) { a.largeInCore = false; }},
      {"--json", [](Args& a, const char* v) { a.json = v; }}};
  return parseFlags<Args>(argc, argv, kUsage, kFlags);
}

struct Series {
  std::string name;
  double medianMs = 0, minMs = 0, p90Ms = 0;
  double kernelMs = 0;  // median of the frames' kernel (stage 2) time
  uint64_t samples = 0;
  // Bricked only (medians over the timed frames, totals for bytes).
  bool bricked = false;
  double passes = 0, uploaded = 0, copyGBps = 0, uploadBytesPerFrame = 0, planMs = 0, packMs = 0;
  std::string lastFrame;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Renders warmup + frames frames; camera(i) for frame i (timed frames continue the sequence).
template <class CameraAt>
Series run(const std::string& name, Renderer& r, const TransferFunction& tf, const RenderOptions& o,
           CameraAt camera, const Args& a, Image* last = nullptr) {
  Series s;
  s.name = name;
  std::vector<double> ms, kernel, passes, uploaded, gbps, bytes, plan, pack;
  for (int i = 0; i < a.warmup + a.frames; ++i) {
    RenderStats st;
    Image img = r.render(camera(i), tf, o, &st);
    if (i < a.warmup) continue;
    ms.push_back(st.totalMs);
    kernel.push_back(st.stage2Ms);
    s.samples = st.samples;
    if (const BrickedFrameReport* f = lastBrickedFrame(r)) {
      s.bricked = true;
      passes.push_back(f->passes);
      uploaded.push_back(f->uploaded);
      if (f->uploadBytes > 0) gbps.push_back(f->copyGBps());
      bytes.push_back(double(f->uploadBytes));
      plan.push_back(f->planMs);
      pack.push_back(f->packMs);
      s.lastFrame = f->describe();
    }
    if (last && i == a.warmup + a.frames - 1) *last = std::move(img);
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  s.medianMs = sorted[sorted.size() / 2];
  s.minMs = sorted.front();
  s.p90Ms = sorted[std::min(sorted.size() - 1, size_t(double(sorted.size()) * 0.9))];
  s.kernelMs = median(kernel);
  s.passes = median(passes);
  s.uploaded = median(uploaded);
  s.copyGBps = median(gbps);
  s.uploadBytesPerFrame = median(bytes);
  s.planMs = median(plan);
  s.packMs = median(pack);
  return s;
}

nlohmann::json toJson(const Series& s, const Renderer& r) {
  nlohmann::json j = {
      {"name", s.name},       {"median_ms", s.medianMs}, {"fps", 1000.0 / s.medianMs},
      {"min_ms", s.minMs},    {"p90_ms", s.p90Ms},       {"kernel_ms", s.kernelMs},
      {"samples", s.samples}, {"bricked", s.bricked}};
  if (s.bricked) {
    j["passes"] = s.passes;
    j["uploaded_bricks"] = s.uploaded;
    j["upload_bytes_per_frame"] = s.uploadBytesPerFrame;
    j["upload_copy_GBps"] = s.copyGBps;
    j["plan_ms"] = s.planMs;
    j["pack_ms"] = s.packMs;
    j["last_frame"] = s.lastFrame;
  }
  if (const ResidencyReport* rep = residencyOf(r)) j["residency"] = rep->describe();
  return j;
}

void printRow(const Series& s, double ceiling) {
  std::printf("%-40s %9.2f %8.1f %9.2f", s.name.c_str(), s.medianMs, 1000.0 / s.medianMs,
              s.kernelMs);
  if (s.bricked) {
    std::printf(" %6.0f %9.0f %8.2f %6.1f%%", s.passes, s.uploaded, s.copyGBps,
                ceiling > 0 ? 100.0 * s.copyGBps / ceiling : 0.0);
  }
  std::printf("\n");
}

std::unique_ptr<Renderer> make(Residency residency, std::optional<uint64_t> budget) {
  GpuMemoryOptions o;
  o.residency = residency;
  o.budgetBytes = budget;
  return Renderer::create(Backend::Cuda, o);
}

// The large procedural volume: a lattice of smooth blobs, f(x) f(y) f(z) with
// f(t) = max(0, cos(2 pi t / P))^2, scaled by a slow ramp along z so that the TF sees a range
// of values; about 1/8 of the bricks hold anything. Written slab by slab with pwrite.
void writeLargeVolume(const std::string& path, Dims d, int threads) {
  const int period = 192;
  auto f = [&](int64_t n) {
    std::vector<float> v(static_cast<size_t>(n));
    for (int64_t t = 0; t < n; ++t) {
      const double c = std::cos(2.0 * 3.14159265358979 * double(t) / period);
      v[size_t(t)] = float(c > 0 ? c * c : 0.0);
    }
    return v;
  };
  const std::vector<float> fx = f(d.x), fy = f(d.y), fz = f(d.z);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error(ErrorKind::Runtime, "cannot create " + path);
  std::atomic<int64_t> nextZ{0};
  std::atomic<bool> failed{false};
  auto work = [&]() {
    std::vector<uint8_t> slab(size_t(d.x) * size_t(d.y));
    for (;;) {
      const int64_t z = nextZ.fetch_add(1);
      if (z >= d.z) return;
      const float ramp = 0.35f + 0.65f * float(z) / float(std::max<int64_t>(1, d.z - 1));
      for (int64_t y = 0; y < d.y; ++y) {
        const float yz = fy[size_t(y)] * fz[size_t(z)] * ramp * 255.0f;
        uint8_t* row = slab.data() + size_t(y) * size_t(d.x);
        for (int64_t x = 0; x < d.x; ++x)
          row[x] = uint8_t(fx[size_t(x)] * yz + 0.5f);
      }
      const off_t at = off_t(z) * off_t(slab.size());
      size_t done = 0;
      while (done < slab.size()) {
        const ssize_t w = ::pwrite(fd, slab.data() + done, slab.size() - done, at + off_t(done));
        if (w <= 0) {
          failed = true;
          return;
        }
        done += size_t(w);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(work);
  for (std::thread& t : pool)
    t.join();
  ::close(fd);
  if (failed) throw Error(ErrorKind::Runtime, "writing " + path + " failed (disk full?)");
}

int runBench(const Args& a) {
  if (!cudaDeviceAvailable()) {
    std::fprintf(stderr, "bench_cuda_ooc: no CUDA device\n");
    return 3;
  }
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  nlohmann::json out;
  out["date"] = date;
  out["command"] = a.command;

  // 1. The ceiling.
  double ceiling = 0;
  std::string device;
  {
    cuda::BrickRenderer probe(0);
    device = probe.device().describe();
    ceiling = probe.pinnedCopyGBps(size_t(256) << 20, 5);
  }
  out["device"] = device;
  out["pinned_h2d_GBps"] = ceiling;
  // Written after every section, so a run cut short keeps what it measured.
  auto save = [&]() {
    if (a.json.empty()) return;
    std::ofstream(a.json) << out.dump(2) << "\n";
  };
  std::printf("device: %s\ndate: %s\ncommand: %s\n", device.c_str(), date, a.command.c_str());
  std::printf("pinned host-to-device cudaMemcpy ceiling (256 MiB, best of 5): %.2f GB/s\n\n",
              ceiling);
  std::printf("%-40s %9s %8s %9s %6s %9s %8s %7s\n", "series", "ms/frame", "fps", "kernel ms",
              "passes", "uploaded", "copy GB/s", "of ceil");

  const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
  RenderOptions o;
  o.width = a.image;
  o.height = a.image;
  nlohmann::json series = nlohmann::json::array();

  auto orbit = [](const Volume& v, float degreesPerFrame) {
    return [&v, degreesPerFrame](int i) {
      return Camera::orbit(v, 30.0f + degreesPerFrame * float(i), 20.0f);
    };
  };
  auto compare = [&](const std::string& what, const Image& x, const Image& y) {
    const testing::ImageDiff d = testing::compareImages(x, y);
    std::printf("  %s: bricked vs in-core: PSNR %.1f dB, max %.5f, %ld pixels differ\n",
                what.c_str(), d.psnr, d.maxAbs, d.differing);
    out["image_checks"][what] = {{"psnr", std::isfinite(d.psnr) ? d.psnr : 999.0},
                                 {"max_abs", d.maxAbs},
                                 {"differing", d.differing}};
  };

  // 2. A volume that fits.
  auto fit = std::make_shared<Volume>(testing::sheppLogan(a.fit));
  {
    Image inImg, brImg;
    auto inCore = make(Residency::InCore, std::nullopt);
    inCore->setVolume(fit);
    auto bricked = make(Residency::Bricked, fit->byteSize() * 2);
    bricked->setVolume(fit);
    const std::string tag = "fit " + std::to_string(a.fit) + "^3 u8 ";
    for (const float speed : {0.0f, 2.0f}) {
      const std::string cam = speed == 0 ? "static" : "moving 2deg/frame";
      Series si = run(tag + "in-core " + cam, *inCore, tf, o, orbit(*fit, speed), a, &inImg);
      printRow(si, ceiling);
      series.push_back(toJson(si, *inCore));
      Series sb = run(tag + "bricked " + cam, *bricked, tf, o, orbit(*fit, speed), a, &brImg);
      printRow(sb, ceiling);
      series.push_back(toJson(sb, *bricked));
      compare(tag + cam, inImg, brImg);
    }
    std::printf("  %s\n", residencyOf(*bricked)->describe().c_str());
  }
  out["series"] = series;
  save();

  // 3. A volume >= 4x the budget.
  {
    auto big = a.big == 2 * a.fit ? std::make_shared<Volume>(testing::upsample2x(*fit))
                                  : std::make_shared<Volume>(testing::sheppLogan(a.big));
    fit.reset();
    const uint64_t budget = uint64_t(double(big->byteSize()) * a.bigBudgetFraction);
    Image inImg, brImg;
    const std::string tag = "big " + std::to_string(a.big) + "^3 u8 ";
    for (const float speed : {0.0f, 2.0f}) {
      const std::string cam = speed == 0 ? "static" : "moving 2deg/frame";
      {
        auto inCore = make(Residency::InCore, std::nullopt);
        inCore->setVolume(big);
        Series si = run(tag + "in-core " + cam, *inCore, tf, o, orbit(*big, speed), a, &inImg);
        printRow(si, ceiling);
        series.push_back(toJson(si, *inCore));
      }
      auto bricked = make(Residency::Auto, budget);
      bricked->setVolume(big);
      Series sb = run(tag + "bricked (budget 1/" +
                          std::to_string(int(std::lround(1 / a.bigBudgetFraction))) + ") " + cam,
                      *bricked, tf, o, orbit(*big, speed), a, &brImg);
      printRow(sb, ceiling);
      series.push_back(toJson(sb, *bricked));
      compare(tag + cam, inImg, brImg);
      if (speed == 0) std::printf("  %s\n", residencyOf(*bricked)->describe().c_str());
      std::printf("  last frame: %s\n", sb.lastFrame.c_str());
    }
  }
  out["series"] = series;
  save();

  // 4. The really large volume, from disk through a read-only mapping.
  if (a.large) {
    nlohmann::json L;
    const int threads = int(std::max(1u, std::thread::hardware_concurrency()));
    const double side = std::cbrt(a.largeGib * double(1ull << 30));
    const int64_t n = int64_t(side) & ~int64_t(15);
    const Dims d{n, n, n};
    const uint64_t bytes = uint64_t(d.count());
    struct statvfs fs {};
    const std::string dir = std::filesystem::path(a.largePath).parent_path().string();
    if (::statvfs(dir.c_str(), &fs) == 0) {
      const uint64_t freeDisk = uint64_t(fs.f_bavail) * fs.f_frsize;
      L["disk_free_bytes"] = freeDisk;
      if (bytes + (2ull << 30) > freeDisk) {
        std::printf("\nlarge: %lld^3 (%s) does not fit the %s free on %s: skipped\n", (long long)n,
                    formatBytes(bytes).c_str(), formatBytes(freeDisk).c_str(), dir.c_str());
        L["skipped"] = "disk";
      }
    }
    if (!L.contains("skipped")) {
      std::printf("\nlarge: %lld^3 u8 = %s at %s (host RAM %s)\n", (long long)n,
                  formatBytes(bytes).c_str(), a.largePath.c_str(),
                  formatBytes(physicalMemoryBytes()).c_str());
      auto t0 = Clock::now();
      writeLargeVolume(a.largePath, d, threads);
      const double writeMs = msSince(t0);
      std::printf("  written in %.1f s (%.2f GB/s)\n", writeMs / 1e3,
                  double(bytes) / (writeMs * 1e6));
      RawParams p;
      p.dims = d;
      auto mapped = std::make_shared<Volume>(mapRawVolume(a.largePath, p));
      const TransferFunction ltf({{0, 0, 0, 0, 0},
                                  {0.25f, 0, 0, 0, 0},
                                  {0.5f, 0.9f, 0.5f, 0.2f, 0.05f},
                                  {1, 1, 0.95f, 0.8f, 0.6f}},
                                 std::pair<float, float>{0, 255});
      const uint64_t budget = uint64_t(a.largeBudgetGib * double(1ull << 30));
      auto bricked = make(Residency::Auto, budget);
      t0 = Clock::now();
      bricked->setVolume(mapped);  // octree over the whole file (one pass), the pool
      const double setMs = msSince(t0);
      const ResidencyReport* rep = residencyOf(*bricked);
      std::printf("  setVolume (octree over the mapped file, pool) %.1f s\n  %s\n", setMs / 1e3,
                  rep->describe().c_str());
      RenderOptions lo = o;
      auto cam = [&](int i) { return Camera::orbit(*mapped, 40.0f + 1.0f * float(i), 25.0f); };
      t0 = Clock::now();
      RenderStats st;
      Image first = bricked->render(cam(0), ltf, lo, &st);
      const double firstMs = msSince(t0);
      std::printf("  first frame %.1f ms: %s\n", firstMs,
                  lastBrickedFrame(*bricked)->describe().c_str());
      Args steady = a;
      steady.warmup = 0;
      steady.frames = std::max(5, a.frames / 2);
      Image brImg;
      Series s = run(
          "large " + std::to_string(n) + "^3 u8 mmap bricked moving 1deg/frame", *bricked, ltf, lo,
          [&](int i) { return cam(i + 1); }, steady, &brImg);
      printRow(s, ceiling);
      L["series"] = toJson(s, *bricked);
      L["dims"] = n;
      L["bytes"] = bytes;
      L["write_ms"] = writeMs;
      L["set_volume_ms"] = setMs;
      L["first_frame_ms"] = firstMs;
      L["first_frame"] = lastBrickedFrame(*bricked)->describe();
      L["budget_bytes"] = budget;
      L["residency"] = rep->describe();
      out["large"] = L;
      save();
      const Image last = brImg;
      bricked.reset();
      // The same frame in core, when the card holds the whole volume: the images must agree.
      uint64_t freeBytes = 0, total = 0;
      cuda::deviceMemory(&freeBytes, &total);
      if (a.largeInCore && bytes + (1ull << 30) < freeBytes) {
        auto inCore = make(Residency::InCore, std::nullopt);
        t0 = Clock::now();
        inCore->setVolume(mapped);
        const double upMs = msSince(t0);
        const Image ref = inCore->render(cam(steady.frames), ltf, lo, &st);
        std::printf("  in-core upload of the whole volume %.1f s; frame %.1f ms\n", upMs / 1e3,
                    st.totalMs);
        compare("large", ref, last);
        L["in_core_upload_ms"] = upMs;
        L["in_core_frame_ms"] = st.totalMs;
      } else {
        std::printf("  (the in-core comparison needs the whole volume on the card: skipped)\n");
      }
      if (!a.keepLarge) std::filesystem::remove(a.largePath);
    }
    out["large"] = L;
  }

  save();
  if (!a.json.empty()) std::printf("wrote %s\n", a.json.c_str());
  return 0;
}

}  // namespace
}  // namespace volcast::bench

int main(int argc, char** argv) {
  using namespace volcast::bench;
  return benchMain("bench_cuda_ooc", [&] { return runBench(parseArgs(argc, argv)); });
}
