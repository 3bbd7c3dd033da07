// Shared helpers of the GPU tests: the skip when no device is present, the real datasets (from
// VOLCAST_DATA_DIR when set, else ../shared/data), CPU and CUDA renders of one scene, 8-bit
// image comparison, and hand-built work lists.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "api/cuda_device.h"
#include "api/cuda_voxel_kind.h"
#include "core/frame.h"
#include "cpu/cpu_renderer.h"
#include "cuda/cuda_renderer.h"
#include "model/frame_setup.h"
#include "render_modes.h"
#include "render_scene.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/image_metrics.h"

namespace volcast::gputest {

#define VOLCAST_REQUIRE_GPU()                                                          \
  if (volcast::cudaDeviceCount() == 0) {                                               \
    GTEST_SKIP() << "no CUDA device (or no driver) on this machine: GPU test not run"; \
  }

// The real datasets: VOLCAST_DATA_DIR overrides the compiled-in ../shared/data (the GPU machine
// gets a copy of the few files these tests read).
inline std::string dataDir() {
  const char* env = std::getenv("VOLCAST_DATA_DIR");
  return env && *env ? std::string(env) : std::string(VOLCAST_SHARED_DATA);
}

#define VOLCAST_REQUIRE_GPU_DATASET(var, relative)                                           \
  const std::string var = volcast::gputest::dataDir() + "/" + (relative);                    \
  if (!std::filesystem::exists(volcast::gputest::dataDir())) {                               \
    GTEST_SKIP() << "data folder " << volcast::gputest::dataDir() << " is absent; skipping " \
                 << (relative);                                                              \
  }                                                                                          \
  ASSERT_TRUE(std::filesystem::exists(var)) << "dataset missing: " << var

// vtk-data/headsq: 93 raw little-endian int16 slices of 64 x 64 (quarter.1 .. quarter.93).
inline Volume loadHeadsq(const std::string& dir) {
  Volume v = Volume::allocate({64, 64, 93}, VoxelType::I16, dir);
  const size_t slice = 64 * 64 * 2;
  for (int z = 0; z < 93; ++z) {
    const std::string path = dir + "/quarter." + std::to_string(z + 1);
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(v.mutableData()) + slice * z, std::streamsize(slice));
    if (!in) throwBadInput(path, "slice", std::to_string(slice) + " bytes", "a short read");
  }
  v.spacing = {3.2f, 3.2f, 1.5f};
  v.source = dir;
  return v;
}

// vtk-data/carotid.vtk: legacy VTK, big-endian float SCALARS right after "LOOKUP_TABLE default".
inline Volume loadCarotidScalars(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string buf(4096, '\0');
  in.read(buf.data(), std::streamsize(buf.size()));
  const std::string key = "LOOKUP_TABLE default\n";
  const size_t at = buf.find(key);
  if (at == std::string::npos) throwBadInput(path, "header", key, "not found");
  Volume v = Volume::allocate({76, 49, 45}, VoxelType::F32, path);
  in.clear();
  in.seekg(std::streamoff(at + key.size()));
  in.read(reinterpret_cast<char*>(v.mutableData()), std::streamsize(v.byteSize()));
  if (!in) throwBadInput(path, "scalars", std::to_string(v.byteSize()) + " bytes", "short read");
  auto* b = reinterpret_cast<unsigned char*>(v.mutableData());
  for (uint64_t i = 0; i < v.voxelCount(); ++i) {
    std::swap(b[i * 4], b[i * 4 + 3]);
    std::swap(b[i * 4 + 1], b[i * 4 + 2]);
  }
  v.source = path;
  return v;
}

using Scene = testing::RenderScene;

// f() must throw volcast::Error of `kind` with a message that names each of `texts`; returns the
// message ("" when nothing was thrown).
template <class F>
std::string expectErrorNamingAll(F&& f, ErrorKind kind, std::initializer_list<const char*> texts) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind);
    const std::string m = e.what();
    for (const char* text : texts)
      EXPECT_NE(m.find(text), std::string::npos) << m;
    return m;
  }
  ADD_FAILURE() << "expected an error naming " << *texts.begin();
  return "";
}

template <class F>
void expectErrorNaming(F&& f, ErrorKind kind, const std::string& text) {
  expectErrorNamingAll(std::forward<F>(f), kind, {text.c_str()});
}

// Cameras: outside (perspective), oblique orthographic, axis-aligned (rays parallel to faces),
// and one inside the volume looking out.
inline std::vector<std::pair<std::string, Camera>> testCameras(const Volume& v) {
  const Dims d = v.dims();
  const float sx = v.spacing[0], sy = v.spacing[1], sz = v.spacing[2];
  const std::array<float, 3> inside{v.origin[0] + 0.42f * float(d.x - 1) * sx,
                                    v.origin[1] + 0.55f * float(d.y - 1) * sy,
                                    v.origin[2] + 0.47f * float(d.z - 1) * sz};
  const std::array<float, 3> ahead{v.origin[0] + 1.0f * float(d.x - 1) * sx,
                                   v.origin[1] + 0.15f * float(d.y - 1) * sy,
                                   v.origin[2] + 0.8f * float(d.z - 1) * sz};
  return {{"orbit30_20", Camera::orbit(v, 30, 20)},
          {"ortho-120_60", Camera::orbit(v, -120, 60, 1.3f, Projection::Orthographic)},
          {"axis0_0", Camera::orbit(v, 0, 0, 1.1f)},
          {"inside", Camera::lookAt(inside, ahead, {0, 0, 1}, 70.0f)}};
}

using testing::kModes;
using testing::ModeCase;

// The first `modes` of kModes, each with every test camera, named name/mode/camera;
// isosurfaces at 45 % of the TF's window.
inline std::vector<Scene> scenesOf(const std::string& name, std::shared_ptr<Volume> v,
                                   const TransferFunction& tf, int width, int height,
                                   size_t modes) {
  std::vector<Scene> out;
  for (size_t i = 0; i < std::min(modes, std::size(kModes)); ++i) {
    const ModeCase& m = kModes[i];
    for (const auto& [camName, cam] : testCameras(*v)) {
      Scene s;
      s.name = name + "/" + m.name + "/" + camName;
      s.volume = v;
      s.camera = cam;
      s.tf = tf;
      s.options.width = width;
      s.options.height = height;
      s.options.mode = m.mode;
      s.options.shading = m.shading;
      if (m.mode == RenderMode::Iso) {
        const auto [lo, hi] = tf.resolveWindow(*v);
        s.options.isoValue = lo + 0.45f * (hi - lo);
      }
      out.push_back(s);
    }
  }
  return out;
}

inline Image renderCpu(const Scene& s, const core::WorklistView* wl = nullptr) {
  const core::FrameParams f = makeFrameParams(*s.volume, s.camera, s.tf, s.options);
  const std::vector<core::Vec4> table = bakeTransferTable(s.tf, s.options);
  Image img(s.options.width, s.options.height);
  cpu::renderFrame(*s.volume, f, table.data(), int(table.size()), wl, img.data(), 0);
  return img;
}

// One FrameRenderer per process; uploads a volume when it changes.
class Gpu {
 public:
  static Gpu& instance() {
    static Gpu g;
    return g;
  }
  cuda::FrameRenderer& renderer() { return *r_; }
  void use(const std::shared_ptr<Volume>& v) {
    if (v.get() == current_) return;
    cuda::VolumeUpload up;
    up.data = v->data();
    up.dims = {int(v->dims().x), int(v->dims().y), int(v->dims().z)};
    up.type = cudaVoxelKind(v->type());
    up.sampleScale = sampleScale(v->type());
    up.what = v->source;
    r_->setVolume(up);
    current_ = v.get();
    keep_ = v;
  }
  Image render(const Scene& s, const cuda::KernelOptions& k,
               const cuda::WorklistInput* wl = nullptr, cuda::FrameResult* result = nullptr) {
    use(s.volume);
    const core::FrameParams f = makeFrameParams(*s.volume, s.camera, s.tf, s.options);
    const std::vector<core::Vec4> table = bakeTransferTable(s.tf, s.options);
    Image img(s.options.width, s.options.height);
    const cuda::FrameResult r = r_->render(f, table.data(), int(table.size()), wl, k, img.data());
    if (result) *result = r;
    return img;
  }

 private:
  Gpu() : r_(std::make_unique<cuda::FrameRenderer>(0)) {}
  std::unique_ptr<cuda::FrameRenderer> r_;
  const Volume* current_ = nullptr;
  std::shared_ptr<Volume> keep_;
};

// 8-bit comparison as written to PNG (straight alpha, sRGB colour), plus linear PSNR.
struct Diff8 {
  int maxAbs = 0;           // in 1/255 steps, over all channels
  double fractionOver = 0;  // pixels with any channel more than `limit` steps apart
  double psnr = 0;          // linear, peak 1
  double maxLinear = 0;
  long differing = 0;  // pixels with any linear channel differing by more than 1e-6
};

inline int to8(float v, float a, int c) {
  if (c < 3) v = a > 0.0f ? v / a : 0.0f;
  if (c < 3) v = linearToSrgb(v);
  return int(std::lround(std::fmin(std::fmax(v, 0.0f), 1.0f) * 255.0f));
}

inline Diff8 compare8(const Image& a, const Image& b, int limit = 2) {
  Diff8 d;
  const testing::ImageDiff lin = testing::compareImages(a, b);
  d.psnr = lin.psnr;
  d.maxLinear = lin.maxAbs;
  d.differing = lin.differing;
  long over = 0;
  const size_t pixels = size_t(a.width()) * a.height();
  for (size_t p = 0; p < pixels; ++p) {
    const float* pa = a.data() + p * 4;
    const float* pb = b.data() + p * 4;
    int m = 0;
    for (int c = 0; c < 4; ++c)
      m = std::max(m, std::abs(to8(pa[c], pa[3], c) - to8(pb[c], pb[3], c)));
    d.maxAbs = std::max(d.maxAbs, m);
    over += m > limit ? 1 : 0;
  }
  d.fractionOver = double(over) / double(pixels);
  return d;
}

inline bool allFinite(const Image& img) {
  for (size_t i = 0; i < img.floatCount(); ++i) {
    if (!std::isfinite(img.data()[i])) return false;
  }
  return true;
}

// The texture path against a reference: a line for the log ("LABEL texture NAME psnr ...", the
// name padded to `width`), then PSNR and the share of 8-bit codes off by more than 2 within the
// texture filter's tolerance (looser for isosurfaces, whose hits move with the filter).
inline void expectTextureParity(const char* label, int width, const Scene& s,
                                const Image& reference, const Image& gpu) {
  const Diff8 d = compare8(reference, gpu);
  std::printf("%s texture %-*s psnr %6.1f max8 %3d over2 %.4f maxLin %.5f\n", label, width,
              s.name.c_str(), d.psnr, d.maxAbs, d.fractionOver, d.maxLinear);
  ASSERT_TRUE(allFinite(gpu)) << s.name;
  if (s.options.mode == RenderMode::Iso) {
    EXPECT_GE(d.psnr, 30.0) << s.name;
    EXPECT_LE(d.fractionOver, 0.03) << s.name;
  } else {
    EXPECT_GE(d.psnr, 50.0) << s.name;
    EXPECT_LE(d.fractionOver, 0.005) << s.name;
  }
}

// Work lists built by hand in the core/worklist.h layout: for each region, the hull of its
// pixels' box intervals, cut at random points into `pieces` segments; with gapFraction > 0 a
// random part of each cut is left out (a list that skips samples: CPU and GPU must still agree).
struct HandWorklist {
  std::vector<uint32_t> regionBegin;
  std::vector<core::RaySegment> segments;
  core::WorklistView view() const { return {regionBegin.data(), segments.data(), 0}; }
  cuda::WorklistInput input() const { return {view(), regionBegin.size() - 1, segments.size()}; }
};

inline HandWorklist buildHandWorklist(const core::FrameParams& f, int pieces, float gapFraction,
                                      uint32_t seed, float emptyRegionFraction = 0.0f) {
  const core::TileGeometry& g = f.tiles;
  const int regions = g.tileCount() * g.regionsPerTile();
  std::vector<float> lo(size_t(regions), 3.0e38f), hi(size_t(regions), -3.0e38f);
  for (int y = 0; y < g.imageHeight; ++y) {
    for (int x = 0; x < g.imageWidth; ++x) {
      const core::PixelRay r = core::setupPixelRay(f, x, y);
      if (core::isEmpty(r.box)) continue;
      const int reg = g.regionOf(x, y);
      lo[size_t(reg)] = std::min(lo[size_t(reg)], r.box.t0);
      hi[size_t(reg)] = std::max(hi[size_t(reg)], r.box.t1);
    }
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  HandWorklist w;
  w.regionBegin.push_back(0);
  for (int reg = 0; reg < regions; ++reg) {
    const bool empty = u(rng) < emptyRegionFraction;
    if (!empty && lo[size_t(reg)] <= hi[size_t(reg)]) {
      // Pad by a step so the hull of a region covers every pixel's first and last sample.
      const float a = lo[size_t(reg)] - f.march.dt, b = hi[size_t(reg)] + f.march.dt;
      std::vector<float> cuts{a, b};
      for (int i = 1; i < pieces; ++i)
        cuts.push_back(a + (b - a) * u(rng));
      std::sort(cuts.begin(), cuts.end());
      for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        float t0 = cuts[i], t1 = cuts[i + 1];
        if (gapFraction > 0 && i % 2 == 1) t0 += (t1 - t0) * gapFraction * u(rng);
        w.segments.push_back({t0, t1});
      }
    }
    w.regionBegin.push_back(uint32_t(w.segments.size()));
  }
  return w;
}

}  // namespace volcast::gputest
