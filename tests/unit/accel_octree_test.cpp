// Min-max octree invariants: every leaf's range is exactly the min/max of the voxels its box's
// samples touch (one voxel of overlap), every node's range is the union of its children's, every
// trilinear sample lies in the range of every node whose box holds it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "accel/minmax_octree.h"
#include "core/sampling.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using accel::MinMaxOctree;
using accel::NodeRange;

float sampleUnits(const Volume& v, int64_t x, int64_t y, int64_t z) {
  return float(v.valueAt(x, y, z)) * sampleScale(v.type());
}

template <class T>
float sampleAt(const Volume& v, core::Vec3 p) {
  const Dims d = v.dims();
  const core::DenseGrid<T> g{v.as<T>(), core::Int3{int(d.x), int(d.y), int(d.z)},
                             sampleScale(v.type())};
  return g.sample(p);
}

float sampleAny(const Volume& v, core::Vec3 p) {
  switch (v.type()) {
    case VoxelType::U8:
      return sampleAt<uint8_t>(v, p);
    case VoxelType::U16:
      return sampleAt<uint16_t>(v, p);
    case VoxelType::I16:
      return sampleAt<int16_t>(v, p);
    case VoxelType::F32:
      return sampleAt<float>(v, p);
  }
  return 0;
}

void checkInvariants(const Volume& v, const MinMaxOctree& t, std::mt19937& rng) {
  const int B = t.leafSize();
  const Dims d = v.dims();
  const core::Int3 n{int(d.x), int(d.y), int(d.z)};
  ASSERT_EQ(t.levelDims(t.levelCount() - 1).x, 1);
  ASSERT_EQ(t.levelDims(t.levelCount() - 1).y, 1);
  ASSERT_EQ(t.levelDims(t.levelCount() - 1).z, 1);
  // Leaves: exactly min/max over voxels [l*B, min((l+1)*B, n-1)] per axis, and the leaf boxes
  // tile the sampled domain [0, n-1].
  const core::Int3 L = t.levelDims(0);
  EXPECT_EQ(L.x, std::max(1, (n.x - 1 + B - 1) / B));
  for (int lz = 0; lz < L.z; ++lz) {
    for (int ly = 0; ly < L.y; ++ly) {
      for (int lx = 0; lx < L.x; ++lx) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int z = lz * B; z <= std::min((lz + 1) * B, n.z - 1); ++z) {
          for (int y = ly * B; y <= std::min((ly + 1) * B, n.y - 1); ++y) {
            for (int x = lx * B; x <= std::min((lx + 1) * B, n.x - 1); ++x) {
              lo = std::min(lo, sampleUnits(v, x, y, z));
              hi = std::max(hi, sampleUnits(v, x, y, z));
            }
          }
        }
        const NodeRange r = t.range(0, lx, ly, lz);
        ASSERT_EQ(r.lo, lo) << "leaf " << lx << "," << ly << "," << lz;
        ASSERT_EQ(r.hi, hi) << "leaf " << lx << "," << ly << "," << lz;
        const core::Aabb b = t.nodeBox(0, lx, ly, lz);
        EXPECT_EQ(b.lo.x, float(lx * B));
        EXPECT_EQ(b.hi.x, float(std::min((lx + 1) * B, n.x - 1)));
      }
    }
  }
  // Parents: the union of their children, boxes nest.
  for (int l = 1; l < t.levelCount(); ++l) {
    const core::Int3 pd = t.levelDims(l), cd = t.levelDims(l - 1);
    EXPECT_EQ(pd.x, (cd.x + 1) / 2);
    for (int z = 0; z < pd.z; ++z) {
      for (int y = 0; y < pd.y; ++y) {
        for (int x = 0; x < pd.x; ++x) {
          float lo = std::numeric_limits<float>::infinity(), hi = -lo;
          const core::Aabb pb = t.nodeBox(l, x, y, z);
          for (int c = 0; c < 8; ++c) {
            const int cx = 2 * x + (c & 1), cy = 2 * y + ((c >> 1) & 1), cz = 2 * z + (c >> 2);
            if (cx >= cd.x || cy >= cd.y || cz >= cd.z) continue;
            lo = std::min(lo, t.range(l - 1, cx, cy, cz).lo);
            hi = std::max(hi, t.range(l - 1, cx, cy, cz).hi);
            const core::Aabb cb = t.nodeBox(l - 1, cx, cy, cz);
            EXPECT_TRUE(core::contains(pb, cb.lo) && core::contains(pb, cb.hi));
          }
          ASSERT_EQ(t.range(l, x, y, z).lo, lo);
          ASSERT_EQ(t.range(l, x, y, z).hi, hi);
        }
      }
    }
  }
  // Random samples anywhere in the domain (faces and corners included) lie in the range of every
  // node, at every level, whose closed box holds them.
  std::uniform_real_distribution<float> ux(0, float(n.x - 1)), uy(0, float(n.y - 1)),
      uz(0, float(n.z - 1));
  std::uniform_int_distribution<int> pick(0, 5);
  for (int i = 0; i < 400; ++i) {
    core::Vec3 p = core::make3(ux(rng), uy(rng), uz(rng));
    // Snap some coordinates onto leaf faces, where neighbouring leaves meet.
    if (pick(rng) == 0) p.x = float(std::min(n.x - 1, B * int(p.x / float(B))));
    if (pick(rng) == 0) p.y = float(std::min(n.y - 1, B * int(p.y / float(B) + 1)));
    const float s = sampleAny(v, p);
    for (int l = 0; l < t.levelCount(); ++l) {
      const int side = t.nodeSide(l);
      for (int dz = -1; dz <= 0; ++dz) {
        for (int dy = -1; dy <= 0; ++dy) {
          for (int dx = -1; dx <= 0; ++dx) {
            const int x = int(p.x) / side + dx, y = int(p.y) / side + dy, z = int(p.z) / side + dz;
            const core::Int3 ld = t.levelDims(l);
            if (x < 0 || y < 0 || z < 0 || x >= ld.x || y >= ld.y || z >= ld.z) continue;
            if (!core::contains(t.nodeBox(l, x, y, z), p)) continue;
            const NodeRange r = t.range(l, x, y, z);
            const float eps = 1e-5f * std::max(std::fabs(r.lo), std::fabs(r.hi));
            ASSERT_GE(s, r.lo - eps) << "level " << l;
            ASSERT_LE(s, r.hi + eps) << "level " << l;
          }
        }
      }
    }
  }
}

TEST(MinMaxOctree, InvariantsOnRandomVolumesOfEveryTypeAndOddShape) {
  std::mt19937 rng(20240611u);
  const Dims shapes[] = {{13, 9, 21}, {1, 5, 7}, {17, 17, 2}, {33, 8, 9}};
  const VoxelType types[] = {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32};
  int i = 0;
  for (const Dims& d : shapes) {
    for (VoxelType type : types) {
      const double lo = type == VoxelType::I16 ? -3000 : (type == VoxelType::F32 ? -5 : 0);
      const double hi = type == VoxelType::U8 ? 255 : (type == VoxelType::F32 ? 7 : 4000);
      const Volume v = testing::randomVolume(d, type, rng(), lo, hi);
      for (int B : {1, 3, 8}) {
        SCOPED_TRACE("shape " + std::to_string(i) + " type " + std::string(toString(type)) + " B " +
                     std::to_string(B));
        const MinMaxOctree t = MinMaxOctree::build(v, B, 2);
        checkInvariants(v, t, rng);
      }
    }
    ++i;
  }
}

TEST(MinMaxOctree, InvariantsOnASparseVolume) {
  std::mt19937 rng(7);
  const Volume v = testing::sparseBlobs(40, 3, 11);
  const MinMaxOctree t = MinMaxOctree::build(v);
  EXPECT_EQ(t.leafSize(), MinMaxOctree::kDefaultLeafSize);
  checkInvariants(v, t, rng);
  // Sparse: many leaves are all zero, the root spans the whole value range.
  int zeroLeaves = 0;
  const core::Int3 L = t.levelDims(0);
  for (int i = 0; i < L.x * L.y * L.z; ++i)
    zeroLeaves += t.levelData(0)[i].hi == 0.0f ? 1 : 0;
  EXPECT_GT(zeroLeaves, 0);
  EXPECT_EQ(t.rootRange().lo, 0.0f);
  EXPECT_EQ(t.rootRange().hi, float(v.valueRange().max) * sampleScale(VoxelType::U8));
}

TEST(MinMaxOctree, SameNodesForAnyThreadCount) {
  const Volume v = testing::randomVolume({37, 29, 31}, VoxelType::U16, 5, 0, 60000);
  const MinMaxOctree a = MinMaxOctree::build(v, 4, 1), b = MinMaxOctree::build(v, 4, 2);
  ASSERT_EQ(a.nodeCount(), b.nodeCount());
  for (int l = 0; l < a.levelCount(); ++l) {
    const core::Int3 d = a.levelDims(l);
    for (int i = 0; i < d.x * d.y * d.z; ++i) {
      ASSERT_EQ(a.levelData(l)[i].lo, b.levelData(l)[i].lo);
      ASSERT_EQ(a.levelData(l)[i].hi, b.levelData(l)[i].hi);
    }
  }
  EXPECT_EQ(a.memoryBytes(), a.nodeCount() * sizeof(NodeRange));
}

TEST(MinMaxOctree, LeavesHoldingNaNAreNeverEmpty) {
  Volume v = testing::randomVolume({20, 20, 20}, VoxelType::F32, 3, 0, 1);
  v.mutableAs<float>()[(size_t(10) * 20 + 3) * 20 + 17] = std::nanf("");  // voxel (17, 3, 10)
  const MinMaxOctree t = MinMaxOctree::build(v, 8);
  const float inf = std::numeric_limits<float>::infinity();
  // Voxel x 17 lies in leaf 2 only (16..19); y 3 in leaf 0; z 10 in leaf 1.
  EXPECT_EQ(t.range(0, 2, 0, 1).lo, -inf);
  EXPECT_EQ(t.range(0, 2, 0, 1).hi, inf);
  EXPECT_TRUE(std::isfinite(t.range(0, 1, 0, 1).hi));
  EXPECT_TRUE(std::isfinite(t.range(0, 2, 1, 1).hi));
  EXPECT_EQ(t.rootRange().hi, inf);
}

TEST(MinMaxOctree, RefusesBadLeafSizesAndEmptyVolumes) {
  const Volume v = testing::randomVolume({4, 4, 4}, VoxelType::U8, 1);
  EXPECT_THROW(MinMaxOctree::build(v, 0), Error);
  EXPECT_THROW(MinMaxOctree::build(v, 257), Error);
  EXPECT_THROW(MinMaxOctree::build(Volume()), Error);
}

}  // namespace
}  // namespace volcast
