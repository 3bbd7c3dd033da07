// Brick addressing with aprons equals direct sampling: the layout's arithmetic, the packed
// bricks' contents, and BrickGrid samples (values and gradients) against DenseGrid bit for bit,
// at random positions, for every voxel type, brick size and apron, near and beyond the faces.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/brick_layout.h"
#include "core/brick_pack.h"
#include "core/brick_sampler.h"
#include "core/sampling.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using core::Int3;
using core::Vec3;

core::Int3 dimsOf(const Volume& v) {
  return {int(v.dims().x), int(v.dims().y), int(v.dims().z)};
}

TEST(OocLayout, BrickCountsFollowTheCellsAndRoundTripIds) {
  EXPECT_EQ(core::bricksAlong(1, 8), 1);
  EXPECT_EQ(core::bricksAlong(2, 8), 1);
  EXPECT_EQ(core::bricksAlong(9, 8), 1);   // 8 cells: one brick
  EXPECT_EQ(core::bricksAlong(10, 8), 2);  // 9 cells
  EXPECT_EQ(core::bricksAlong(65, 32), 2);
  EXPECT_EQ(core::bricksAlong(66, 32), 3);
  const core::BrickLayout l = core::makeBrickLayout({70, 33, 9}, 3, 1);
  EXPECT_EQ(l.bricks.x, 9);
  EXPECT_EQ(l.bricks.y, 4);
  EXPECT_EQ(l.bricks.z, 1);
  EXPECT_EQ(l.stored(), 8 + 1 + 2);
  for (uint32_t id = 0; id < l.brickCount(); ++id) {
    EXPECT_EQ(l.brickId(l.brickCoord(id)), id);
  }
}

TEST(OocLayout, PositionsBelongToTheBrickOfTheirLowerVoxel) {
  const core::BrickLayout l = core::makeBrickLayout({65, 20, 5}, 5, 1);  // 64 cells, 2 bricks
  auto bx = [&](float x) { return core::brickOfPosition(l, core::make3(x, 0, 0)).x; };
  EXPECT_EQ(bx(-0.7f), 0);  // below the volume: the first brick
  EXPECT_EQ(bx(0.0f), 0);
  EXPECT_EQ(bx(31.999f), 0);
  EXPECT_EQ(bx(32.0f), 1);
  EXPECT_EQ(bx(64.0f), 1);  // the last voxel: no brick starts there
  EXPECT_EQ(bx(65.5f), 1);
  EXPECT_EQ(bx(1.0e30f), 1);
  EXPECT_EQ(bx(-1.0e30f), 0);
  EXPECT_EQ(core::brickOfPosition(l, core::make3(3, 19.5f, 4.2f)).y, 0);
}

template <class T>
void expectPackedBricksHoldClampedVoxels(const Volume& v, int shift, int apron) {
  const core::BrickLayout l = core::makeBrickLayout(dimsOf(v), shift, apron);
  const int s = l.stored();
  std::vector<T> out(l.storedVoxels());
  const T* data = v.as<T>();
  const Int3 n = l.dims;
  for (uint32_t id = 0; id < l.brickCount(); ++id) {
    core::packBrick(v.data(), sizeof(T), l, id, reinterpret_cast<std::byte*>(out.data()));
    const Int3 lo = l.storedOrigin(l.brickCoord(id));
    for (int z = 0; z < s; ++z) {
      for (int y = 0; y < s; ++y) {
        for (int x = 0; x < s; ++x) {
          const int gx = core::clampi(lo.x + x, 0, n.x - 1);
          const int gy = core::clampi(lo.y + y, 0, n.y - 1);
          const int gz = core::clampi(lo.z + z, 0, n.z - 1);
          const T want = data[(size_t(gz) * n.y + gy) * n.x + gx];
          const T got = out[(size_t(z) * s + y) * s + x];
          ASSERT_EQ(std::memcmp(&want, &got, sizeof(T)), 0)
              << "brick " << id << " stored voxel " << x << "," << y << "," << z;
        }
      }
    }
  }
}

TEST(OocPack, BricksHoldTheirVoxelsAndApronsClampedToTheVolume) {
  expectPackedBricksHoldClampedVoxels<uint8_t>(
      testing::randomVolume({19, 11, 7}, VoxelType::U8, 11), 2, 1);
  expectPackedBricksHoldClampedVoxels<uint16_t>(
      testing::randomVolume({9, 17, 13}, VoxelType::U16, 12, 0, 65535), 3, 2);
  expectPackedBricksHoldClampedVoxels<int16_t>(
      testing::randomVolume({5, 6, 40}, VoxelType::I16, 13, -32767, 32767), 4, 0);
  expectPackedBricksHoldClampedVoxels<float>(
      testing::randomVolume({33, 2, 1}, VoxelType::F32, 14, -5, 5), 1, 3);
}

// Samples of a brick built by packBrick, through BrickGrid, against DenseGrid.
template <class T>
void expectBrickSamplesEqualDirect(const Volume& v, int shift, int apron, uint32_t seed) {
  const core::BrickLayout l = core::makeBrickLayout(dimsOf(v), shift, apron);
  const float scale = sampleScale(v.type());
  const core::DenseGrid<T> direct{v.as<T>(), l.dims, scale};
  std::vector<std::vector<T>> bricks(l.brickCount(), std::vector<T>(l.storedVoxels()));
  for (uint32_t id = 0; id < l.brickCount(); ++id)
    core::packBrick(v.data(), sizeof(T), l, id, reinterpret_cast<std::byte*>(bricks[id].data()));
  auto gridOf = [&](Int3 b) {
    core::BrickGrid<T> g;
    g.data = bricks[l.brickId(b)].data();
    g.lo = l.storedOrigin(b);
    g.side = l.stored();
    g.scale = scale;
    return g;
  };
  std::mt19937 rng(seed);
  const Int3 n = l.dims;
  // Positions up to 1.5 voxels outside the box (gradients of edge samples reach there).
  std::uniform_real_distribution<float> ux(-1.5f, float(n.x) + 0.5f), uy(-1.5f, float(n.y) + 0.5f),
      uz(-1.5f, float(n.z) + 0.5f);
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    Vec3 p = core::make3(ux(rng), uy(rng), uz(rng));
    if (i % 5 == 0) p.x = std::floor(p.x);  // exactly on voxel planes, brick borders included
    if (i % 7 == 0) p.y = float(((int(p.y) >> shift) << shift));
    const Int3 b = core::brickOfPosition(l, p);
    const core::BrickGrid<T> g = gridOf(b);
    const float want = direct.sample(p), got = g.sample(p);
    ASSERT_EQ(std::memcmp(&want, &got, sizeof(float)), 0)
        << "sample at " << p.x << "," << p.y << "," << p.z << ": " << want << " vs " << got;
    // The sample's gradient from its own brick: exact with an apron of one voxel.
    if (apron >= 1) {
      const Vec3 inv = core::make3(1.0f, 0.5f, 2.0f);
      const Vec3 gw = core::centralGradient(direct, p, inv), gb = core::centralGradient(g, p, inv);
      ASSERT_EQ(std::memcmp(&gw, &gb, sizeof(Vec3)), 0)
          << "gradient at " << p.x << "," << p.y << "," << p.z;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 4000);
}

TEST(OocSampler, BrickedSamplesAndGradientsEqualDirectSamplingBitForBit) {
  expectBrickSamplesEqualDirect<uint8_t>(testing::randomVolume({23, 17, 12}, VoxelType::U8, 1), 2,
                                         1, 101);
  expectBrickSamplesEqualDirect<uint8_t>(testing::randomVolume({40, 9, 33}, VoxelType::U8, 2), 3, 0,
                                         102);
  expectBrickSamplesEqualDirect<uint16_t>(
      testing::randomVolume({17, 25, 9}, VoxelType::U16, 3, 0, 65535), 3, 2, 103);
  expectBrickSamplesEqualDirect<int16_t>(
      testing::randomVolume({12, 12, 30}, VoxelType::I16, 4, -32767, 32767), 2, 1, 104);
  expectBrickSamplesEqualDirect<float>(
      testing::randomVolume({31, 14, 20}, VoxelType::F32, 5, -10, 10), 4, 1, 105);
  expectBrickSamplesEqualDirect<float>(testing::randomVolume({2, 3, 50}, VoxelType::F32, 6), 1, 1,
                                       106);
}

TEST(OocSampler, ALinearRampIsReproducedExactlyAcrossBrickBorders) {
  // Trilinear interpolation reproduces a linear field; across a border the sample comes from
  // the next brick, and must continue the ramp with no step.
  const Volume v = testing::linearField({40, 12, 10}, 0.25f, 1.0f, 0.0f, 0.0f);
  const core::BrickLayout l = core::makeBrickLayout(dimsOf(v), 3, 1);
  std::vector<std::vector<float>> bricks(l.brickCount(), std::vector<float>(l.storedVoxels()));
  for (uint32_t id = 0; id < l.brickCount(); ++id)
    core::packBrick(v.data(), 4, l, id, reinterpret_cast<std::byte*>(bricks[id].data()));
  for (int i = 0; i <= 39 * 16; ++i) {
    const float x = float(i) / 16.0f;
    const Vec3 p = core::make3(x, 5.3f, 4.7f);
    const Int3 b = core::brickOfPosition(l, p);
    core::BrickGrid<float> g{bricks[l.brickId(b)].data(), l.storedOrigin(b), l.stored(), 1.0f};
    EXPECT_FLOAT_EQ(g.sample(p), 0.25f + x) << "x = " << x << " (brick " << b.x << ")";
  }
}

}  // namespace
}  // namespace volcast
