// Trilinear reconstruction and gradients against closed forms on fresh random linear fields.
#include <gtest/gtest.h>

#include <random>

#include "core/sampling.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using core::make3;

TEST(CoreSampling, TrilinearIsExactOnRandomLinearFields) {
  std::mt19937 rng(volcast::testing::testSeed());
  std::uniform_real_distribution<float> coef(-3, 3), unit(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const float c0 = coef(rng), cx = coef(rng), cy = coef(rng), cz = coef(rng);
    const Dims d{7 + trial % 5, 9, 6 + trial % 3};
    Volume v = testing::linearField(d, c0, cx, cy, cz);
    core::DenseGrid<float> g{v.as<float>(), {int(d.x), int(d.y), int(d.z)}, 1.0f};
    for (int i = 0; i < 200; ++i) {
      const core::Vec3 p =
          make3(unit(rng) * (d.x - 1), unit(rng) * (d.y - 1), unit(rng) * (d.z - 1));
      const float expect = c0 + cx * p.x + cy * p.y + cz * p.z;
      ASSERT_NEAR(g.sample(p), expect, 1e-5f * (1.0f + std::fabs(expect)))
          << "at " << p.x << "," << p.y << "," << p.z;
    }
  }
}

TEST(CoreSampling, SamplesAtVoxelCentresReturnVoxels) {
  Volume v = testing::randomVolume({5, 4, 3}, VoxelType::U8, 1234);
  core::DenseGrid<uint8_t> g{v.as<uint8_t>(), {5, 4, 3}, 1.0f};
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 5; ++x)
        EXPECT_EQ(g.sample(make3(float(x), float(y), float(z))), float(v.valueAt(x, y, z)));
}

TEST(CoreSampling, ReadsOutsideClampToTheEdge) {
  Volume v = testing::linearField({4, 4, 4}, 1, 1, 0, 0);
  core::DenseGrid<float> g{v.as<float>(), {4, 4, 4}, 1.0f};
  EXPECT_FLOAT_EQ(g.sample(make3(-3.0f, 1, 1)), 1.0f);
  EXPECT_FLOAT_EQ(g.sample(make3(9.0f, 1, 1)), 4.0f);
}

TEST(CoreSampling, GradientOfLinearFieldRespectsSpacing) {
  std::mt19937 rng(volcast::testing::testSeed());
  std::uniform_real_distribution<float> coef(-2, 2), sp(0.3f, 3.0f);
  for (int trial = 0; trial < 10; ++trial) {
    const float cx = coef(rng), cy = coef(rng), cz = coef(rng);
    const core::Vec3 spacing = make3(sp(rng), sp(rng), sp(rng));
    Volume v = testing::linearField({10, 10, 10}, 0.5f, cx, cy, cz);
    core::DenseGrid<float> g{v.as<float>(), {10, 10, 10}, 1.0f};
    const core::Vec3 grad = core::centralGradient(
        g, make3(4.3f, 5.1f, 3.7f), make3(1 / spacing.x, 1 / spacing.y, 1 / spacing.z));
    // d/dworld = d/dindex / spacing
    EXPECT_NEAR(grad.x, cx / spacing.x, 1e-4f);
    EXPECT_NEAR(grad.y, cy / spacing.y, 1e-4f);
    EXPECT_NEAR(grad.z, cz / spacing.z, 1e-4f);
  }
}

}  // namespace
}  // namespace volcast
