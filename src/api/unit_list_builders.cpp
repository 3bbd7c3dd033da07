#include "api/unit_list_builders.h"

#include <cstring>

#include "volcast/error.h"

namespace volcast {

void UnitListBuilders::ensure(int workers, const accel::MinMaxOctree& octree) {
  while (int(builders_.size()) < workers) {
    builders_.push_back(std::make_unique<accel::WorklistBuilder>(octree));
    lists_.emplace_back();
  }
}

void UnitListBuilders::clear() noexcept {
  builders_.clear();
  lists_.clear();
}

stream::UnitBuildFn UnitListBuilders::forFrame(const core::FrameParams& frame,
                                               const accel::OpacityRangeTable& ranges,
                                               const accel::WorklistBuildOptions& options) {
  return [this, &frame, &ranges, &options](int w, stream::UnitRange range,
                                           const stream::UnitSlot& slot) {
    return build(w, range, slot, frame, ranges, options);
  };
}

stream::UnitFill UnitListBuilders::build(int worker, stream::UnitRange range,
                                         const stream::UnitSlot& slot,
                                         const core::FrameParams& frame,
                                         const accel::OpacityRangeTable& ranges,
                                         const accel::WorklistBuildOptions& options) {
  accel::Worklist& list = lists_[size_t(worker)];
  const accel::WorklistBuildStats bs = builders_[size_t(worker)]->build(
      frame, ranges, range.tileBegin, range.tileEnd, options, list);
  if (list.regionBegin.size() > slot.regionCapacity ||
      list.segments.size() > slot.segmentCapacity) {
    throw Error(ErrorKind::Runtime, "streaming: a unit's lists exceed its ring slot");
  }
  std::memcpy(slot.regionBegin, list.regionBegin.data(),
              list.regionBegin.size() * sizeof(uint32_t));
  if (!list.segments.empty()) {
    std::memcpy(slot.segments, list.segments.data(),
                list.segments.size() * sizeof(core::RaySegment));
  }
  stream::UnitFill fill;
  fill.segments = list.segments.size();
  fill.rays = bs.rays;
  fill.insideLength = bs.insideLength;
  fill.listedLength = bs.listedLength;
  return fill;
}

}  // namespace volcast
