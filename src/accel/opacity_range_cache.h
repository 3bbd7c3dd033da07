// The per-TF part of empty-space skipping, kept between frames: the range table is rebuilt only
// when the baked table or the values it is looked up with (mode, window, iso value) change; the
// octree never is. Every backend that skips empty space holds one.
#pragma once

#include <cstring>
#include <vector>

#include "accel/opacity_range_table.h"
#include "core/integrate.h"

namespace volcast::accel {

class OpacityRangeCache {
 public:
  const OpacityRangeTable& get(const std::vector<core::Vec4>& baked, const core::MarchParams& m,
                               float magnitude) {
    const bool same =
        valid_ && mode_ == m.mode && windowLo_ == m.windowLo &&
        windowInvWidth_ == m.windowInvWidth && iso_ == m.isoValue && magnitude_ == magnitude &&
        table_.size() == baked.size() &&
        std::memcmp(table_.data(), baked.data(), baked.size() * sizeof(core::Vec4)) == 0;
    if (!same) {
      ranges_ = OpacityRangeTable::build(baked.data(), int(baked.size()), m, magnitude);
      table_ = baked;
      mode_ = m.mode;
      windowLo_ = m.windowLo;
      windowInvWidth_ = m.windowInvWidth;
      iso_ = m.isoValue;
      magnitude_ = magnitude;
      valid_ = true;
    }
    return ranges_;
  }

  // A new volume: its value range (and so the table's meaning) may differ.
  void invalidate() { valid_ = false; }

 private:
  std::vector<core::Vec4> table_;
  core::Mode mode_ = core::Mode::Dvr;
  float windowLo_ = 0, windowInvWidth_ = 0, iso_ = 0, magnitude_ = 0;
  OpacityRangeTable ranges_;
  bool valid_ = false;
};

}  // namespace volcast::accel
