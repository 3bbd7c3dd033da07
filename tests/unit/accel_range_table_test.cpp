// The opacity range table against brute force over the interpolated table lookup the renderer
// does: never "empty" where a value of the range is visible (DVR: opacity > 0; MIP: visible at or
// below the range's max; iso: the range holds the iso value), and no looser than one entry.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "accel/opacity_range_cache.h"
#include "accel/opacity_range_table.h"
#include "accel_test_scenes.h"
#include "model/frame_setup.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using accel::NodeRange;
using accel::OpacityRangeTable;

struct TableSetup {
  std::vector<core::Vec4> table;
  core::MarchParams march;
  OpacityRangeTable ranges;

  core::Vec4 classify(float v) const {
    return core::lookupTable(table.data(), int(table.size()),
                             core::normalizeScalar(v, march.windowLo, march.windowInvWidth));
  }
  bool visible(float v) const {
    const core::Vec4 c = classify(v);
    return march.mode == core::Mode::Mip ? (c.x != 0 || c.y != 0 || c.z != 0 || c.w != 0) : c.w > 0;
  }
  float windowHi() const { return march.windowLo + 1.0f / march.windowInvWidth; }
  // Visibility at a window position s (clamped like the renderer's lookup).
  bool visibleAtS(float sPos) const {
    const core::Vec4 c = core::lookupTable(table.data(), int(table.size()), sPos);
    return march.mode == core::Mode::Mip ? (c.x != 0 || c.y != 0 || c.z != 0 || c.w != 0) : c.w > 0;
  }
  float sOf(float v) const {
    return core::normalizeScalar(v, march.windowLo, march.windowInvWidth);
  }
  // Some window position within 1.5 entries of [s(lo), s(hi)] is visible.
  bool visibleNear(float lo, float hi) const {
    const float slack = 1.5f / float(table.size() - 1);
    const float a = std::max(0.0f, sOf(lo) - slack), b = std::min(1.0f, sOf(hi) + slack);
    for (int i = 0; i <= 4000; ++i) {
      if (visibleAtS(a + (b - a) * float(i) / 4000.0f)) return true;
    }
    return false;
  }
};

TableSetup makeSetup(std::mt19937& rng, const Volume& v, RenderMode mode, int tableSize) {
  RenderOptions o;
  o.mode = mode;
  o.tableSize = tableSize;
  const TransferFunction tf = testing::randomTf(rng, rng() % 2 == 0, v);
  const ValueRange r = v.valueRange();
  o.isoValue = float(r.min + (r.max - r.min) * double(rng() % 1000) / 1000.0);
  TableSetup s;
  s.table = bakeTransferTable(tf, o);
  s.march = makeFrameParams(v, Camera::orbit(v, 0, 0), tf, o).march;
  const float magnitude =
      float(std::max(std::fabs(r.min), std::fabs(r.max))) * sampleScale(v.type());
  s.ranges = OpacityRangeTable::build(s.table.data(), tableSize, s.march, magnitude);
  return s;
}

// Values sampled densely over [lo, hi], both ends included.
template <class F>
bool anyOf(float lo, float hi, int steps, F&& f) {
  for (int i = 0; i <= steps; ++i) {
    if (f(lo + (hi - lo) * float(i) / float(steps))) return true;
  }
  return false;
}

// The answer the table must give, from its definition: the entries a widened range reaches.
bool definedNeeded(const TableSetup& s, NodeRange r) {
  const OpacityRangeTable& t = s.ranges;
  const float e = t.epsilon();
  if (s.march.mode == core::Mode::Iso) {
    return r.lo - e <= s.march.isoValue && s.march.isoValue <= r.hi + e;
  }
  const int a = t.entryLo(r.lo - e), b = t.entryHi(r.hi + e);
  if (s.march.mode == core::Mode::Mip) return b >= t.firstVisible();
  for (int i = a; i <= b; ++i) {
    if (s.table[size_t(i)].w > 0) return true;
  }
  return false;
}

TEST(OpacityRangeTable, MatchesBruteForceForRandomTfsRangesAndModes) {
  std::mt19937 rng(99);
  const Volume u16 = testing::randomVolume({8, 8, 8}, VoxelType::U16, 4, 0, 65535);
  const Volume f32 = testing::randomVolume({8, 8, 8}, VoxelType::F32, 4, -50, 300);
  int neededSeen = 0, emptySeen = 0, fullSeen = 0, thresholdSeen = 0, prefixSeen = 0;
  for (int trial = 0; trial < 160; ++trial) {
    const RenderMode mode = testing::randomMode(rng);
    const int sizes[] = {2, 7, 256, 1024};
    const TableSetup s = makeSetup(rng, trial % 2 ? f32 : u16, mode, sizes[rng() % 4]);
    thresholdSeen += s.ranges.usesThresholds();
    prefixSeen += !s.ranges.usesThresholds();
    const float wlo = s.march.windowLo, whi = s.windowHi(), w = whi - wlo;
    std::uniform_real_distribution<float> u(wlo - 0.2f * w, whi + 0.2f * w);
    for (int q = 0; q < 150; ++q) {
      float lo = u(rng), hi = u(rng);
      if (lo > hi) std::swap(lo, hi);
      if (q % 10 == 0) hi = lo;  // single values
      const NodeRange r{lo, hi};
      const bool needed = s.ranges.needed(r), full = s.ranges.fullyNeeded(r);
      // Thresholds and prefix counts both give exactly the defined answer.
      ASSERT_EQ(needed, definedNeeded(s, r)) << "trial " << trial << " " << lo << ".." << hi;
      neededSeen += needed;
      emptySeen += !needed;
      fullSeen += full;
      SCOPED_TRACE("trial " + std::to_string(trial) + " range " + std::to_string(lo) + ".." +
                   std::to_string(hi));
      if (mode == RenderMode::Dvr) {
        // Conservative: a visible value in the range means "needed".
        if (anyOf(lo, hi, 400, [&](float v) { return s.visible(v); })) {
          ASSERT_TRUE(needed);
        }
        // Tight: "needed" means a visible value within 1.5 entries of the range.
        if (needed) {
          ASSERT_TRUE(s.visibleNear(lo, hi));
        }
        if (full) {
          ASSERT_FALSE(anyOf(lo, hi, 400, [&](float v) { return !s.visible(v); }));
        }
      } else if (mode == RenderMode::Mip) {
        // Not needed: nothing at or below hi is visible (the range can never hold the visible
        // maximum of a ray).
        const float below = std::min(lo, wlo - 0.1f * w);
        if (!needed) {
          ASSERT_FALSE(anyOf(below, hi, 2000, [&](float v) { return s.visible(v); }));
        } else {
          ASSERT_TRUE(s.visibleNear(below, hi));
        }
        if (full) {
          ASSERT_TRUE(s.visibleNear(below, lo));
        }
      } else {
        const float iso = s.march.isoValue;
        if (lo <= iso && iso <= hi) {
          ASSERT_TRUE(needed);
        }
        const float tol = 2.0f * s.ranges.epsilon();
        if (iso < lo - tol || iso > hi + tol) {
          ASSERT_FALSE(needed);
        }
        ASSERT_FALSE(full);
      }
      // Sub-ranges of a fully needed range are needed.
      if (full) {
        for (int k = 0; k < 5; ++k) {
          std::uniform_real_distribution<float> sub(lo, hi);
          float a = sub(rng), b = sub(rng);
          if (a > b) std::swap(a, b);
          ASSERT_TRUE(s.ranges.needed(NodeRange{a, b}));
        }
      }
    }
  }
  // The random cases exercised every answer.
  EXPECT_GT(neededSeen, 1000);
  EXPECT_GT(emptySeen, 500);
  EXPECT_GT(fullSeen, 200);
  EXPECT_GT(thresholdSeen, 20);
  EXPECT_GE(prefixSeen, 3);
}

TEST(OpacityRangeTable, ClearTfIsEmptyEverywhereAndOpaqueTfIsFull) {
  const Volume vol = testing::randomVolume({4, 4, 4}, VoxelType::U8, 1);
  RenderOptions o;
  const TransferFunction clear({{0, 1, 1, 1, 0}, {1, 1, 1, 1, 0}}, std::pair{0.f, 255.f});
  const TransferFunction solid({{0, 1, 1, 1, 0.5f}, {1, 1, 1, 1, 0.5f}}, std::pair{0.f, 255.f});
  for (RenderMode mode : {RenderMode::Dvr, RenderMode::Mip}) {
    o.mode = mode;
    auto t = bakeTransferTable(clear, o);
    auto m = makeFrameParams(vol, Camera::orbit(vol, 0, 0), clear, o).march;
    const auto c = OpacityRangeTable::build(t.data(), int(t.size()), m);
    EXPECT_FALSE(c.needed({-1e30f, 1e30f}));
    EXPECT_EQ(c.firstVisible(), int(t.size()));
    t = bakeTransferTable(solid, o);
    const auto s = OpacityRangeTable::build(t.data(), int(t.size()), m);
    EXPECT_TRUE(s.fullyNeeded({0.3f, 0.4f}));
    EXPECT_TRUE(s.needed({-5.0f, -4.0f}));  // below the window clamps to entry 0, visible
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_TRUE(s.needed({-inf, inf}));  // leaves holding NaN
  }
}

TEST(OpacityRangeTable, RefusesATooSmallTable) {
  core::Vec4 one{};
  EXPECT_THROW(OpacityRangeTable::build(&one, 1, core::MarchParams{}), Error);
}

// The cache the backends keep between frames: the same TF and lookup give the same table, a TF
// edit, a new iso value or an invalidation give the fresh one (never a stale answer).
TEST(OpacityRangeCache, FollowsEveryTfAndLookupChange) {
  const Volume vol = testing::randomVolume({4, 4, 4}, VoxelType::U8, 2);
  RenderOptions o;
  const TransferFunction clear({{0, 1, 1, 1, 0}, {1, 1, 1, 1, 0}}, std::pair{0.f, 255.f});
  const TransferFunction solid({{0, 1, 1, 1, 0.5f}, {1, 1, 1, 1, 0.5f}}, std::pair{0.f, 255.f});
  const auto m = makeFrameParams(vol, Camera::orbit(vol, 0, 0), clear, o).march;
  accel::OpacityRangeCache cache;
  const auto tClear = bakeTransferTable(clear, o), tSolid = bakeTransferTable(solid, o);
  EXPECT_FALSE(cache.get(tClear, m, 255).needed({0.f, 1.f}));
  const OpacityRangeTable* first = &cache.get(tClear, m, 255);
  EXPECT_EQ(first, &cache.get(tClear, m, 255));
  EXPECT_TRUE(cache.get(tSolid, m, 255).needed({0.f, 1.f}));   // TF edit
  EXPECT_FALSE(cache.get(tClear, m, 255).needed({0.f, 1.f}));  // and back
  auto iso = m;
  iso.mode = core::Mode::Iso;
  iso.isoValue = 0.5f;
  const bool isoAnswer = cache.get(tClear, iso, 255).needed({0.4f, 0.6f});
  EXPECT_EQ(
      isoAnswer,
      OpacityRangeTable::build(tClear.data(), int(tClear.size()), iso, 255).needed({0.4f, 0.6f}));
  cache.invalidate();
  EXPECT_FALSE(cache.get(tClear, m, 255).needed({0.f, 1.f}));
}

}  // namespace
}  // namespace volcast
