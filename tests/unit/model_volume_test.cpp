// Volume and RenderOptions: refusals before allocating, value ranges, NaN/Inf handling, limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "test_seed.h"
#include "volcast/error.h"
#include "volcast/render_options.h"
#include "volcast/volume.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

// The message of the Error that f throws (fails when it throws none or another kind).
template <class F>
std::string errorOf(F&& f, ErrorKind kind) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(int(e.kind()), int(kind)) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no volcast::Error was thrown";
  return "";
}

bool contains(const std::string& s, const std::string& w) {
  return s.find(w) != std::string::npos;
}

TEST(ModelVolume, ZeroOrNegativeDimsAreRefused) {
  for (Dims d : {Dims{0, 4, 4}, Dims{4, 0, 4}, Dims{4, 4, 0}, Dims{-1, 4, 4}}) {
    const std::string m =
        errorOf([&] { Volume::allocate(d, VoxelType::U8, "vol.raw"); }, ErrorKind::BadInput);
    EXPECT_TRUE(contains(m, "vol.raw: dimensions: expected three positive sizes")) << m;
  }
}

TEST(ModelVolume, OverflowingOrHugeDimsAreRefusedBeforeAllocating) {
  // 2^21 * 2^21 * 2^22 * 4 bytes = 2^66: overflows 64-bit arithmetic.
  const Dims overflow{int64_t(1) << 21, int64_t(1) << 21, int64_t(1) << 22};
  std::string m =
      errorOf([&] { Volume::allocate(overflow, VoxelType::F32, "big"); }, ErrorKind::BadInput);
  EXPECT_TRUE(contains(m, "big: dimensions: expected at most")) << m;
  EXPECT_TRUE(contains(m, "2097152x2097152x4194304")) << m;
  // Larger than this machine's memory (default ceiling), or than an explicit one.
  const uint64_t mem = physicalMemoryBytes();
  const int64_t side = int64_t(std::cbrt(double(mem))) + 64;
  m = errorOf(
      [&] {
        Volume::allocate({side, side, side}, VoxelType::U8, "ram");
      },
      ErrorKind::BadInput);
  EXPECT_TRUE(contains(m, std::to_string(mem))) << m;
  m = errorOf(
      [&] {
        Volume::allocate({100, 100, 100}, VoxelType::U16, "cap", 1999999);
      },
      ErrorKind::BadInput);
  EXPECT_TRUE(contains(m, "at most 1999999 bytes")) << m;
  EXPECT_TRUE(contains(m, "2000000 bytes")) << m;
  // One axis beyond the 32-bit index range.
  m = errorOf(
      [&] {
        Volume::allocate({int64_t(1) << 31, 1, 1}, VoxelType::U8, "axis");
      },
      ErrorKind::BadInput);
  EXPECT_TRUE(contains(m, "below 2^31")) << m;
  // And a sane one just under a cap works.
  EXPECT_EQ(Volume::allocate({100, 100, 100}, VoxelType::U16, "ok", 2000000).byteSize(), 2000000u);
}

// allocate zeroes even memory the allocator hands back dirty (32 KiB: under malloc's mmap
// threshold, so the freed block is reused); allocateForOverwrite refuses what allocate refuses.
TEST(ModelVolume, AllocateZeroesAndAllocateForOverwriteRefusesTheSame) {
  for (int round = 0; round < 4; ++round) {
    {
      Volume dirty = Volume::allocateForOverwrite({32, 32, 32}, VoxelType::U8, "dirty");
      std::memset(dirty.mutableData(), 0xAB, dirty.byteSize());
    }
    const Volume v = Volume::allocate({32, 32, 32}, VoxelType::U8, "clean");
    const auto* p = v.as<uint8_t>();
    EXPECT_TRUE(std::all_of(p, p + v.voxelCount(), [](uint8_t x) { return x == 0; }));
  }
  std::string m = errorOf(
      [&] {
        Volume::allocateForOverwrite({0, 4, 4}, VoxelType::U8, "part");
      },
      ErrorKind::BadInput);
  EXPECT_TRUE(contains(m, "part: dimensions: expected three positive sizes")) << m;
  m = errorOf(
      [&] {
        Volume::allocateForOverwrite({100, 100, 100}, VoxelType::U16, "cap", 1999999);
      },
      ErrorKind::BadInput);
  EXPECT_TRUE(contains(m, "at most 1999999 bytes")) << m;
}

TEST(ModelVolume, ValueRangeIgnoresNonFiniteValuesAndReplaceCountsThem) {
  Volume v = testing::randomVolume({8, 7, 6}, VoxelType::F32, 99, -3.0, 5.0);
  float* p = v.mutableAs<float>();
  p[3] = std::numeric_limits<float>::quiet_NaN();
  p[40] = INFINITY;
  p[41] = -INFINITY;
  // The range is that of the finite voxels.
  float lo2 = INFINITY, hi2 = -INFINITY;
  for (uint64_t i = 0; i < v.voxelCount(); ++i) {
    if (std::isfinite(p[i])) lo2 = std::min(lo2, p[i]), hi2 = std::max(hi2, p[i]);
  }
  EXPECT_EQ(v.valueRange().min, double(lo2));
  EXPECT_EQ(v.valueRange().max, double(hi2));
  EXPECT_EQ(v.replaceNonFinite(), 3u);
  EXPECT_EQ(p[3], lo2);
  EXPECT_EQ(p[40], lo2);
  EXPECT_EQ(v.replaceNonFinite(), 0u);
}

// The float range runs in 16 lanes: sizes around multiples of 16 (the tail), the extremes and the
// NaN/Inf anywhere (the tail included), FLT_MAX kept, and a volume with no finite value.
TEST(ModelVolume, FloatRangesAreExactWhereverTheExtremesAndNonFiniteValuesFall) {
  const uint32_t seed = testing::testSeed();
  std::mt19937 rng(seed);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (int64_t nx : {1, 15, 16, 17, 33, 100}) {
    for (int trial = 0; trial < 20; ++trial) {
      Volume v = testing::randomVolume({nx, 3, 1}, VoxelType::F32, rng(), -3.0, 5.0);
      float* p = v.mutableAs<float>();
      const auto n = uint32_t(v.voxelCount());
      p[rng() % n] = kNaN;
      p[rng() % n] = (rng() & 1) ? INFINITY : -INFINITY;
      if (trial % 4 == 0) p[rng() % n] = std::numeric_limits<float>::max();
      if (trial % 4 == 1) p[rng() % n] = -std::numeric_limits<float>::max();
      float lo = INFINITY, hi = -INFINITY;
      for (uint32_t i = 0; i < n; ++i) {
        if (std::isfinite(p[i])) lo = std::min(lo, p[i]), hi = std::max(hi, p[i]);
      }
      const ValueRange r = v.valueRange();
      if (!(lo <= hi)) lo = hi = 0;  // every voxel NaN/Inf (nx 1)
      EXPECT_EQ(r.min, double(lo)) << "seed " << seed << " nx " << nx << " trial " << trial;
      EXPECT_EQ(r.max, double(hi)) << "seed " << seed << " nx " << nx << " trial " << trial;
    }
  }
  Volume none = Volume::allocate({5, 4, 1}, VoxelType::F32);
  std::fill_n(none.mutableAs<float>(), 20, kNaN);
  EXPECT_EQ(none.valueRange().min, 0.0);
  EXPECT_EQ(none.valueRange().max, 0.0);
}

TEST(ModelVolume, IntegerVolumesHaveExactRangesAndScales) {
  Volume v = testing::randomVolume({9, 9, 9}, VoxelType::I16, 5, -2000, 3000);
  const int16_t* p = v.as<int16_t>();
  int lo = 1 << 20, hi = -(1 << 20);
  for (uint64_t i = 0; i < v.voxelCount(); ++i)
    lo = std::min(lo, int(p[i])), hi = std::max(hi, int(p[i]));
  EXPECT_EQ(v.valueRange().min, lo);
  EXPECT_EQ(v.valueRange().max, hi);
  EXPECT_EQ(v.replaceNonFinite(), 0u);
  EXPECT_FLOAT_EQ(sampleScale(VoxelType::U8), 1.0f / 255.0f);
  EXPECT_FLOAT_EQ(sampleScale(VoxelType::U16), 1.0f / 65535.0f);
  EXPECT_FLOAT_EQ(sampleScale(VoxelType::I16), 1.0f / 32767.0f);
  EXPECT_FLOAT_EQ(sampleScale(VoxelType::F32), 1.0f);
  EXPECT_EQ(parseVoxelType("u16"), VoxelType::U16);
  EXPECT_EQ(parseVoxelType("float32"), VoxelType::F32);
  EXPECT_FALSE(parseVoxelType("u32"));
}

TEST(ModelRenderOptions, ImageSizesOutsideOneTo16384AreRefused) {
  RenderOptions o;
  for (auto [w, h] : {std::pair{0, 10}, {10, 0}, {16385, 10}, {10, 16385}, {-4, 4}}) {
    o.width = w;
    o.height = h;
    const std::string m = errorOf([&] { o.validate(); }, ErrorKind::Usage);
    EXPECT_TRUE(contains(m, "1..16384")) << m;
  }
  o.width = 16384;
  o.height = 1;
  EXPECT_NO_THROW(o.validate());
}

TEST(ModelRenderOptions, OtherOutOfRangeOptionsNameTheirField) {
  auto refuse = [](auto change, const char* field) {
    RenderOptions o;
    change(o);
    const std::string m = errorOf([&] { o.validate(); }, ErrorKind::Usage);
    EXPECT_TRUE(contains(m, field)) << m;
  };
  refuse([](RenderOptions& o) { o.stepVoxels = 0; }, "step");
  refuse([](RenderOptions& o) { o.stepVoxels = std::nanf(""); }, "step");
  refuse([](RenderOptions& o) { o.terminationAlpha = 0; }, "termination");
  refuse([](RenderOptions& o) { o.terminationAlpha = 1.5f; }, "termination");
  refuse([](RenderOptions& o) { o.background = {0, 0, 2, 1}; }, "background");
  refuse([](RenderOptions& o) { o.threads = -1; }, "threads");
  refuse([](RenderOptions& o) { o.isoValue = INFINITY; }, "iso");
  refuse([](RenderOptions& o) { o.tableSize = 1; }, "table size");
  refuse([](RenderOptions& o) { o.ambient = -0.5f; }, "ambient");
  refuse([](RenderOptions& o) { o.specular = std::nanf(""); }, "specular");
  refuse([](RenderOptions& o) { o.lightDirection = std::array<float, 3>{0, 0, 0}; }, "light");
}

}  // namespace
}  // namespace volcast
