// The streaming pipeline's arithmetic, free of CUDA (the CPU tests check it): how a frame's
// tiles are cut into units, the automatic choice of unit size, stage-1 threads, k and where
// stage 1 runs. The interval algebra behind the per-frame statistics is overlap.h.
#pragma once

#include <algorithm>

namespace volcast::stream {

// ---------------------------------------------------------------------------------------------
// Units: consecutive tile ranges of unitTiles tiles; the last one may be shorter.

struct UnitRange {
  int tileBegin = 0;
  int tileEnd = 0;
  int tiles() const noexcept { return tileEnd - tileBegin; }
};

inline int unitCount(int tileCount, int unitTiles) noexcept {
  if (tileCount <= 0 || unitTiles <= 0) return 0;
  return int(((long long)tileCount + unitTiles - 1) / unitTiles);
}

inline UnitRange unitRange(int unit, int tileCount, int unitTiles) noexcept {
  const long long b = (long long)unit * unitTiles;
  const long long e = std::min<long long>(b + unitTiles, tileCount);
  return UnitRange{int(std::min<long long>(b, tileCount)), int(e)};
}

// The seed's rule (section 6.4.1): a unit gives every multiprocessor two blocks.
inline int seedUnitTiles(int smCount) noexcept {
  return 2 * std::max(1, smCount);
}

// ---------------------------------------------------------------------------------------------
// The automatic plan.
//
// Rates are in regions per millisecond: stage 1 builds regions (one traversal or four corner
// rays each), stage 2 consumes them (k*k pixels each). Stage 1 on the CPU keeps up when
// workers * perWorkerRate >= gpuRate; the GPU then never waits except for the first unit.

struct PlanInput {
  int tileCount = 0;
  int smCount = 1;
  int hardwareThreads = 1;
  int requestedUnitTiles = 0;  // 0 = automatic
  int requestedWorkers = 0;    // 0 = automatic
  int requestedStreams = 0;    // 0 = automatic
  int requestedRingSlots = 0;  // 0 = automatic
  // Measured on earlier frames of this renderer (0 = not measured yet).
  double cpuRegionsPerMsPerWorker = 0;
  double gpuStage1RegionsPerMs = 0;
  double gpuStage2RegionsPerMs = 0;
};

struct PipelinePlan {
  int unitTiles = 0;
  int units = 0;
  int workers = 1;
  int streams = 2;
  int ringSlots = 4;
};

// Units: at least the seed's 2 blocks per SM (a launch fills the card), at most 16 per SM (a
// full wave of 128-thread blocks on a Hopper SM), and otherwise about four units per worker so
// that the workers stay busy and the last unit's exposed stage-1 time stays short.
inline int autoUnitTiles(int tileCount, int smCount, int workers) noexcept {
  const int lo = seedUnitTiles(smCount), hi = 16 * std::max(1, smCount);
  const int perWorker = int(((long long)tileCount + 4LL * workers - 1) / (4LL * workers));
  return std::clamp(perWorker, lo, hi);
}

inline PipelinePlan planPipeline(const PlanInput& in) {
  PipelinePlan p;
  p.workers = in.requestedWorkers > 0 ? in.requestedWorkers : std::max(1, in.hardwareThreads);
  p.streams = in.requestedStreams > 0 ? in.requestedStreams : 2;
  p.unitTiles = in.requestedUnitTiles > 0 ? in.requestedUnitTiles
                                          : autoUnitTiles(in.tileCount, in.smCount, p.workers);
  p.unitTiles = std::max(1, std::min(p.unitTiles, std::max(1, in.tileCount)));
  p.units = unitCount(in.tileCount, p.unitTiles);
  // No more workers than units: an idle worker only holds a slot.
  p.workers = std::max(1, std::min(p.workers, std::max(1, p.units)));
  p.ringSlots = in.requestedRingSlots > 0 ? in.requestedRingSlots : p.workers + 2 * p.streams;
  return p;
}

// Where stage 1 should run for the next frame. Without measurements: the GPU (what the bench
// measured on the H100, docs/performance.md). With them: the CPU only if its workers keep up
// with stage 2 with a margin, and it is then no slower than GPU stage 1 plus stage 2 in series.
enum class Stage1Site { Cpu, Gpu };
inline Stage1Site chooseStage1Site(const PlanInput& in, int workers, double margin = 1.1) {
  if (in.cpuRegionsPerMsPerWorker <= 0 || in.gpuStage2RegionsPerMs <= 0) return Stage1Site::Gpu;
  const double cpuRate = in.cpuRegionsPerMsPerWorker * workers;
  if (cpuRate < margin * in.gpuStage2RegionsPerMs) return Stage1Site::Gpu;
  if (in.gpuStage1RegionsPerMs > 0) {
    // Pipelined CPU: max(stage 1, stage 2) per region; GPU: stage 1 + stage 2 in series.
    const double cpuTime = std::max(1.0 / cpuRate, 1.0 / in.gpuStage2RegionsPerMs);
    const double gpuTime = 1.0 / in.gpuStage1RegionsPerMs + 1.0 / in.gpuStage2RegionsPerMs;
    return cpuTime <= gpuTime ? Stage1Site::Cpu : Stage1Site::Gpu;
  }
  return Stage1Site::Cpu;
}

// Conservative mode (k does not change the image): the smallest k of {k0, 2 k0, 4 k0, ...}
// (at most maxK) at which the CPU workers keep up. A region of k x k pixels needs one traversal,
// so the stage-1 rate in pixels grows as k^2 while stage 2's per-pixel rate stays (about) the
// same. Returns k0 when nothing is measured yet.
inline int chooseRegionSize(int k0, int maxK, double cpuRegionsPerMsAtK0,
                            double gpuRegionsPerMsAtK0, double margin = 1.1) {
  if (cpuRegionsPerMsAtK0 <= 0 || gpuRegionsPerMsAtK0 <= 0) return k0;
  int k = k0;
  while (k * 2 <= maxK) {
    const double s = double(k) / double(k0);
    // At k the GPU consumes regions s^2 times slower, the CPU builds them at the same rate.
    if (cpuRegionsPerMsAtK0 >= margin * gpuRegionsPerMsAtK0 / (s * s)) break;
    k *= 2;
  }
  return k;
}

}  // namespace volcast::stream
