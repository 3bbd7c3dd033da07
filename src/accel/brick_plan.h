// Stage 1 for the bricked volume: which bricks a frame needs, in which order.
//
// A brick is needed when it is not empty under the frame's TF (the OpacityRangeTable applied to
// its value range, the min-max octree node of side B) and its box meets the view frustum; for
// isosurfaces also every 26-neighbour of such a brick (a crossing next to a brick border is
// detected on the neighbour's side and refined with real values). Every other brick is either
// kBrickConstant (empty under the TF: its samples take the brick's minimum, which classifies as
// every value of the brick does) or kBrickMissing (visible under the TF but outside the view: no
// ray reaches it; if one did, it would suspend and be served by a clean-up pass).
//
// The needed bricks are sorted front to back by a visibility key that strictly increases along
// every ray: perspective, the L1 distance in brick coordinates from the eye's brick (along each
// axis a ray moves away from the eye, so |b - eye| never decreases per axis, and grows when the
// brick changes); orthographic, sum of b * sign(view direction) per axis. Passes that take the
// bricks in this order therefore never need a brick of an earlier pass again (brick_scheduler.h).
#pragma once

#include <cstdint>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "core/brick_layout.h"
#include "core/frame.h"

namespace volcast::accel {

// The bricks' value ranges (octree level with node side B) and their constants.
struct BrickRanges {
  std::vector<NodeRange> ranges;  // per brick, sample units
  std::vector<float> constants;   // per brick: its minimum (0 when not finite)

  // Throws Error(Usage) when the octree has no level of node side B for the layout.
  static BrickRanges fromOctree(const MinMaxOctree& tree, const core::BrickLayout& layout);
};

struct BrickNeeds {
  std::vector<uint32_t> needed;       // front to back
  std::vector<uint32_t> keys;         // the visibility key of each needed brick
  std::vector<uint32_t> baseEntries;  // per brick: kBrickConstant or kBrickMissing
  uint32_t tfVisible = 0;             // bricks not empty under the TF
  uint32_t inView = 0;                // of those, meeting the frustum
  uint32_t neighbours = 0;            // added around them (isosurfaces)
  double ms = 0;
};

// Whether an axis-aligned world box can hold a sample of some pixel's ray (conservative: a
// margin of two pixels; boxes reaching behind the eye plane count as visible).
bool boxMeetsFrustum(const core::CameraFrame& camera, core::Vec3 lo, core::Vec3 hi);

// The visibility key of brick b for this frame's camera (see above).
uint32_t brickVisibilityKey(const core::BrickLayout& layout, const core::FrameParams& frame,
                            core::Int3 b);

// How a GPU memory budget splits into pool slots, per-brick tables (entry, constant, request
// flag: 9 bytes a brick) and two staging buffers (an eighth of the budget each, at least one
// brick, at most 64 MiB): slots * slotBytes + tables + 2 * staging <= budget. slots is 0 when not
// even one brick fits; minimumBytes is the smallest budget that holds one.
struct BrickBudget {
  uint32_t slots = 0;
  uint64_t stagingBytes = 0;
  uint64_t slotBytes = 0;
  uint64_t tableBytes = 0;
  uint64_t minimumBytes = 0;
};
BrickBudget brickBudgetFor(uint64_t budgetBytes, const core::BrickLayout& layout,
                           uint64_t voxelBytes);

BrickNeeds planBrickNeeds(const core::BrickLayout& layout, const BrickRanges& ranges,
                          const OpacityRangeTable& table, const core::FrameParams& frame,
                          int threads = 0);

// log2 of a brick size, or -1 when it is not a power of two in 2..1024.
int brickShiftOf(int brickSize) noexcept;

}  // namespace volcast::accel
