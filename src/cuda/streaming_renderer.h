// The streaming model on the GPU (the seed's section 6.4, Fig. 6.5): stage-1 workers fill units
// of N tiles into a ring of pinned host buffers; each unit's lists go to the device on a copy
// stream and its tiles are rendered on one of a few compute streams as soon as the copy's event
// fires, while the workers build the next units; the image comes back once per frame. The lists
// stay on the device, so a frame with the same camera and TF renders from them again without
// stage 1 or copies. Also: the serial baseline (every unit's stage 1 first, then the renders)
// and the GPU-stage-1 path (gpu_worklist_builder.h, then one launch over every tile).
// Free of CUDA headers: the api layer calls it with the host compiler.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/frame.h"
#include "core/worklist.h"
#include "cuda/cuda_renderer.h"
#include "cuda/gpu_worklist_builder.h"
#include "stream/pipeline_plan.h"

namespace volcast::cuda {

using stream::PipelinePlan;
using stream::UnitRange;

// A ring slot as stage 1 sees it: pinned host arrays sized for one unit.
struct UnitSlot {
  uint32_t* regionBegin = nullptr;  // regionCapacity entries (unit regions + 1)
  core::RaySegment* segments = nullptr;
  std::size_t regionCapacity = 0;
  std::size_t segmentCapacity = 0;  // unit regions * maxSegmentsPerRegion
};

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

class StreamingRenderer {
 public:
  // Renders with gpu's volume and table. The FrameRenderer must outlive this object.
  explicit StreamingRenderer(FrameRenderer& gpu);
  ~StreamingRenderer();
  StreamingRenderer(const StreamingRenderer&) = delete;
  StreamingRenderer& operator=(const StreamingRenderer&) = delete;

  // Stage 1 on the CPU through `build`, pipelined (or serial) per the plan. reuse: the caller
  // found camera, TF and options unchanged since the last frame rendered by this method with
  // the same plan; the lists on the device are then rendered again without stage 1.
  // rgba: width * height * 4 floats, or null to leave the image on the device.
  StreamFrameResult renderCpuStage1(const core::FrameParams& frame, const core::Vec4* table,
                                    int tableSize, const KernelOptions& kernel,
                                    const PipelinePlan& plan, int maxSegmentsPerRegion,
                                    const UnitBuildFn& build, bool serial, bool reuse, float* rgba);

  // Stage 1 on the GPU (the builder must hold the frame volume's octree), then one launch over
  // every tile. reuse: render the builder's last lists again.
  StreamFrameResult renderGpuStage1(const core::FrameParams& frame, const core::Vec4* table,
                                    int tableSize, const KernelOptions& kernel,
                                    GpuWorklistBuilder& builder, const RangeTableUpload& ranges,
                                    GpuEssMode mode, int maxSegmentsPerRegion, bool reuse,
                                    float* rgba);

  // Forget the lists kept for reuse (a new volume).
  void invalidate() noexcept;

  const DeviceInfo& device() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every pixel the background, as a render with empty lists writes it (tests, and frames whose
// TF makes every node empty: nothing is launched).
void fillBackground(const core::FrameParams& frame, float* rgba);

}  // namespace volcast::cuda
