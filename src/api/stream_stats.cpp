#include "api/stream_stats.h"

namespace volcast {

namespace {

// UnitTiming's fields in their order.
UnitTiming timingOf(const stream::UnitRecord& u) {
  return UnitTiming{u.unit,        u.range.tileBegin, u.range.tileEnd, u.worker,
                    u.segments,    u.launched,        u.buildStartMs,  u.buildEndMs,
                    u.copyStartMs, u.copyEndMs,       u.kernelStartMs, u.kernelEndMs};
}

}  // namespace

void reportStreamFrame(const stream::StreamFrameResult& r, RenderStats& st) {
  StreamingStats& s = st.streaming;
  s.reused = r.reused;
  s.units = r.plan.units;
  s.unitsLaunched = r.unitsLaunched;
  s.unitTiles = r.plan.unitTiles;
  s.workers = r.plan.workers;
  s.ringSlots = r.plan.ringSlots;
  s.streams = r.plan.streams;
  s.stage1WallMs = r.stage1WallMs;
  s.stage1CpuMs = r.stage1CpuMs;
  s.stage2Ms = r.stage2Ms;
  s.copyMs = r.copyMs;
  s.downloadMs = r.downloadMs;
  s.gpuWaitMs = r.gpuWaitMs;
  s.overlapFraction = r.overlapFraction;
  s.stage1Rays = r.rays;
  s.regions = r.regions;
  s.segments = r.segments;
  s.timeline.clear();
  for (const stream::UnitRecord& u : r.units)
    s.timeline.push_back(timingOf(u));
  st.stage1Ms = r.stage1WallMs;
  st.stage2Ms = r.stage2Ms;
  st.samples = r.samples;
  st.threads = r.plan.workers;
  st.skippedFraction = r.insideLength > 0 ? 1.0 - r.listedLength / r.insideLength : 0.0;
}

}  // namespace volcast
