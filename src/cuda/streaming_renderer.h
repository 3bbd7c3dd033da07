// The streaming pipeline's device side on the GPU (src/stream/stream_device.h): a ring of pinned
// host slots, a copy stream, a few compute streams and per-unit events, the device store that
// keeps a frame's lists for reuse, and the launches. The CUDA-free frame loop
// (src/stream/frame_loop.h) drives it, unit by unit. Also the GPU-stage-1 path
// (gpu_worklist_builder.h, then one launch over every tile).
// Free of CUDA headers: the api layer calls it with the host compiler.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/frame.h"
#include "cuda/cuda_renderer.h"
#include "cuda/gpu_worklist_builder.h"
#include "stream/frame_result.h"
#include "stream/stream_device.h"

namespace volcast::cuda {

class StreamingRenderer final : public stream::StreamDevice {
 public:
  // Renders with gpu's volume and table. The FrameRenderer must outlive this object.
  explicit StreamingRenderer(FrameRenderer& gpu);
  ~StreamingRenderer() override;
  StreamingRenderer(const StreamingRenderer&) = delete;
  StreamingRenderer& operator=(const StreamingRenderer&) = delete;

  // Before the frame loop runs a frame: checks the frame, uploads the table (and the strict
  // path's linear volume when needed) and sizes the launches.
  void prepareFrame(const core::FrameParams& frame, const core::Vec4* table, int tableSize,
                    const KernelOptions& kernel);

  // stream::StreamDevice, for the frame prepared last.
  void beginFrame(int units, int queues) override;
  int sharedSegmentRoom() const override;
  void prepareLists(int units, int slots, std::size_t unitRegions, int maxSegmentsPerRegion,
                    std::size_t frameRegions) override;
  stream::UnitSlot slot(int slot) override;
  void waitSlotFree(int slot) override;
  void uploadUnit(int unit, int slot, std::size_t regions, uint64_t segments) override;
  void launchUnit(int unit, stream::UnitRange range, int queue, bool afterUpload,
                  uint32_t maxTileSegments) override;
  void fillUnit(stream::UnitRange range) override;
  stream::FrameEnd endFrame(int queues, bool anyLaunch, float* rgba) override;
  stream::UnitTimes unitTimes(int unit, bool uploaded) override;

  // Stage 1 on the GPU (the builder must hold the frame volume's octree), then one launch over
  // every tile. reuse: render the builder's last lists again. rgba: width * height * 4 floats,
  // or null to leave the image on the device.
  stream::StreamFrameResult renderGpuStage1(const core::FrameParams& frame, const core::Vec4* table,
                                            int tableSize, const KernelOptions& kernel,
                                            GpuWorklistBuilder& builder,
                                            const RangeTableUpload& ranges, GpuEssMode mode,
                                            int maxSegmentsPerRegion, bool reuse, float* rgba);

  // Forget the GPU builder's lists kept for reuse (a new volume; the frame loop forgets its own).
  void invalidate() noexcept;

  const DeviceInfo& device() const noexcept;

 private:
  // The GPU-stage-1 frame's one launch (when the lists have segments), its counters and image;
  // the launch's times into rec. Returns the download's milliseconds.
  double renderGpuLists(const GpuBuildResult& lists, stream::UnitRecord& rec, double stage1Ms,
                        float* rgba);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every pixel the background, as a render with empty lists writes it (tests, and frames whose
// TF makes every node empty: nothing is launched).
void fillBackground(const core::FrameParams& frame, float* rgba);

}  // namespace volcast::cuda
