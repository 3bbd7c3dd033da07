// The streaming pipeline's frame loop, free of CUDA (the seed's section 6.4, Fig. 6.5): stage-1
// workers fill units of N tiles into a ring of host slots (pipeline_scheduler.h); the calling
// thread queues each filled unit's upload and launch on the device (stream_device.h) as soon as
// it is ready, while the workers build the next units; the image comes back once per frame. The
// device keeps the lists, so a frame with the same camera and TF renders from them again
// without stage 1 or copies. Also the serial baseline: every unit's stage 1 and upload first,
// then the launches.
#pragma once

#include <memory>
#include <vector>

#include "stream/frame_result.h"
#include "stream/pipeline_plan.h"
#include "stream/stream_device.h"

namespace volcast::stream {

class UnitScheduler;

struct FrameLoopInput {
  PipelinePlan plan;
  int tileCount = 0;
  int regionsPerTile = 0;
  int maxSegmentsPerRegion = 0;
  bool serial = false;  // every unit's stage 1 and upload before the first launch
  // The caller found camera, TF and options unchanged since the last frame run with the same
  // plan: the device's kept lists are rendered again without stage 1.
  bool reuse = false;
  float* rgba = nullptr;  // width * height * 4 floats, or null to leave the image on the device
};

class FrameLoop {
 public:
  FrameLoop();
  ~FrameLoop();
  FrameLoop(const FrameLoop&) = delete;
  FrameLoop& operator=(const FrameLoop&) = delete;

  // One frame through `device`, stage 1 by `build` on the plan's workers.
  StreamFrameResult run(StreamDevice& device, const FrameLoopInput& input,
                        const UnitBuildFn& build);

  // Forget the lists kept for reuse (a new volume).
  void invalidate() noexcept { kept_.valid = false; }

 private:
  class Run;

  // What the device holds of the last frame's units (their launches need no more).
  struct KeptUnit {
    uint64_t segments = 0;
    uint32_t maxTile = 0;  // segments of the unit's longest tile
  };
  struct Kept {
    std::vector<KeptUnit> units;
    bool valid = false;
    int unitTiles = 0, tiles = 0, regionsPerTile = 0;
  };

  std::unique_ptr<UnitScheduler> scheduler_;
  Kept kept_;
};

}  // namespace volcast::stream
