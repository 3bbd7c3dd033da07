// Brick request sets: the bricks' ranges are the octree's; the frustum test is conservative
// (every box a pixel ray hits passes); every brick a contributing sample lies in is requested;
// isosurfaces add the neighbours; the visibility key strictly increases along every ray, which
// is what makes front-to-back chunks never revisit a brick.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "accel/brick_plan.h"
#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel_test_scenes.h"
#include "core/brick_march.h"
#include "model/frame_setup.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using core::Int3;

core::BrickLayout layoutOf(const Volume& v, int shift, int apron = 1) {
  return core::makeBrickLayout({int(v.dims().x), int(v.dims().y), int(v.dims().z)}, shift, apron);
}

// The bricks' ranges from an octree of the given leaf size, as the renderers take them.
accel::BrickRanges rangesOf(const Volume& v, const core::BrickLayout& l, int leafSize) {
  return accel::BrickRanges::fromOctree(accel::MinMaxOctree::build(v, leafSize), l);
}

accel::OpacityRangeTable rangeTableOf(const std::vector<core::Vec4>& table,
                                      const core::FrameParams& f) {
  return accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march, 1.0f);
}

// Every pixel ray of the frame that enters the volume box: f(x, y, ray, k0, k1), k0..k1 its
// lattice samples.
template <class F>
void forEachPixelRay(const core::FrameParams& f, F&& fn) {
  for (int y = 0; y < f.tiles.imageHeight; ++y) {
    for (int x = 0; x < f.tiles.imageWidth; ++x) {
      const core::PixelRay r = core::setupPixelRay(f, x, y);
      if (core::isEmpty(r.box)) continue;
      fn(x, y, r, core::firstLatticeIndex(r.box.t0, r.tBase, f.march.dt),
         core::lastLatticeIndex(r.box.t1, r.tBase, f.march.dt));
    }
  }
}

TEST(OocPlan, BrickRangesAreTheOctreeNodesOfSideB) {
  const Volume v = testing::randomVolume({37, 20, 9}, VoxelType::U8, 3);
  const core::BrickLayout l = layoutOf(v, 3);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(v, 4);
  const accel::BrickRanges r = accel::BrickRanges::fromOctree(tree, l);
  ASSERT_EQ(r.ranges.size(), l.brickCount());
  const float scale = 1.0f / 255;
  for (uint32_t id = 0; id < l.brickCount(); ++id) {
    const Int3 lo = l.cellOrigin(l.brickCoord(id));
    float mn = 1e9f, mx = -1e9f;
    for (int z = lo.z; z <= std::min(lo.z + 8, 8); ++z) {
      for (int y = lo.y; y <= std::min(lo.y + 8, 19); ++y) {
        for (int x = lo.x; x <= std::min(lo.x + 8, 36); ++x) {
          const float s = float(v.valueAt(x, y, z)) * scale;
          mn = std::min(mn, s);
          mx = std::max(mx, s);
        }
      }
    }
    EXPECT_EQ(r.ranges[id].lo, mn) << id;
    EXPECT_EQ(r.ranges[id].hi, mx) << id;
    EXPECT_EQ(r.constants[id], mn) << id;
  }
  EXPECT_THROW(accel::BrickRanges::fromOctree(accel::MinMaxOctree::build(v, 3), l), Error);
}

TEST(OocPlan, TheFrustumTestPassesEveryBoxAPixelRayHits) {
  std::mt19937 rng(5);
  const Volume v = testing::constantBox({50, 40, 30}, VoxelType::U8, 1);
  std::uniform_real_distribution<float> u(-20.0f, 70.0f), s(0.5f, 15.0f);
  int hits = 0, culled = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Camera cam =
        trial % 3 == 0 ? testing::insideCamera(rng, v) : testing::randomOrbitCamera(rng, v);
    const core::CameraFrame c = makeCameraFrame(cam, 24, 16);
    const core::Vec3 lo = core::make3(u(rng), u(rng), u(rng));
    const core::Vec3 hi = lo + core::make3(s(rng), s(rng), s(rng));
    const bool pass = accel::boxMeetsFrustum(c, lo, hi);
    bool hit = false;
    for (int y = 0; y < 16 && !hit; ++y) {
      for (int x = 0; x < 24 && !hit; ++x) {
        const core::Ray r = core::pixelRay(c, x, y);
        hit = !core::isEmpty(core::intersect(r, core::Aabb{lo, hi}, 0.0f, 3.0e38f));
      }
    }
    if (hit) {
      ++hits;
      EXPECT_TRUE(pass) << "trial " << trial;
    }
    culled += pass ? 0 : 1;
  }
  EXPECT_GT(hits, 30);
  EXPECT_GT(culled, 30) << "the test should also cull";
}

// Walk every pixel's lattice like the renderer; a sample that contributes (DVR: opacity > 0;
// MIP: a value in a visible entry; iso: its brick holds a crossing) must lie in a needed brick.
TEST(OocPlan, EveryBrickAContributingSampleLiesInIsRequested) {
  std::mt19937 rng(9);
  auto v = std::make_shared<Volume>(testing::sparseBlobs(40, 4, 17));
  const core::BrickLayout l = layoutOf(*v, 3);
  const accel::BrickRanges br = rangesOf(*v, l, 8);
  const core::DenseGrid<uint8_t> grid{v->as<uint8_t>(), l.dims, 1.0f / 255};
  for (int trial = 0; trial < 12; ++trial) {
    RenderOptions o;
    o.width = 30;
    o.height = 24;
    o.mode = trial % 3 == 0 ? RenderMode::Mip : RenderMode::Dvr;
    const TransferFunction tf = testing::randomTf(rng, trial % 2 == 0, *v);
    const Camera cam =
        trial % 4 == 0 ? testing::insideCamera(rng, *v) : testing::randomOrbitCamera(rng, *v);
    const core::FrameParams f = makeFrameParams(*v, cam, tf, o);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
    const accel::OpacityRangeTable rt = rangeTableOf(table, f);
    const accel::BrickNeeds needs = accel::planBrickNeeds(l, br, rt, f);
    const std::set<uint32_t> needed(needs.needed.begin(), needs.needed.end());
    EXPECT_EQ(needed.size(), needs.needed.size()) << "each brick once";
    const core::TableClassifier classify{table.data(), int(table.size())};
    int contributing = 0;
    forEachPixelRay(f, [&](int x, int y, const core::PixelRay& r, int k0, int k1) {
      for (int k = k0; k <= k1; ++k) {
        const core::Vec3 p = core::stepPosition({f.march, r.index, r.tBase}, k);
        const float s = grid.sample(p);
        const core::Vec4 c =
            classify(core::normalizeScalar(s, f.march.windowLo, f.march.windowInvWidth));
        if (!(c.w > 0.0f)) continue;
        ++contributing;
        const uint32_t b = l.brickId(core::brickOfPosition(l, p));
        ASSERT_TRUE(needed.count(b)) << "trial " << trial << " pixel " << x << "," << y;
        EXPECT_EQ(needs.baseEntries[b], core::kBrickMissing);
      }
    });
    for (uint32_t b = 0; b < l.brickCount(); ++b) {
      if (needs.baseEntries[b] == core::kBrickConstant) {
        EXPECT_FALSE(rt.needed(br.ranges[b])) << "constant bricks are empty under the TF";
      }
    }
    if (trial == 1) {
      EXPECT_GT(contributing, 0);
    }
  }
}

TEST(OocPlan, IsosurfacesRequestTheNeighboursOfCrossingBricks) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(48, 3, 5));
  const core::BrickLayout l = layoutOf(*v, 3);
  const accel::BrickRanges br = rangesOf(*v, l, 8);
  RenderOptions o;
  o.width = 32;
  o.height = 32;
  o.mode = RenderMode::Iso;
  o.isoValue = 100;
  const TransferFunction tf = TransferFunction::preset("phantom");
  const Camera cam = Camera::orbit(*v, 20, 20, 2.0f);  // the whole volume in view
  const core::FrameParams f = makeFrameParams(*v, cam, tf, o);
  const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
  const accel::OpacityRangeTable rt = rangeTableOf(table, f);
  const accel::BrickNeeds needs = accel::planBrickNeeds(l, br, rt, f);
  ASSERT_GT(needs.inView, 0u);
  EXPECT_GT(needs.neighbours, 0u);
  const std::set<uint32_t> needed(needs.needed.begin(), needs.needed.end());
  for (uint32_t id = 0; id < l.brickCount(); ++id) {
    if (!rt.needed(br.ranges[id])) continue;
    const Int3 b = l.brickCoord(id);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Int3 q{b.x + dx, b.y + dy, b.z + dz};
          if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= l.bricks.x || q.y >= l.bricks.y ||
              q.z >= l.bricks.z) {
            continue;
          }
          EXPECT_TRUE(needed.count(l.brickId(q))) << "neighbour of " << id;
          EXPECT_EQ(needs.baseEntries[l.brickId(q)], core::kBrickMissing);
        }
      }
    }
  }
}

TEST(OocPlan, ATransparentTfNeedsNoBrickAndAnOpaqueOneEveryBrickInView) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(33));
  const core::BrickLayout l = layoutOf(*v, 3);
  const accel::BrickRanges br = rangesOf(*v, l, 8);
  RenderOptions o;
  o.width = 20;
  o.height = 20;
  const Camera cam = Camera::orbit(*v, 0, 0, 3.0f);
  for (const float a : {0.0f, 1.0f}) {
    const TransferFunction tf({{0, 1, 1, 1, a}, {1, 1, 1, 1, a}});
    const core::FrameParams f = makeFrameParams(*v, cam, tf, o);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
    const accel::OpacityRangeTable rt = rangeTableOf(table, f);
    const accel::BrickNeeds needs = accel::planBrickNeeds(l, br, rt, f);
    EXPECT_EQ(needs.needed.size(), a > 0 ? size_t(l.brickCount()) : 0u);
    for (uint32_t e : needs.baseEntries)
      EXPECT_EQ(e, a > 0 ? core::kBrickMissing : core::kBrickConstant);
  }
}

// Along every pixel's ray the brick sequence (as the march finds it) has strictly increasing
// keys, and the needed list is sorted by key.
TEST(OocPlan, TheVisibilityKeyStrictlyIncreasesAlongEveryRay) {
  std::mt19937 rng(13);
  auto v = std::make_shared<Volume>(testing::constantBox({41, 30, 35}, VoxelType::U8, 100));
  v->spacing = {1.0f, 1.5f, 0.75f};
  const core::BrickLayout l = layoutOf(*v, 2);
  const accel::BrickRanges br = rangesOf(*v, l, 4);
  const TransferFunction tf({{0, 1, 1, 1, 0.1f}, {1, 1, 1, 1, 0.1f}});
  int changes = 0;
  for (int trial = 0; trial < 24; ++trial) {
    RenderOptions o;
    o.width = 20;
    o.height = 16;
    o.jitter = trial % 2 == 1;
    const Camera cam =
        trial % 3 == 0 ? testing::insideCamera(rng, *v) : testing::randomOrbitCamera(rng, *v);
    const core::FrameParams f = makeFrameParams(*v, cam, tf, o);
    forEachPixelRay(f, [&](int x, int y, const core::PixelRay& r, int k0, int k1) {
      int64_t prevKey = -1;
      Int3 prev{-1, -1, -1};
      for (int k = k0; k <= k1; ++k) {
        const Int3 b = core::brickOfPosition(l, core::stepPosition({f.march, r.index, r.tBase}, k));
        if (core::sameBrick(b, prev)) continue;
        const int64_t key = accel::brickVisibilityKey(l, f, b);
        ASSERT_GT(key, prevKey) << "trial " << trial << " pixel " << x << "," << y;
        prevKey = key;
        prev = b;
        ++changes;
      }
    });
    const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
    const accel::OpacityRangeTable rt = rangeTableOf(table, f);
    const accel::BrickNeeds needs = accel::planBrickNeeds(l, br, rt, f);
    for (size_t i = 1; i < needs.needed.size(); ++i)
      ASSERT_LE(needs.keys[i - 1], needs.keys[i]);
  }
  EXPECT_GT(changes, 1000);
}

}  // namespace
}  // namespace volcast
