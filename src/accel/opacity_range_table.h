// "Can a sample whose value lies in [lo, hi] change the image?" in O(1), for the frame's baked TF
// and mode. Rebuilt per TF edit (microseconds for 1024 entries); the octree is never touched.
//
// The renderer looks a value v up as x = normalizeScalar(v) * (n - 1), i = min(int(x), n - 2),
// lerp(table[i], table[i + 1]); a value range therefore reaches the entries
// [i(lo), i(hi) + 1] (one entry wider than the range, because of the interpolation), and a prefix
// count over "entry visible" answers for the whole range with two loads. Emptiness per mode:
//   DVR: some reachable entry has opacity > 0 (samples of zero opacity are never composited);
//   MIP: the range reaches the lowest visible entry: max over the ray is all MIP keeps, so a node
//        whose max lies below every visible value can never hold the visible maximum;
//   iso: lo <= iso <= hi (a crossing needs a value on the surface between two samples).
// Ranges are widened by a relative 1e-5 first: float trilinear interpolation may leave the exact
// hull of its eight voxels by a few ulps.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/minmax_octree.h"
#include "core/integrate.h"

namespace volcast::accel {

class OpacityRangeTable {
 public:
  OpacityRangeTable() = default;
  // table: the frame's baked table (size >= 2 entries); march: mode, window and iso value.
  static OpacityRangeTable build(const core::Vec4* table, int size, const core::MarchParams& march);

  // Some sample with a value in the range may change the image.
  bool needed(NodeRange r) const noexcept {
    const NodeRange w = widen(r);
    switch (mode_) {
      case core::Mode::Dvr:
        return visibleBetween(entryLo(w.lo), entryHi(w.hi)) > 0;
      case core::Mode::Mip:
        return entryHi(w.hi) >= firstVisible_;
      case core::Mode::Iso:
        return w.lo <= iso_ && iso_ <= w.hi;
    }
    return true;
  }

  // Every sub-range of the range is needed: a node may be emitted whole, without descending
  // (the union of its leaves' boxes is its box, so nothing is lost).
  bool fullyNeeded(NodeRange r) const noexcept {
    const NodeRange w = widen(r);
    switch (mode_) {
      case core::Mode::Dvr: {
        const int a = entryLo(w.lo), b = entryHi(w.hi);
        return visibleBetween(a, b) == b - a + 1;
      }
      case core::Mode::Mip:
        return entryHi(w.lo) >= firstVisible_;
      case core::Mode::Iso:
        return false;
    }
    return false;
  }

  core::Mode mode() const noexcept { return mode_; }
  int size() const noexcept { return size_; }
  // Index of the first visible table entry (size() when none is visible).
  int firstVisible() const noexcept { return firstVisible_; }

  // First and last table entry a value can reach through the interpolated lookup.
  int entryLo(float v) const noexcept { return entryIndex(v); }
  int entryHi(float v) const noexcept { return entryIndex(v) + 1; }

 private:
  static NodeRange widen(NodeRange r) noexcept {
    const float a = r.lo < 0 ? -r.lo : r.lo, b = r.hi < 0 ? -r.hi : r.hi;
    const float eps = 1e-5f * (a > b ? a : b);
    return NodeRange{r.lo - eps, r.hi + eps};
  }
  // The same float arithmetic as core::lookupTable after core::normalizeScalar.
  int entryIndex(float v) const noexcept {
    const float x = core::normalizeScalar(v, windowLo_, windowInvWidth_) * float(size_ - 1);
    const int i = int(x);
    return i > size_ - 2 ? size_ - 2 : i;
  }
  int visibleBetween(int a, int b) const noexcept { return prefix_[b + 1] - prefix_[a]; }

  core::Mode mode_ = core::Mode::Dvr;
  float windowLo_ = 0, windowInvWidth_ = 1, iso_ = 0;
  int size_ = 0;
  int firstVisible_ = 0;
  std::vector<int32_t> prefix_;  // prefix_[i]: visible entries among [0, i)
};

}  // namespace volcast::accel
