// Per frame (TF, mode, iso value): one byte per octree leaf that tells the fast path whether a
// sample taken inside the leaf can change the image -- the same question stage 1 asks
// (accel::OpacityRangeTable::needed), answered per leaf so that a ray packet can skip empty
// leaves as it marches, without work lists:
//   kNeeded:    a sample here may change the image;
//   kSkipBelow: it cannot (DVR: zero opacity; MIP: below every visible value), and in iso mode
//               every value here is below the iso value;
//   kSkipAbove: iso mode: every value here is above the iso value.
// A sample at index-space point p reads the cell floor(p) (clamped to the volume), and the cell's
// eight voxels lie in the leaf (floor(p) >> log2 B) (clamped to the leaf grid), whose range
// holds them (MinMaxOctree), so the class of that leaf is the class of the sample. The same holds
// for the octree's coarser levels (a node's range is the union of its leaves'), which the grid
// keeps up to kLevels: a packet in a large empty node jumps over all of it at once. A leaf's byte
// also holds, in bits 2-4, the coarsest level whose node around it is not kNeeded either (0:
// the leaf alone), so that a jump reads one byte per lane (0 stays "needed").
#pragma once

#include <cstdint>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "core/vec.h"

namespace volcast::cpu {

struct SkipGrid {
  static constexpr uint8_t kNeeded = 0, kSkipBelow = 1, kSkipAbove = 2;
  static constexpr int kLevels = 6;
  static constexpr uint8_t kClassMask = 3;  // the class bits of a leaf's byte
  static constexpr int kCoarsestShift = 2;  // where the leaf's coarsest empty level sits
  // Per level (0: the leaves), x-fastest over the nodes, plus 3 bytes for 32-bit loads.
  std::vector<uint8_t> cls[kLevels];
  core::Int3 dims[kLevels];  // nodes per axis
  int levels = 0;            // levels held (fewer when the octree has fewer)
  int shift = 0;             // log2 of the leaf side B
  bool usable = false;       // false: B is not a power of two (the fast path then skips nothing)
  size_t skippable = 0;      // leaves whose class is not kNeeded

  // Rebuilds cls for this table (the octree's level 0 against the range table).
  void build(const accel::MinMaxOctree& tree, const accel::OpacityRangeTable& table, float isoValue,
             int threads = 0);

 private:
  void markCoarsestLevels();
};

}  // namespace volcast::cpu
