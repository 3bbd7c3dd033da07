// CPU stage 1 of the streaming pipeline, unit by unit: one accel::WorklistBuilder per worker
// (they are not reentrant), each unit's lists copied into its ring slot for the frame loop
// (src/stream/frame_loop.h).
#pragma once

#include <memory>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "core/frame.h"
#include "stream/frame_result.h"

namespace volcast {

class UnitListBuilders {
 public:
  // Builders for `workers` workers, over the octree (which must stay where it is).
  void ensure(int workers, const accel::MinMaxOctree& octree);
  // A new volume: builders are made afresh for its octree.
  void clear() noexcept;

  // The frame loop's stage 1 for this frame; the references must outlive the frame.
  stream::UnitBuildFn forFrame(const core::FrameParams& frame,
                               const accel::OpacityRangeTable& ranges,
                               const accel::WorklistBuildOptions& options);

 private:
  stream::UnitFill build(int worker, stream::UnitRange range, const stream::UnitSlot& slot,
                         const core::FrameParams& frame, const accel::OpacityRangeTable& ranges,
                         const accel::WorklistBuildOptions& options);

  std::vector<std::unique_ptr<accel::WorklistBuilder>> builders_;
  std::vector<accel::Worklist> lists_;
};

}  // namespace volcast
