// The ray-box slab test: edge cases by hand, random rays against a brute-force point test.
#include <gtest/gtest.h>

#include <random>

#include "core/aabb.h"
#include "test_seed.h"

namespace volcast {
namespace {

using core::Aabb;
using core::Interval;
using core::make3;
using core::Ray;

const Aabb kBox{make3(0, 0, 0), make3(4, 2, 3)};
constexpr float kFar = 3.0e38f;

TEST(CoreSlab, RayThroughTheMiddleEntersAndLeavesAtTheFaces) {
  const Interval i = core::intersect(Ray{make3(-1, 1, 1.5f), make3(1, 0, 0)}, kBox, 0, kFar);
  EXPECT_FLOAT_EQ(i.t0, 1.0f);
  EXPECT_FLOAT_EQ(i.t1, 5.0f);
}

TEST(CoreSlab, NegativeDirectionsSwapTheSlabs) {
  const Interval i = core::intersect(Ray{make3(2, 5, 1), make3(0, -1, 0)}, kBox, 0, kFar);
  EXPECT_FLOAT_EQ(i.t0, 3.0f);
  EXPECT_FLOAT_EQ(i.t1, 5.0f);
}

TEST(CoreSlab, OriginInsideStartsAtTMin) {
  const Interval i = core::intersect(Ray{make3(1, 1, 1), make3(0, 0, 1)}, kBox, 0, kFar);
  EXPECT_FLOAT_EQ(i.t0, 0.0f);
  EXPECT_FLOAT_EQ(i.t1, 2.0f);
}

TEST(CoreSlab, BoxBehindTheRayIsAMiss) {
  EXPECT_TRUE(core::isEmpty(core::intersect(Ray{make3(6, 1, 1), make3(1, 0, 0)}, kBox, 0, kFar)));
}

TEST(CoreSlab, ParallelRayOutsideASlabMisses) {
  // Direction has exact zeros: 1/0 = inf must not turn into a hit.
  EXPECT_TRUE(
      core::isEmpty(core::intersect(Ray{make3(-1, 2.5f, 1), make3(1, 0, 0)}, kBox, 0, kFar)));
  EXPECT_TRUE(
      core::isEmpty(core::intersect(Ray{make3(-1, 1, -0.1f), make3(1, 0, 0)}, kBox, 0, kFar)));
}

TEST(CoreSlab, ParallelRayInsideTheSlabsHits) {
  const Interval i = core::intersect(Ray{make3(-2, 1, 1), make3(1, 0, 0)}, kBox, 0, kFar);
  EXPECT_FLOAT_EQ(i.t0, 2.0f);
  EXPECT_FLOAT_EQ(i.t1, 6.0f);
}

TEST(CoreSlab, ParallelRayExactlyOnAFacePlaneCountsAsInside) {
  // Origin on the y = 2 and z = 0 planes with zero y and z direction: 0 * inf = NaN per slab.
  const Interval i = core::intersect(Ray{make3(-1, 2, 0), make3(1, 0, 0)}, kBox, 0, kFar);
  ASSERT_FALSE(core::isEmpty(i));
  EXPECT_FLOAT_EQ(i.t0, 1.0f);
  EXPECT_FLOAT_EQ(i.t1, 5.0f);
  // Negative zero directions behave the same.
  const Interval j = core::intersect(Ray{make3(5, 0, 3), make3(-1, -0.0f, -0.0f)}, kBox, 0, kFar);
  ASSERT_FALSE(core::isEmpty(j));
  EXPECT_FLOAT_EQ(j.t0, 1.0f);
  EXPECT_FLOAT_EQ(j.t1, 5.0f);
}

TEST(CoreSlab, RayEnteringThroughAnEdge) {
  const float s = 1.0f / std::sqrt(2.0f);
  const Interval i = core::intersect(Ray{make3(-1, -1, 1), make3(s, s, 0)}, kBox, 0, kFar);
  ASSERT_FALSE(core::isEmpty(i));
  EXPECT_NEAR(i.t0, std::sqrt(2.0f), 1e-5f);
  EXPECT_NEAR(i.t1, 3.0f * std::sqrt(2.0f), 1e-5f);  // leaves at the y = 2 face
}

TEST(CoreSlab, TMaxClipsTheInterval) {
  const Interval i = core::intersect(Ray{make3(-1, 1, 1), make3(1, 0, 0)}, kBox, 0, 3.0f);
  EXPECT_FLOAT_EQ(i.t0, 1.0f);
  EXPECT_FLOAT_EQ(i.t1, 3.0f);
}

TEST(CoreSlab, RandomRaysAgreeWithABruteForceInsideTest) {
  std::mt19937 rng(volcast::testing::testSeed());
  std::uniform_real_distribution<float> pos(-6, 8), dir(-1, 1), u(0, 1);
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const core::Vec3 o = make3(pos(rng), pos(rng), pos(rng));
    // Aim at a random point of a box twice as large: about half the rays hit.
    const core::Vec3 aim = make3(-2 + 8 * u(rng), -1 + 4 * u(rng), -1.5f + 6 * u(rng));
    core::Vec3 d = trial % 3 == 0 ? make3(dir(rng), dir(rng), dir(rng)) : aim - o;
    if (trial % 7 == 0) d.y = 0;  // axis-parallel cases too
    d = core::normalize(d);
    if (!(core::length(d) > 0.5f)) continue;
    const Ray r{o, d};
    const Interval i = core::intersect(r, kBox, 0, kFar);
    // Walk the ray; every point strictly inside the interval is in the box (up to rounding),
    // every point clearly outside it is not.
    for (float t = 0; t < 30; t += 0.01f) {
      const core::Vec3 p = core::pointAt(r, t);
      const bool inside = core::contains(kBox, p);
      if (!core::isEmpty(i) && t > i.t0 + 1e-3f && t < i.t1 - 1e-3f) {
        ASSERT_TRUE(inside) << "t " << t << " in [" << i.t0 << ", " << i.t1 << "]";
      }
      if (core::isEmpty(i) || t < i.t0 - 1e-3f || t > i.t1 + 1e-3f) {
        const Aabb shrunk{kBox.lo + core::splat3(1e-3f), kBox.hi - core::splat3(1e-3f)};
        ASSERT_FALSE(core::contains(shrunk, p)) << "t " << t << " outside the interval";
      }
    }
    hits += core::isEmpty(i) ? 0 : 1;
  }
  EXPECT_GT(hits, 300);  // the trial set exercised both outcomes
  EXPECT_LT(hits, 1700);
}

}  // namespace
}  // namespace volcast
