#include "api/skipping_state.h"

#include "volcast/error.h"

namespace volcast {

void SkippingState::reset(const Volume* volume) {
  volume_ = volume;
  octree_ = accel::MinMaxOctree();
  ranges_.invalidate();
  builder_ = accel::WorklistBuilder(octree_);
  lists_ = accel::Worklist();
}

const accel::MinMaxOctree& SkippingState::octree(int threads) {
  if (octree_.empty()) {
    if (!volume_) throw Error(ErrorKind::Usage, "empty-space skipping: no volume was set");
    octree_ = accel::MinMaxOctree::build(*volume_, accel::MinMaxOctree::kDefaultLeafSize, threads);
  }
  return octree_;
}

const accel::OpacityRangeTable& SkippingState::ranges(const std::vector<core::Vec4>& table,
                                                      const core::MarchParams& march) {
  return ranges_.get(table, march, octree().finiteMagnitude());
}

accel::WorklistBuildStats SkippingState::buildLists(const core::FrameParams& frame,
                                                    const accel::OpacityRangeTable& ranges,
                                                    const accel::WorklistBuildOptions& options) {
  octree();
  return builder_.build(frame, ranges, 0, frame.tiles.tileCount(), options, lists_);
}

}  // namespace volcast
