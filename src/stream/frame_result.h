// What stage 1 reports of a unit, and what a streamed frame did, unit by unit: the result of the
// frame loop (frame_loop.h) and of the GPU-stage-1 path (src/cuda/streaming_renderer.h).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "stream/pipeline_plan.h"
#include "stream/stream_device.h"

namespace volcast::stream {

// What a unit's stage 1 reports: it has written regionBegin[0 .. regions] (regionBegin[0] == 0,
// offsets into the slot's segments) and `segments` segments.
struct UnitFill {
  uint64_t segments = 0;
  uint64_t rays = 0;  // traversals
  double insideLength = 0, listedLength = 0;
};

// Stage 1 of the tiles [range.tileBegin, range.tileEnd) into the slot (a worker thread).
using UnitBuildFn = std::function<UnitFill(int worker, UnitRange range, const UnitSlot& slot)>;

struct UnitRecord {
  int unit = 0;
  UnitRange range;
  int worker = -1;
  uint64_t segments = 0, rays = 0;
  bool launched = false;
  double buildStartMs = 0, buildEndMs = 0;
  double copyStartMs = 0, copyEndMs = 0;
  double kernelStartMs = 0, kernelEndMs = 0;
};

struct StreamFrameResult {
  std::vector<UnitRecord> units;
  PipelinePlan plan;
  bool reused = false;
  bool serial = false;
  bool gpuStage1 = false;
  double stage1WallMs = 0, stage1CpuMs = 0, stage2Ms = 0, copyMs = 0, downloadMs = 0;
  double gpuWaitMs = 0, overlapFraction = 0, frameMs = 0;
  uint64_t samples = 0, rays = 0, segments = 0, regions = 0;
  double insideLength = 0, listedLength = 0;
  int unitsLaunched = 0;
  int tilesFromGlobal = 0;
};

}  // namespace volcast::stream
