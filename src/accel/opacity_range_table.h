// "Can a sample whose value lies in [lo, hi] change the image?" in O(1), for the frame's baked TF
// and mode. Rebuilt per TF edit (microseconds for 1024 entries); the octree is never touched.
//
// The renderer looks a value v up as x = normalizeScalar(v) * (n - 1), i = min(int(x), n - 2),
// lerp(table[i], table[i + 1]); a value range therefore reaches the entries
// [i(lo), i(hi) + 1] (one entry wider than the range, because of the interpolation). Emptiness
// per mode:
//   DVR: no reachable entry has opacity > 0 (samples of zero opacity are never composited);
//   MIP: the range does not reach the lowest visible entry: max over the ray is all MIP keeps, so
//        a node whose max lies below every visible value can never hold the visible maximum;
//   iso: iso lies outside [lo, hi] (a crossing needs a value on the surface between samples).
// Ranges are first widened by epsilon() = 1e-5 * max(1, the volume's largest |value|): float
// trilinear interpolation may leave the exact hull of its eight voxels by a few ulps of that.
//
// Answering: a prefix count over "entry visible" gives any range's answer with two lookups. When
// the visible entries form one run (or for MIP and iso, always) the answer is monotone in lo and
// in hi separately, and the table stores the two value thresholds instead (found once per build
// by bisection over the floats, with the very same entry arithmetic), so a query is two compares.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/octree_view.h"
#include "core/integrate.h"

namespace volcast::accel {

class OpacityRangeTable {
 public:
  OpacityRangeTable() = default;
  // table: the frame's baked table (size >= 2 entries); march: mode, window and iso value;
  // valueMagnitude: the largest finite |value| of the volume in sample units
  // (MinMaxOctree::finiteMagnitude(); 1 covers every integer voxel type).
  static OpacityRangeTable build(const core::Vec4* table, int size, const core::MarchParams& march,
                                 float valueMagnitude = 1.0f);

  // Some sample with a value in the range may change the image.
  bool needed(NodeRange r) const noexcept { return view().needed(r); }

  // Every sub-range of the range is needed: a node may be emitted whole, without descending
  // (the union of its leaves' boxes is its box, so nothing is lost).
  bool fullyNeeded(NodeRange r) const noexcept { return view().fullyNeeded(r); }

  // The plain view stage 1 traverses (valid while the table lives and is not rebuilt).
  RangeTableView view() const noexcept {
    RangeTableView v = rule_;
    v.prefix = prefix_.data();
    return v;
  }

  core::Mode mode() const noexcept { return rule_.mode; }
  int size() const noexcept { return rule_.size; }
  float epsilon() const noexcept { return rule_.eps; }
  bool usesThresholds() const noexcept { return rule_.thresholds; }
  // With thresholds: a range is needed iff lo <= neededLoMax() and hi >= neededHiMin() (NaN:
  // never); for one value v, iff neededHiMin() <= v <= neededLoMax().
  float neededLoMax() const noexcept { return rule_.neededLoMax; }
  float neededHiMin() const noexcept { return rule_.neededHiMin; }
  // Index of the first visible table entry (size() when none is visible).
  int firstVisible() const noexcept { return rule_.firstVisible; }

  // First and last table entry a value can reach through the interpolated lookup (the same
  // float arithmetic as core::lookupTable after core::normalizeScalar).
  int entryLo(float v) const noexcept { return rule_.entryIndex(v); }
  int entryHi(float v) const noexcept { return rule_.entryIndex(v) + 1; }

 private:
  RangeTableView rule_;          // everything but the prefix pointer (view() sets it)
  std::vector<int32_t> prefix_;  // prefix_[i]: visible entries among [0, i)
};

}  // namespace volcast::accel
