// bench_cuda_render: the CUDA renderer's stage 2 on the H100 — ms/frame (median of >= 50 kernel
// timings after warm-up, CUDA events), samples/s, and the fraction of the card's 3D-texture fetch
// ceiling (measured in the same run by texture_ceiling.cu) reached, over volume sizes, image sizes,
// shading and step; plus the TF-path and tile-shape comparisons that choose the defaults.
// Prints a table; --json PATH writes every number.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "bench_args.h"
#include "cuda/cuda_renderer.h"
#include "model/frame_setup.h"
#include "texture_ceiling.h"
#include "volcast/camera.h"
#include "volcast/transfer_function.h"
#include "volcast_testing/peer_workload.h"
#include "volcast_testing/procedural.h"

namespace volcast::bench {
namespace {

struct Args {
  std::vector<int> volumes{256, 512, 1024};
  std::vector<int> images{512, 1024, 2048};
  int frames = 50;
  int warmup = 3;
  std::string json;
  bool ncu = false;    // one configuration, a few frames: for ncu
  bool sweeps = true;  // TF-path and tile-shape comparisons
  bool peer = true;    // the cuda-samples volumeRender workload (issue 11)
  std::string command;
};

std::vector<int> parseInts(const char* s) {
  std::vector<int> v;
  for (const char* p = s; *p;) {
    v.push_back(std::atoi(p));
    while (*p && *p != ',')
      ++p;
    if (*p == ',') ++p;
  }
  return v;
}

constexpr const char* kUsage =
    "usage: bench_cuda_render [--volumes 256,512,1024] [--images 512,1024,2048] "
    "[--frames 50] [--no-sweeps] [--no-peer] [--ncu] [--json PATH]\n";

Args parseArgs(int argc, char** argv) {
  using F = Flag<Args>;
  static const std::vector<F> kFlags = {
      {"--volumes", [](Args& a, const char* v) { a.volumes = parseInts(v); }},
      {"--images", [](Args& a, const char* v) { a.images = parseInts(v); }},
      {"--frames", [](Args& a, const char* v) { a.frames = std::max(1, std::atoi(v)); }},
      {"--json", [](Args& a, const char* v) { a.json = v; }},
      {"--ncu", [](Args& a) { a.ncu = true; }},
      {"--no-sweeps", [](Args& a) { a.sweeps = false; }},
      {"--no-peer", [](Args& a) { a.peer = false; }}};
  return parseFlags<Args>(argc, argv, kUsage, kFlags);
}

struct Config {
  std::string group;  // "main", "tf-path", "tiles"
  int volume = 256;
  int image = 512;
  bool shaded = true;
  float step = 0.5f;
  cuda::TablePath table = cuda::TablePath::Shared;
  int tileW = 32, tileH = 4, k = 4;
  bool peer = false;  // the peer's TF, camera and termination instead of the phantom's
  EssMode ess = EssMode::None;
};

struct Result {
  Config c;
  double medianMs = 0, minMs = 0, p90Ms = 0;
  uint64_t samples = 0, fetches = 0;
  int blockThreads = 0, sharedBytes = 0;
};

const char* tableName(cuda::TablePath t) {
  return t == cuda::TablePath::Shared ? "shared" : "texture";
}

// Stage 1 on the host for the whole frame (the bench times stage 2 alone).
struct HostLists {
  accel::Worklist w;
  cuda::WorklistInput in;
};
std::unique_ptr<HostLists> buildLists(const Volume& vol, const core::FrameParams& f,
                                      const std::vector<core::Vec4>& table, EssMode mode) {
  auto h = std::make_unique<HostLists>();
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(vol);
  const auto ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march,
                                                      tree.finiteMagnitude());
  accel::WorklistBuildOptions wo;
  wo.mode = mode;
  accel::WorklistBuilder(tree).build(f, ranges, 0, f.tiles.tileCount(), wo, h->w);
  h->in = cuda::WorklistInput{h->w.view(), size_t(h->w.regionCount()), h->w.segments.size()};
  return h;
}

Result measure(cuda::FrameRenderer& r, const Volume& vol, const Config& c, const Args& a) {
  RenderOptions o;
  o.width = o.height = c.image;
  o.shading = c.shaded;
  o.stepVoxels = c.step;
  o.tileWidth = c.tileW;
  o.tileHeight = c.tileH;
  o.regionSize = c.k;
  o.ess = c.ess;
  if (c.peer) o.terminationAlpha = 0.95f;
  const TransferFunction tf =
      c.peer ? testing::peerTransferFunction() : TransferFunction::preset("ct-soft-bone");
  const Camera cam = c.peer ? testing::peerCamera(vol) : Camera::orbit(vol, 30, 20);
  const core::FrameParams f = makeFrameParams(vol, cam, tf, o);
  const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
  std::unique_ptr<HostLists> lists;
  if (c.ess != EssMode::None) lists = buildLists(vol, f, table, c.ess);
  const cuda::WorklistInput* wl = lists ? &lists->in : nullptr;
  cuda::KernelOptions k;
  k.table = c.table;
  Result res;
  res.c = c;
  if (!a.ncu) {  // one counting frame: every volume fetch, gradients included
    cuda::KernelOptions kc = k;
    kc.countFetches = true;
    const cuda::FrameResult fr = r.render(f, table.data(), int(table.size()), wl, kc, nullptr);
    res.samples = fr.samples;
    res.fetches = fr.fetches;
  }
  for (int i = 0; i < a.warmup; ++i)
    r.render(f, table.data(), int(table.size()), wl, k, nullptr);
  std::vector<double> ms;
  for (int i = 0; i < a.frames; ++i) {
    const cuda::FrameResult fr = r.render(f, table.data(), int(table.size()), wl, k, nullptr);
    ms.push_back(fr.kernelMs);
    res.blockThreads = fr.blockThreads;
    res.sharedBytes = fr.sharedBytes;
    if (!a.ncu && fr.samples != res.samples) {
      std::fprintf(stderr, "warning: sample count changed between frames (%llu vs %llu)\n",
                   (unsigned long long)fr.samples, (unsigned long long)res.samples);
    }
  }
  std::sort(ms.begin(), ms.end());
  res.medianMs = ms[ms.size() / 2];
  res.minMs = ms.front();
  res.p90Ms = ms[std::min(ms.size() - 1, ms.size() * 9 / 10)];
  return res;
}

void record(const Result& res, double ceil, const Args& a, nlohmann::json& out) {
  const Config& c = res.c;
  const double gsps = double(res.samples) / (res.medianMs * 1e6);
  const double gfps = double(res.fetches) / (res.medianMs * 1e6);
  std::printf(
      "  %-7s %4d^3 %4d^2 %-8s step %.1f tf %-7s tile %2dx%-2d k%d ess %-12s: %8.3f ms (min "
      "%.3f, p90 %.3f)  %7.1f Gsamples/s  %7.1f Gfetch/s  %5.1f%% / %5.1f%% of ceiling\n",
      c.group.c_str(), c.volume, c.image, c.shaded ? "shaded" : "unshaded", c.step,
      tableName(c.table), c.tileW, c.tileH, c.k, std::string(toString(c.ess)).c_str(), res.medianMs,
      res.minMs, res.p90Ms, gsps, gfps, ceil > 0 ? 100 * gsps / ceil : 0.0,
      ceil > 0 ? 100 * gfps / ceil : 0.0);
  std::fflush(stdout);
  out["results"].push_back({{"group", c.group},
                            {"volume", c.volume},
                            {"image", c.image},
                            {"shaded", c.shaded},
                            {"step", c.step},
                            {"table", tableName(c.table)},
                            {"tile", {c.tileW, c.tileH}},
                            {"k", c.k},
                            {"ess", std::string(toString(c.ess))},
                            {"median_ms", res.medianMs},
                            {"min_ms", res.minMs},
                            {"p90_ms", res.p90Ms},
                            {"frames", a.frames},
                            {"samples", res.samples},
                            {"fetches", res.fetches},
                            {"gsamples_per_s", gsps},
                            {"gfetches_per_s", gfps},
                            {"rays_per_s", double(c.image) * c.image / (res.medianMs * 1e-3)},
                            {"ceiling_gsamples_per_s", ceil},
                            {"fraction_of_ceiling_samples", ceil > 0 ? gsps / ceil : 0.0},
                            {"fraction_of_ceiling_fetches", ceil > 0 ? gfps / ceil : 0.0},
                            {"block_threads", res.blockThreads},
                            {"shared_bytes", res.sharedBytes}});
}

double fractionNonZero(const Volume& v) {
  uint64_t nz = 0;
  for (uint64_t i = 0; i < v.voxelCount(); ++i)
    nz += v.as<uint8_t>()[i] != 0;
  return double(nz) / double(v.voxelCount());
}

// cuda-samples volumeRender's workload (issue 11): 512^3 u8 smooth field, 1024^2, one-voxel
// step, no shading, its 9-entry TF, termination 0.95. The peer ran it in 0.858 ms (kernel only,
// H100 80GB HBM3); goals: <= 0.43 ms without skipping; <= 0.17 ms with skipping on a volume
// >= 80 % empty (the same field with values under a threshold zeroed).
void measurePeer(cuda::FrameRenderer& r, const Args& a, nlohmann::json& out,
                 std::vector<Result>& results) {
  const int n = 512;
  for (double emptyBelow : {0.0, 0.35}) {
    const Volume vol = testing::gaussianField(n, emptyBelow);
    const double nz = fractionNonZero(vol);
    std::printf(
        "\npeer workload: gaussian field %d^3 u8, values < %.2f zeroed: %.1f%% of voxels "
        "non-zero\n",
        n, emptyBelow, 100 * nz);
    out["peer_volumes"].push_back({{"empty_below", emptyBelow}, {"non_zero_fraction", nz}});
    cuda::VolumeUpload up;
    up.data = vol.data();
    up.dims = {n, n, n};
    up.type = cuda::VoxelKind::U8;
    up.sampleScale = sampleScale(VoxelType::U8);
    up.what = vol.source;
    r.setVolume(up);
    double ceil = 0;  // the trilinear oblique ceiling, as in the main matrix
    for (const CeilingResult& cr : measureTextureCeiling(n, 21)) {
      if (cr.what.find("trilinear") != std::string::npos &&
          cr.what.find("oblique") != std::string::npos)
        ceil = cr.gsamplesPerSecond;
    }
    for (cuda::TablePath t : {cuda::TablePath::Shared, cuda::TablePath::Texture}) {
      for (EssMode e : {EssMode::None, EssMode::Conservative}) {
        Config c{emptyBelow > 0 ? "peer-sparse" : "peer", n, 1024, false, 1.0f};
        c.table = t;
        c.peer = true;
        c.ess = e;
        Result res = measure(r, vol, c, a);
        record(res, ceil, a, out);
        results.push_back(res);
      }
    }
  }
}

int run(const Args& a) {
  cuda::FrameRenderer r(0);
  const cuda::DeviceInfo& dev = r.device();
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::printf("device: %s, clock %d MHz, L2 %.0f MiB\ndate: %s\ncommand: %s\n",
              dev.describe().c_str(), dev.clockKHz / 1000, double(dev.l2Bytes) / (1 << 20), date,
              a.command.c_str());

  nlohmann::json out;
  out["device"] = dev.describe();
  out["date"] = date;
  out["command"] = a.command;
  std::map<int, double> ceiling;  // trilinear oblique Gsamples/s per volume size
  std::vector<Result> results;
  std::shared_ptr<Volume> prev;
  if (a.peer && !a.ncu) measurePeer(r, a, out, results);  // first: the headline figure

  for (int n : a.ncu ? std::vector<int>{512} : a.volumes) {
    const auto t0 = std::chrono::steady_clock::now();
    std::shared_ptr<Volume> vol;
    if (n > 512 && prev && prev->dims().x * 2 == n) {
      vol = std::make_shared<Volume>(testing::upsample2x(*prev));
    } else {
      vol = std::make_shared<Volume>(testing::sheppLogan(n));
    }
    std::printf("\nvolume %d^3 u8 (shepp-logan%s) made in %.1f s\n", n,
                vol->source == "upsampled phantom" ? ", 2x upsampled" : "",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!a.ncu) {
      for (const CeilingResult& c : measureTextureCeiling(n, 21)) {
        std::printf("  ceiling  %-40s %8.1f Gsamples/s (%.3f ms)\n", c.what.c_str(),
                    c.gsamplesPerSecond, c.ms);
        out["ceiling"].push_back({{"what", c.what},
                                  {"volume", c.volumeSize},
                                  {"gsamples_per_s", c.gsamplesPerSecond},
                                  {"ms", c.ms}});
        if (c.what.find("trilinear") != std::string::npos &&
            c.what.find("oblique") != std::string::npos) {
          ceiling[n] = c.gsamplesPerSecond;
        }
      }
    }
    cuda::VolumeUpload up;
    up.data = vol->data();
    up.dims = {n, n, n};
    up.type = cuda::VoxelKind::U8;
    up.sampleScale = sampleScale(VoxelType::U8);
    up.what = vol->source;
    r.setVolume(up);

    std::vector<Config> configs;
    if (a.ncu) {
      configs.push_back({"ncu", n, 1024, false, 0.5f});
      configs.push_back({"ncu", n, 1024, true, 0.5f});
    } else {
      for (int img : a.images) {
        for (bool shaded : {false, true}) {
          for (float step : {0.5f, 1.0f})
            configs.push_back({"main", n, img, shaded, step});
        }
      }
      if (a.sweeps) {
        for (bool shaded : {false, true}) {
          Config c{"tf-path", n, 1024, shaded, 0.5f};
          c.table = cuda::TablePath::Texture;
          configs.push_back(c);
        }
        if (n == 512) {
          struct Shape {
            int w, h, k;
          };
          for (bool shaded : {false, true}) {
            for (Shape s : {Shape{32, 4, 4}, Shape{16, 8, 4}, Shape{8, 8, 4}, Shape{32, 8, 4},
                            Shape{64, 4, 4}, Shape{32, 4, 1}}) {
              Config c{"tiles", n, 1024, shaded, 0.5f};
              c.tileW = s.w;
              c.tileH = s.h;
              c.k = s.k;
              configs.push_back(c);
            }
          }
        }
      }
    }
    for (const Config& c : configs) {
      Result res = measure(r, *vol, c, a);
      results.push_back(res);
      record(res, ceiling.count(n) ? ceiling[n] : 0.0, a, out);
    }
    prev = vol;
  }

  // Summary: the main matrix, one line each.
  std::printf(
      "\nsummary (median ms/frame; Gsamples/s; %% of the trilinear ceiling, fetches incl. "
      "gradients)\n");
  std::printf("%6s %6s %-8s %5s %10s %10s %8s %8s\n", "volume", "image", "shading", "step", "ms",
              "Gsamp/s", "%samp", "%fetch");
  for (const Result& res : results) {
    if (res.c.group != "main" && res.c.group != "ncu") continue;
    const double ceil = ceiling.count(res.c.volume) ? ceiling[res.c.volume] : 0.0;
    const double gsps = double(res.samples) / (res.medianMs * 1e6);
    const double gfps = double(res.fetches) / (res.medianMs * 1e6);
    std::printf("%6d %6d %-8s %5.1f %10.3f %10.1f %7.1f%% %7.1f%%\n", res.c.volume, res.c.image,
                res.c.shaded ? "shaded" : "unshaded", res.c.step, res.medianMs, gsps,
                ceil > 0 ? 100 * gsps / ceil : 0.0, ceil > 0 ? 100 * gfps / ceil : 0.0);
  }
  if (!a.json.empty()) {
    std::ofstream(a.json) << out.dump(2) << "\n";
    std::printf("wrote %s\n", a.json.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace volcast::bench

int main(int argc, char** argv) {
  using namespace volcast::bench;
  return benchMain("bench_cuda_render", [&] { return run(parseArgs(argc, argv)); });
}
