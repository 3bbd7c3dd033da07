#include "api/stream_stats.h"

namespace volcast {

namespace {

UnitTiming timingOf(const stream::UnitRecord& u) {
  UnitTiming t;
  t.unit = u.unit;
  t.tileBegin = u.range.tileBegin;
  t.tileEnd = u.range.tileEnd;
  t.worker = u.worker;
  t.segments = u.segments;
  t.launched = u.launched;
  t.buildStartMs = u.buildStartMs;
  t.buildEndMs = u.buildEndMs;
  t.copyStartMs = u.copyStartMs;
  t.copyEndMs = u.copyEndMs;
  t.kernelStartMs = u.kernelStartMs;
  t.kernelEndMs = u.kernelEndMs;
  return t;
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
