// The CPU fast path (SIMD packets, padded volume, per-packet skipping) against the reference
// (the scalar core march): max |difference| <= 1/255 per channel of the linear premultiplied
// image, on fresh random volumes of every voxel type (seed printed; VOLCAST_TEST_SEED repeats a
// run), random cameras, TFs, steps and jitter, in every mode; conservative skipping is exact
// against no skipping within the fast path; the image does not depend on the thread count.
// The golden scenes are compared in golden_image_test.cpp, the real datasets in
// cpu_fast_path_data_test.cpp.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "cpu/fast_renderer.h"
#include "cpu_fast_path_support.h"
#include "render_modes.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using testing::FastPathCase;

unsigned baseSeed() {
  static const unsigned seed = [] {
    const char* env = std::getenv("VOLCAST_TEST_SEED");
    const unsigned s = env ? unsigned(std::strtoul(env, nullptr, 10)) : std::random_device{}();
    std::printf("cpu fast path tests: seed %u (VOLCAST_TEST_SEED=%u repeats this run)\n", s, s);
    return s;
  }();
  return seed;
}

TransferFunction randomTf(std::mt19937& rng, bool opaque) {
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<ControlPoint> pts;
  const int n = 2 + int(rng() % 5);
  for (int i = 0; i < n; ++i) {
    const float x = n == 1 ? 0.5f : float(i) / float(n - 1);
    const float a = i == 0 ? 0.0f : (opaque ? u(rng) : 0.2f * u(rng));
    pts.push_back({x, u(rng), u(rng), u(rng), a});
  }
  return TransferFunction(pts);
}

Volume randomVolumeOf(VoxelType type, std::mt19937& rng) {
  const Dims d{int64_t(9 + rng() % 30), int64_t(9 + rng() % 30), int64_t(9 + rng() % 30)};
  const unsigned seed = unsigned(rng());
  switch (type) {
    case VoxelType::U8:
      return rng() % 2 ? testing::randomVolume(d, type, seed, 0, 255)
                       : testing::sparseBlobs(int(d.x), 6, seed);
    case VoxelType::U16:
      return testing::randomVolume(d, type, seed, 0, 65535);
    case VoxelType::I16:
      return testing::randomVolume(d, type, seed, -32768, 32767);
    case VoxelType::F32:
      return testing::randomVolume(d, type, seed, -1.5, 3.0);
  }
  return {};
}

FastPathCase randomCase(VoxelType type, RenderMode mode, bool shaded, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  FastPathCase c;
  c.volume = std::make_shared<Volume>(randomVolumeOf(type, rng));
  if (rng() % 3 == 0) c.volume->spacing = {0.5f + u(rng), 0.5f + u(rng), 0.5f + 2 * u(rng)};
  const float dist = rng() % 5 == 0 ? 0.35f : 0.6f + u(rng);  // sometimes inside the volume
  c.camera = Camera::orbit(*c.volume, 360 * u(rng), 160 * u(rng) - 80, dist,
                           rng() % 4 == 0 ? Projection::Orthographic : Projection::Perspective,
                           20 + 40 * u(rng));
  c.tf = randomTf(rng, mode != RenderMode::Dvr || rng() % 2);
  c.options.width = 40 + int(rng() % 20);
  c.options.height = 30 + int(rng() % 20);
  c.options.mode = mode;
  c.options.shading = shaded;
  const float steps[] = {0.3f, 0.5f, 1.0f, 1.7f};
  c.options.stepVoxels = steps[rng() % 4];
  c.options.jitter = rng() % 2;
  c.options.jitterSeed = unsigned(rng());
  c.options.regionSize = 1 + int(rng() % 8);
  c.options.terminationAlpha = rng() % 3 ? 0.99f : 1.0f;
  const auto [lo, hi] = c.tf.resolveWindow(*c.volume);
  c.options.isoValue = lo + (0.2f + 0.6f * u(rng)) * (hi - lo);
  const float shininess[] = {32.0f, 7.0f, 12.5f, 100.3f};  // whole (squaring) and not (exp/log)
  c.options.shininess = shininess[rng() % 4];
  if (rng() % 4 == 0) c.options.lightDirection = std::array<float, 3>{u(rng), u(rng), -u(rng)};
  return c;
}

using testing::ModeCase;
constexpr auto kModes = testing::kFourModes;
constexpr VoxelType kTypes[] = {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32};

TEST(CpuFastPath, MatchesTheReferenceOnRandomVolumesOfEveryTypeAndMode) {
  std::mt19937 rng(baseSeed());
  for (VoxelType type : kTypes) {
    for (const ModeCase& m : kModes) {
      for (int rep = 0; rep < 4; ++rep) {
        const FastPathCase c = randomCase(type, m.mode, m.shading, rng);
        SCOPED_TRACE(std::string(toString(type)) + " " + m.name + " case " + std::to_string(rep) +
                     " (seed " + std::to_string(baseSeed()) + ")");
        const EssMode ess = rep % 2 ? EssMode::Conservative : EssMode::None;
        testing::expectFastMatchesReference(c, ess);
      }
    }
  }
}

// Every SIMD target this CPU runs (AVX-512, AVX2, SSE4, the portable emulation, ...), not only
// the one the dispatch picks here.
TEST(CpuFastPath, EveryCompiledTargetMatchesTheReference) {
  std::mt19937 rng(baseSeed() + 4);
  const std::vector<int64_t> targets = cpu::packetTargets();
  ASSERT_FALSE(targets.empty());
  for (const int64_t target : targets) {
    const cpu::PacketKernel kernel = cpu::packetKernelFor(target);
    std::printf("target %s: %d lanes\n", kernel.target, kernel.lanes);
    cpu::setPacketKernelForTest(&kernel);
    for (VoxelType type : {VoxelType::U8, VoxelType::U16, VoxelType::F32}) {
      for (const ModeCase& m : kModes) {
        const FastPathCase c = randomCase(type, m.mode, m.shading, rng);
        SCOPED_TRACE(std::string(kernel.target) + " (" + std::to_string(kernel.lanes) + " lanes) " +
                     std::string(toString(type)) + " " + m.name);
        RenderStats s;
        testing::renderCase(c, CpuPath::Fast, EssMode::Conservative, 0, &s);
        EXPECT_EQ(s.cpuPath, std::string("fast (") + kernel.target + ")");
        testing::expectFastMatchesReference(c, EssMode::Conservative);
      }
    }
    cpu::setPacketKernelForTest(nullptr);
  }
}

TEST(CpuFastPath, CornerListsMatchTheReferenceWithTheSameLists) {
  std::mt19937 rng(baseSeed() + 1);
  for (const ModeCase& m : kModes) {
    FastPathCase c = randomCase(VoxelType::U8, m.mode, m.shading, rng);
    c.volume = std::make_shared<Volume>(testing::sparseBlobs(40, 5, unsigned(rng())));
    c.camera = Camera::orbit(*c.volume, 35, 25);
    SCOPED_TRACE(m.name);
    testing::expectFastMatchesReference(c, EssMode::Corners);
  }
}

TEST(CpuFastPath, ConservativeSkippingIsExactAgainstNone) {
  std::mt19937 rng(baseSeed() + 2);
  for (VoxelType type : kTypes) {
    for (const ModeCase& m : kModes) {
      FastPathCase c = randomCase(type, m.mode, m.shading, rng);
      // Sparse: blobs in an empty background (other types: the u8 blobs converted).
      const Volume blobs = testing::sparseBlobs(32 + int(rng() % 16), 5, unsigned(rng()));
      c.volume = std::make_shared<Volume>(testing::convertVoxels(blobs, type));
      c.tf = TransferFunction({{0, 0, 0, 0, 0},
                               {0.3f, 0.2f, 0.5f, 1, 0.0f},
                               {0.6f, 1, 0.8f, 0.2f, 0.6f},
                               {1, 1, 1, 1, 0.9f}});
      c.options.isoValue =
          c.tf.resolveWindow(*c.volume).first +
          0.5f * (c.tf.resolveWindow(*c.volume).second - c.tf.resolveWindow(*c.volume).first);
      SCOPED_TRACE(std::string(toString(type)) + " " + m.name);
      RenderStats skipStats;
      const Image none = testing::renderCase(c, CpuPath::Fast, EssMode::None, 0, nullptr);
      const Image skip =
          testing::renderCase(c, CpuPath::Fast, EssMode::Conservative, 0, &skipStats);
      testing::expectIdentical(skip, none);
      EXPECT_GT(skipStats.skippedFraction, 0.1) << "the scene should let the fast path skip";
    }
  }
}

TEST(CpuFastPath, TheImageDoesNotDependOnTheThreadCount) {
  std::mt19937 rng(baseSeed() + 3);
  for (const ModeCase& m : kModes) {
    const FastPathCase c = randomCase(VoxelType::U8, m.mode, m.shading, rng);
    SCOPED_TRACE(m.name);
    const Image one = testing::renderCase(c, CpuPath::Fast, EssMode::Conservative, 1, nullptr);
    for (int threads : {2, 7}) {
      testing::expectIdentical(
          testing::renderCase(c, CpuPath::Fast, EssMode::Conservative, threads, nullptr), one);
    }
  }
}

TEST(CpuFastPath, MatchesTheReferenceOnDegenerateVolumes) {
  std::mt19937 rng(baseSeed() + 5);
  for (const Dims d : {Dims{1, 17, 9}, Dims{13, 1, 1}, Dims{2, 2, 2}, Dims{1, 1, 1}}) {
    for (const ModeCase& m : kModes) {
      FastPathCase c = randomCase(VoxelType::U8, m.mode, m.shading, rng);
      c.volume = std::make_shared<Volume>(testing::randomVolume(d, VoxelType::U8, unsigned(rng())));
      c.camera = Camera::orbit(*c.volume, 40, 25);
      SCOPED_TRACE(std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) +
                   " " + m.name);
      testing::expectFastMatchesReference(c, EssMode::Conservative);
    }
  }
}

TEST(CpuFastPath, StatsNameThePathAndCountTheSkippedSamples) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(48, 4, 11));
  FastPathCase c{v, Camera::orbit(*v, 30, 20), TransferFunction::preset("phantom"), {}};
  c.options.width = c.options.height = 32;
  RenderStats fast, ref;
  testing::renderCase(c, CpuPath::Fast, EssMode::Conservative, 0, &fast);
  testing::renderCase(c, CpuPath::Reference, EssMode::Conservative, 0, &ref);
  EXPECT_EQ(fast.cpuPath.rfind("fast (", 0), 0u) << fast.cpuPath;
  EXPECT_EQ(ref.cpuPath, "reference");
  EXPECT_GT(fast.skippedFraction, 0.3);
  EXPECT_LT(fast.skippedFraction, 1.0);
  EXPECT_GT(fast.samples, 0u);
}

}  // namespace
}  // namespace volcast
