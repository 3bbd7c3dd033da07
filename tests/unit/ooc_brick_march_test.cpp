// The brick-by-brick march: runs found from the exit parameter equal the brute-force walk over
// every step; skipped constant runs leave the state marchSegment leaves; a suspended ray resumed
// later gives the state of an uninterrupted march.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/brick_march.h"
#include "core/brick_pack.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using core::Int3;
using core::Vec3;

void expectSameState(const core::RayState& a, const core::RayState& b, const char* what) {
  EXPECT_EQ(a.acc.x, b.acc.x) << what;
  EXPECT_EQ(a.acc.y, b.acc.y) << what;
  EXPECT_EQ(a.acc.z, b.acc.z) << what;
  EXPECT_EQ(a.acc.w, b.acc.w) << what;
  EXPECT_EQ(a.maxValue, b.maxValue) << what;
  EXPECT_EQ(a.nextK, b.nextK) << what;
  EXPECT_EQ(a.prevK, b.prevK) << what;
  EXPECT_EQ(a.prevValue, b.prevValue) << what;
  EXPECT_EQ(a.hitT, b.hitT) << what;
  EXPECT_EQ(a.done, b.done) << what;
  EXPECT_EQ(a.samples, b.samples) << what;
}

core::Ray randomRay(std::mt19937& rng, Int3 dims) {
  std::uniform_real_distribution<float> u(-0.5f, 1.5f), d(-1.0f, 1.0f);
  core::Ray r;
  r.origin = core::make3(u(rng) * dims.x, u(rng) * dims.y, u(rng) * dims.z);
  Vec3 dir = core::make3(d(rng), d(rng), d(rng));
  if (rng() % 5 == 0) dir.y = 0.0f;  // parallel to a face
  if (rng() % 7 == 0) dir = core::make3(0.0f, 0.0f, d(rng) < 0 ? -1.0f : 1.0f);
  r.dir = core::normalize(dir) * core::make3(1.0f, 0.8f, 1.3f);
  return r;
}

TEST(OocMarch, RunsFromTheExitParameterEqualTheStepByStepWalk) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 400; ++trial) {
    const Int3 dims{int(5 + rng() % 60), int(2 + rng() % 40), int(2 + rng() % 50)};
    const core::BrickLayout l = core::makeBrickLayout(dims, int(1 + rng() % 4), 1);
    core::MarchParams p;
    p.dt = 0.2f + 0.8f * float(rng() % 100) / 100.0f;
    const float tBase = float(rng() % 100) / 100.0f * p.dt;
    // Every other trial, the ray on a larger volume's lattice, as a part's (latticeShift).
    if (trial % 2) p.latticeShift = core::make3(float(rng() % 90), float(rng() % 90), 0.0f);
    core::Ray r = randomRay(rng, dims);
    r.origin = r.origin + p.latticeShift;
    const core::StepLattice steps{p, r, tBase};
    const int k0 = -int(rng() % 20), kEnd = k0 + int(rng() % 400);
    int k = k0;
    while (k <= kEnd) {
      const Int3 b = core::brickOfPosition(l, core::stepPosition(steps, k));
      const int last = core::lastStepInBrick(l, steps, b, k, kEnd);
      int want = k;
      while (want < kEnd && core::stepInBrick(l, steps, want + 1, b))
        ++want;
      ASSERT_EQ(last, want) << "trial " << trial << " step " << k;
      k = last + 1;
    }
  }
}

TEST(OocMarch, ASkippedConstantRunLeavesMarchSegmentsState) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<core::Vec4> table(64);
  for (int trial = 0; trial < 3000; ++trial) {
    // A table that is transparent over part of its range, so constants hit both cases.
    const int clearTo = int(rng() % 64);
    for (int i = 0; i < 64; ++i) {
      const float a = i < clearTo ? 0.0f : u(rng) * 0.3f;
      table[size_t(i)] = core::make4(a * u(rng), a * u(rng), a * u(rng), a);
    }
    const core::TableClassifier classify{table.data(), 64};
    core::MarchParams p;
    p.mode = core::Mode(rng() % 3);
    p.dt = 0.3f + u(rng);
    p.isoValue = u(rng);
    p.shading.enabled = rng() % 2;
    const core::Ray r = randomRay(rng, {30, 30, 30});
    const float tBase = u(rng) * p.dt;
    core::RayState st;
    st.nextK = int(rng() % 10);
    st.acc = core::make4(0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng), 0.5f * u(rng));
    st.maxValue = u(rng);
    st.samples = rng() % 100;
    if (rng() % 2) {
      st.prevK = st.nextK - 1;
      st.prevValue = u(rng);
    }
    const float value = u(rng);
    const int k = st.nextK + int(rng() % 3), kLast = k + int(rng() % 50);
    core::RayState a = st, b = st;
    core::marchSegment(core::ConstantSampler{value}, classify, p, r, core::make3(0, 0, 1), tBase,
                       tBase + (float(k) - 0.5f) * p.dt, tBase + (float(kLast) + 0.5f) * p.dt, a);
    core::marchConstantRun(value, classify, p, r, core::make3(0, 0, 1), tBase, k, kLast, b);
    expectSameState(a, b, "constant run");
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial << " mode " << int(p.mode);
      return;
    }
  }
}

// A ray marched over a pool where one brick is missing suspends there; marched again with the
// brick resident it ends in the state of a march with everything resident.
TEST(OocMarch, SuspendedRaysResumeWhereTheyStopped) {
  const Volume v = testing::randomVolume({24, 20, 18}, VoxelType::U8, 9);
  const core::BrickLayout l = core::makeBrickLayout({24, 20, 18}, 3, 2);
  std::vector<uint8_t> voxels(size_t(l.brickCount()) * l.storedVoxels());
  std::vector<uint32_t> all(l.brickCount());
  std::vector<float> constants(l.brickCount(), 0.0f);
  for (uint32_t id = 0; id < l.brickCount(); ++id) {
    core::packBrick(v.data(), 1, l, id,
                    reinterpret_cast<std::byte*>(voxels.data()) + size_t(id) * l.storedVoxels());
    all[id] = id;
  }
  std::vector<core::Vec4> table(256);
  for (int i = 0; i < 256; ++i) {
    const float a = i > 80 ? 0.02f : 0.0f;
    table[size_t(i)] = core::make4(a * 0.8f, a * 0.5f, a * 0.2f, a);
  }
  const core::TableClassifier classify{table.data(), 256};
  core::MarchParams p;
  p.dt = 0.5f;
  p.termination = 1.0f;
  p.box = {core::make3(0, 0, 0), core::make3(23, 19, 17)};
  p.shading.enabled = true;
  core::LinearBrickPool<uint8_t> pool{voxels.data(), all.data(), constants.data(), l, 1.0f / 255};
  std::mt19937 rng(11);
  int suspended = 0;
  for (int trial = 0; trial < 200; ++trial) {
    p.mode =
        trial % 3 == 0 ? core::Mode::Iso : (trial % 3 == 1 ? core::Mode::Dvr : core::Mode::Mip);
    p.isoValue = 0.5f;
    const core::Ray r = randomRay(rng, {24, 20, 18});
    const core::Interval box = core::intersect(r, p.box, 0.0f, 3.0e38f);
    if (core::isEmpty(box)) continue;
    core::RayState whole;
    uint32_t blocked = 0;
    ASSERT_TRUE(core::marchBricked(pool, classify, p, r, core::make3(0, 0, 1), 0.1f, box.t0, box.t1,
                                   whole, &blocked));
    // Take out the brick of the middle sample.
    const float tm = 0.5f * (box.t0 + box.t1);
    const uint32_t gone = l.brickId(core::brickOfPosition(l, core::pointAt(r, tm)));
    std::vector<uint32_t> holes = all;
    holes[gone] = core::kBrickMissing;
    core::LinearBrickPool<uint8_t> partial = pool;
    partial.entries = holes.data();
    core::RayState st;
    const bool finished = core::marchBricked(partial, classify, p, r, core::make3(0, 0, 1), 0.1f,
                                             box.t0, box.t1, st, &blocked);
    if (!finished) {
      ++suspended;
      EXPECT_EQ(blocked, gone);
      ASSERT_TRUE(core::marchBricked(pool, classify, p, r, core::make3(0, 0, 1), 0.1f, box.t0,
                                     box.t1, st, &blocked));
    }
    expectSameState(whole, st, "resumed");
  }
  EXPECT_GT(suspended, 20);
}

}  // namespace
}  // namespace volcast
