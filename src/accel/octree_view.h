// Plain views of stage 1's two inputs, host + device (VOLCAST_HD), free of std containers: the
// min-max octree's node pyramid and the opacity range table's rule. accel::MinMaxOctree and
// accel::OpacityRangeTable own the memory on the host; cuda::GpuWorklistBuilder points the same
// views at device copies. Both stage-1 builders traverse through these, so one answer serves both.
#pragma once

#include <cstdint>

#include "core/aabb.h"
#include "core/classify.h"
#include "core/frame.h"
#include "core/platform.h"
#include "core/vec.h"

namespace volcast::accel {

struct NodeRange {
  float lo;
  float hi;
};
static_assert(sizeof(NodeRange) == 8);

inline constexpr int kOctreeMaxLevels = 24;

// The pyramid of x-fastest node grids (level 0 the leaves), concatenated.
struct OctreeView {
  const NodeRange* nodes = nullptr;
  int levels = 0;
  int leafSize = 8;
  core::Int3 dims;  // volume dims
  core::Int3 levelDims[kOctreeMaxLevels];
  uint64_t levelOffset[kOctreeMaxLevels] = {};

  VOLCAST_HDI const NodeRange* levelData(int level) const { return nodes + levelOffset[level]; }
  VOLCAST_HDI NodeRange range(int level, int x, int y, int z) const {
    const core::Int3 d = levelDims[level];
    return *(levelData(level) +
             ((unsigned long long)z * unsigned(d.y) + unsigned(y)) * unsigned(d.x) + unsigned(x));
  }
  VOLCAST_HDI int nodeSide(int level) const { return leafSize << level; }
  VOLCAST_HDI static int clampHi(int i, int side, int n) {
    const long long hi = (long long)(i + 1) * side;
    return hi < n - 1 ? int(hi) : n - 1;
  }
  // A node's index-space box: [i * side, min((i + 1) * side, n - 1)] per axis.
  VOLCAST_HDI core::Aabb nodeBox(int level, int x, int y, int z) const {
    const int s = nodeSide(level);
    return core::Aabb{core::make3(float(x * s), float(y * s), float(z * s)),
                      core::make3(float(clampHi(x, s, dims.x)), float(clampHi(y, s, dims.y)),
                                  float(clampHi(z, s, dims.z)))};
  }
};

// "Can a sample whose value lies in [lo, hi] change the image?" (opacity_range_table.h says
// why each rule holds). Two forms that give the same answers: a prefix count of visible table
// entries (any table), or, when the answer is monotone, four value thresholds (two compares).
struct RangeTableView {
  const int32_t* prefix = nullptr;  // size + 1 entries: visible entries among [0, i)
  int size = 0;
  int firstVisible = 0;  // size when none is visible
  core::Mode mode = core::Mode::Dvr;
  float windowLo = 0, windowInvWidth = 1, iso = 0, eps = 1e-5f;
  bool thresholds = false;  // needed <=> lo <= neededLoMax && hi >= neededHiMin (NaN: never)
  float neededLoMax = 0, neededHiMin = 0, fullLoMin = 0, fullHiMax = 0;

  // The first table entry a value reaches through the interpolated lookup (the same float
  // arithmetic as core::lookupTable after core::normalizeScalar); the last is one more.
  VOLCAST_HDI int entryIndex(float v) const {
    const float x = core::normalizeScalar(v, windowLo, windowInvWidth) * float(size - 1);
    const int i = int(x);
    return i > size - 2 ? size - 2 : i;
  }
  VOLCAST_HDI int visibleBetween(int a, int b) const { return *(prefix + b + 1) - *(prefix + a); }

  VOLCAST_HDI bool needed(NodeRange r) const {
    if (thresholds) return r.lo <= neededLoMax && r.hi >= neededHiMin;
    switch (mode) {
      case core::Mode::Dvr:
        return visibleBetween(entryIndex(r.lo - eps), entryIndex(r.hi + eps) + 1) > 0;
      case core::Mode::Mip:
        return entryIndex(r.hi + eps) + 1 >= firstVisible;
      default:
        return r.lo - eps <= iso && r.hi + eps >= iso;
    }
  }

  // Every sub-range is needed: a node may be emitted whole, without descending.
  VOLCAST_HDI bool fullyNeeded(NodeRange r) const {
    if (thresholds) return r.lo >= fullLoMin && r.hi <= fullHiMax;
    switch (mode) {
      case core::Mode::Dvr: {
        const int a = entryIndex(r.lo - eps), b = entryIndex(r.hi + eps) + 1;
        return visibleBetween(a, b) == b - a + 1;
      }
      case core::Mode::Mip:
        return entryIndex(r.lo + eps) + 1 >= firstVisible;
      default:
        return false;
    }
  }
};

}  // namespace volcast::accel
