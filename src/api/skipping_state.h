// What the frame conductor keeps per volume for empty-space skipping: the min-max octree (built
// the first time a frame or a target needs it), the opacity range table of the last TF
// (accel/opacity_range_cache.h) and the whole-frame work lists of CPU stage 1.
#pragma once

#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_cache.h"
#include "accel/worklist_builder.h"
#include "core/frame.h"
#include "volcast/volume.h"

namespace volcast {

class SkippingState {
 public:
  SkippingState() = default;
  // The builder points at octree_: neither may move.
  SkippingState(const SkippingState&) = delete;
  SkippingState& operator=(const SkippingState&) = delete;

  // A new volume (or none): nothing is built for it yet.
  void reset(const Volume* volume);

  // The octree, built on the first call (threads: 0 = all hardware threads).
  const accel::MinMaxOctree& octree(int threads = 0);
  // The range table of the frame's baked TF, from the octree.
  const accel::OpacityRangeTable& ranges(const std::vector<core::Vec4>& table,
                                         const core::MarchParams& march);
  // Stage 1 of every tile of the frame on CPU threads; the lists stay here until the next build.
  accel::WorklistBuildStats buildLists(const core::FrameParams& frame,
                                       const accel::OpacityRangeTable& ranges,
                                       const accel::WorklistBuildOptions& options);
  const accel::Worklist& lists() const noexcept { return lists_; }

 private:
  const Volume* volume_ = nullptr;
  accel::MinMaxOctree octree_;
  accel::OpacityRangeCache ranges_;
  accel::WorklistBuilder builder_{octree_};
  accel::Worklist lists_;
};

}  // namespace volcast
