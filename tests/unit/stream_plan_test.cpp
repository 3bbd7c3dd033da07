// The streaming pipeline's arithmetic (src/stream/pipeline_plan.h and
// overlap.h, free of CUDA): units cover
// every tile exactly once, the automatic plan respects its bounds, the stage-1 site and k
// choices follow the rates, and the overlap statistics equal a brute-force measurement.
#include <gtest/gtest.h>

#include <random>

#include "stream/overlap.h"
#include "stream/pipeline_plan.h"
#include "test_seed.h"

namespace volcast::stream {
namespace {

TEST(StreamPlan, UnitsCoverEveryTileOnceIncludingAShortLastUnit) {
  std::mt19937 rng(volcast::testing::testSeed());
  for (int trial = 0; trial < 200; ++trial) {
    const int tiles = 1 + int(rng() % 5000), n = 1 + int(rng() % 700);
    const int units = unitCount(tiles, n);
    EXPECT_EQ(units, (tiles + n - 1) / n);
    std::vector<int> seen(size_t(tiles), 0);
    for (int u = 0; u < units; ++u) {
      const UnitRange r = unitRange(u, tiles, n);
      ASSERT_GT(r.tiles(), 0) << "unit " << u << " of " << units;
      EXPECT_LE(r.tiles(), n);
      if (u + 1 < units) {
        EXPECT_EQ(r.tiles(), n);
      }
      for (int t = r.tileBegin; t < r.tileEnd; ++t)
        ++seen[size_t(t)];
    }
    for (int t = 0; t < tiles; ++t)
      ASSERT_EQ(seen[size_t(t)], 1) << "tile " << t << " tiles " << tiles << " n " << n;
  }
  EXPECT_EQ(unitCount(0, 5), 0);
  EXPECT_EQ(unitCount(7, 0), 0);
  EXPECT_EQ(unitRange(2, 7, 3).tileBegin, 6);
  EXPECT_EQ(unitRange(2, 7, 3).tileEnd, 7);
}

TEST(StreamPlan, SeedRuleAndAutomaticUnitSize) {
  EXPECT_EQ(seedUnitTiles(16), 32);  // the 8800 GTX: 32 tiles a unit (section 6.4.1)
  EXPECT_EQ(seedUnitTiles(132), 264);
  // Bounds: 2 .. 16 blocks per SM; in between about four units per worker.
  EXPECT_EQ(autoUnitTiles(2048, 132, 16), 264);      // 2048 / 64 = 32 -> the lower bound
  EXPECT_EQ(autoUnitTiles(131072, 132, 16), 2048);   // 131072 / 64
  EXPECT_EQ(autoUnitTiles(1 << 22, 132, 16), 2112);  // the upper bound
  PlanInput in;
  in.tileCount = 100;  // fewer tiles than the lower bound: one unit of every tile
  in.smCount = 132;
  in.hardwareThreads = 16;
  PipelinePlan p = planPipeline(in);
  EXPECT_EQ(p.unitTiles, 100);
  EXPECT_EQ(p.units, 1);
  EXPECT_EQ(p.workers, 1) << "no more workers than units";
  EXPECT_EQ(p.ringSlots, p.workers + 2 * p.streams);
  in.tileCount = 32768;
  in.requestedUnitTiles = 1000;
  in.requestedWorkers = 5;
  in.requestedStreams = 3;
  in.requestedRingSlots = 2;
  p = planPipeline(in);
  EXPECT_EQ(p.unitTiles, 1000);
  EXPECT_EQ(p.units, 33);
  EXPECT_EQ(p.workers, 5);
  EXPECT_EQ(p.streams, 3);
  EXPECT_EQ(p.ringSlots, 2);
}

TEST(StreamPlan, StageOneSiteFollowsTheRates) {
  PlanInput in;
  EXPECT_EQ(chooseStage1Site(in, 16), Stage1Site::Gpu) << "nothing measured: the GPU";
  in.gpuStage2RegionsPerMs = 1000;
  in.cpuRegionsPerMsPerWorker = 50;  // 16 workers: 800 < 1000: the GPU would starve
  EXPECT_EQ(chooseStage1Site(in, 16), Stage1Site::Gpu);
  in.cpuRegionsPerMsPerWorker = 100;  // 1600 >= 1.1 * 1000: the CPU keeps up
  EXPECT_EQ(chooseStage1Site(in, 16), Stage1Site::Cpu);
  // It keeps up, but GPU stage 1 is so fast that stage 1 + stage 2 in series is still shorter
  // than stage 2 alone? Impossible: max(a, b) <= a + b, so the CPU wins whenever it keeps up.
  in.gpuStage1RegionsPerMs = 1e9;
  EXPECT_EQ(chooseStage1Site(in, 16), Stage1Site::Cpu);
}

TEST(StreamPlan, RegionSizeGrowsUntilTheCpuKeepsUp) {
  EXPECT_EQ(chooseRegionSize(4, 16, 0, 100), 4) << "not measured";
  EXPECT_EQ(chooseRegionSize(4, 16, 200, 100), 4) << "keeps up at k0";
  // CPU 100 regions/ms, GPU 300 at k0: at k = 8 the GPU needs 75 (4x fewer): keeps up.
  EXPECT_EQ(chooseRegionSize(4, 16, 100, 300), 8);
  // GPU 1000: k = 8 needs 250, k = 16 needs 62.5.
  EXPECT_EQ(chooseRegionSize(4, 16, 100, 1000), 16);
  EXPECT_EQ(chooseRegionSize(4, 8, 100, 1000), 8) << "capped at maxK";
}

// Brute force on a fine grid of the timeline.
double measureOn(const std::vector<Interval>& v, double t) {
  for (const Interval& i : v) {
    if (t >= i.first && t < i.second) return 1;
  }
  return 0;
}

TEST(StreamPlan, OverlapStatisticsMatchABruteForceTimeline) {
  std::mt19937 rng(volcast::testing::testSeed());
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Interval> a, b;
    for (int i = 0; i < 1 + int(rng() % 6); ++i) {
      const double s = u(rng);
      a.emplace_back(s, s + 0.5 * u(rng) * 0.3);
    }
    for (int i = 0; i < 1 + int(rng() % 6); ++i) {
      const double s = u(rng);
      b.emplace_back(s, s + 0.5 * u(rng) * 0.3);
    }
    const OverlapSummary s = summarizeOverlap(a, b, 0.0);
    const double h = 1e-4;
    double la = 0, lb = 0, both = 0, lastB = 0;
    for (double t = 0.5 * h; t < 12.0; t += h) {
      const double ia = measureOn(a, t), ib = measureOn(b, t);
      la += ia * h;
      lb += ib * h;
      both += ia * ib * h;
      if (ib > 0) lastB = t;
    }
    EXPECT_NEAR(s.stage1Ms, la, 2e-3);
    EXPECT_NEAR(s.stage2Ms, lb, 2e-3);
    EXPECT_NEAR(s.gpuWaitMs, lastB - lb, 3e-3);
    EXPECT_NEAR(s.overlapFraction, both / std::min(la, lb), 5e-3);
  }
  // Closed forms: stage 1 [0, 4], kernels [1, 2] and [3, 6]: busy 4, wait 2, overlap 2 / 4.
  const OverlapSummary s = summarizeOverlap({{0, 4}}, {{1, 2}, {3, 6}}, 0.0);
  EXPECT_DOUBLE_EQ(s.stage2Ms, 4.0);
  EXPECT_DOUBLE_EQ(s.gpuWaitMs, 2.0);
  EXPECT_DOUBLE_EQ(s.overlapFraction, 0.5);
  const OverlapSummary none = summarizeOverlap({}, {}, 0.0);
  EXPECT_EQ(none.stage2Ms, 0.0);
  EXPECT_EQ(none.overlapFraction, 0.0);
}

}  // namespace
}  // namespace volcast::stream
