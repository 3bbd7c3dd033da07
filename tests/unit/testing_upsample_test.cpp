// The benchmarks' 2x upsampling (testing::upsample2x): a linear ramp stays the same ramp at half
// the slope, constants stay constant, and anything but u8 is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_seed.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

TEST(Upsample2x, RampKeepsItsShapeAtHalfTheSlope) {
  // u8 ramp along x: value = 10 + 20*x, so fine voxel X (centre at (X+0.5)/2-0.5 coarse) is
  // 10 + 20*((X+0.5)/2-0.5), clamped to the coarse border.
  const Dims d{9, 5, 4};
  Volume v = Volume::allocate(d, VoxelType::U8, "ramp");
  for (int64_t z = 0; z < d.z; ++z)
    for (int64_t y = 0; y < d.y; ++y)
      for (int64_t x = 0; x < d.x; ++x)
        v.mutableAs<uint8_t>()[(z * d.y + y) * d.x + x] = uint8_t(10 + 20 * x);
  const Volume up = testing::upsample2x(v);
  ASSERT_EQ(up.dims().x, 18);
  ASSERT_EQ(up.dims().y, 10);
  ASSERT_EQ(up.dims().z, 8);
  std::mt19937 rng(volcast::testing::testSeed());
  for (int i = 0; i < 200; ++i) {
    const int64_t X = rng() % 18, Y = rng() % 10, Z = rng() % 8;
    const double c = std::clamp((X + 0.5) / 2 - 0.5, 0.0, 8.0);
    EXPECT_NEAR(up.as<uint8_t>()[(Z * 10 + Y) * 18 + X], 10 + 20 * c, 0.5) << X;
  }
}

TEST(Upsample2x, ConstantsStayConstantAndOnlyU8IsTaken) {
  const Volume up = testing::upsample2x(testing::constantBox({3, 4, 5}, VoxelType::U8, 77));
  for (int64_t i = 0; i < up.dims().x * up.dims().y * up.dims().z; ++i)
    ASSERT_EQ(up.as<uint8_t>()[i], 77) << i;
  EXPECT_THROW(testing::upsample2x(testing::constantBox({2, 2, 2}, VoxelType::F32, 1)), Error);
}

}  // namespace
}  // namespace volcast
