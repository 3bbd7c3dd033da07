// The device side of the streaming pipeline, as the CUDA-free frame loop (frame_loop.h) drives
// it: a ring of host slots that stage 1 fills, the upload of a unit's lists into the device's
// store, the launch of a unit's tiles on one of a few queues, and the events between them.
// src/cuda/streaming_renderer.h implements it with pinned buffers, a copy stream, compute
// streams and CUDA events; the CPU tests implement it in host memory.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/worklist.h"
#include "stream/pipeline_plan.h"

namespace volcast::stream {

// A ring slot as stage 1 sees it: host arrays sized for one unit.
struct UnitSlot {
  uint32_t* regionBegin = nullptr;  // regionCapacity entries (unit regions + 1)
  core::RaySegment* segments = nullptr;
  std::size_t regionCapacity = 0;
  std::size_t segmentCapacity = 0;  // unit regions * maxSegmentsPerRegion
};

// A unit's copy and render on the device's clock: milliseconds since the frame's start event.
struct UnitTimes {
  double copyStartMs = 0, copyEndMs = 0;
  double kernelStartMs = 0, kernelEndMs = 0;
};

struct FrameEnd {
  uint64_t samples = 0;   // volume samples the frame's launches took
  double downloadMs = 0;  // the image's copy to the host (0 when nothing was launched)
};

class StreamDevice {
 public:
  virtual ~StreamDevice() = default;

  // Starts a frame of `units` units rendered on `queues` queues: counters cleared, every queue
  // waiting for the frame's start event, which has fired when this returns (the frame's time 0).
  virtual void beginFrame(int units, int queues) = 0;
  // Segments per tile a launch keeps on chip; a tile with more reads its lists in place.
  virtual int sharedSegmentRoom() const = 0;

  // A frame that builds its lists: `slots` ring slots for units of `unitRegions` regions of at
  // most `maxSegmentsPerRegion` segments, room for `frameRegions` regions' lists on the device;
  // the lists kept from the last frame are dropped.
  virtual void prepareLists(int units, int slots, std::size_t unitRegions, int maxSegmentsPerRegion,
                            std::size_t frameRegions) = 0;
  virtual UnitSlot slot(int slot) = 0;
  // Worker thread: blocks until the device no longer reads the slot.
  virtual void waitSlotFree(int slot) = 0;
  // Queues the copy of a slot's lists (`regions` regions, `segments` segments) into the unit's
  // place on the device; the slot is free again once the copy has been done.
  virtual void uploadUnit(int unit, int slot, std::size_t regions, uint64_t segments) = 0;

  // Queues the render of the unit's tiles from its lists on the device, on queue `queue`, after
  // the unit's upload when `afterUpload` (else from the lists kept from the last frame).
  virtual void launchUnit(int unit, UnitRange range, int queue, bool afterUpload,
                          uint32_t maxTileSegments) = 0;
  // The background into the tiles of a unit that has nothing to render (no render launch).
  virtual void fillUnit(UnitRange range) = 0;
  // Waits for every queue and the copies; the image into rgba (null: left on the device), the
  // background when nothing was launched.
  virtual FrameEnd endFrame(int queues, bool anyLaunch, float* rgba) = 0;
  // After endFrame: a launched unit's times (the copy's only when it was uploaded this frame).
  virtual UnitTimes unitTimes(int unit, bool uploaded) = 0;
};

}  // namespace volcast::stream
