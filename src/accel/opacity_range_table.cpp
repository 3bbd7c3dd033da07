#include "accel/opacity_range_table.h"

#include <string>

#include "volcast/error.h"

namespace volcast::accel {

OpacityRangeTable OpacityRangeTable::build(const core::Vec4* table, int size,
                                           const core::MarchParams& march) {
  if (!table || size < 2) {
    throw Error(ErrorKind::Usage,
                "opacity range table: table size: expected >= 2, found " + std::to_string(size));
  }
  OpacityRangeTable t;
  t.mode_ = march.mode;
  t.windowLo_ = march.windowLo;
  t.windowInvWidth_ = march.windowInvWidth;
  t.iso_ = march.isoValue;
  t.size_ = size;
  t.prefix_.resize(size_t(size) + 1);
  t.firstVisible_ = size;
  t.prefix_[0] = 0;
  for (int i = 0; i < size; ++i) {
    const core::Vec4 e = table[i];
    // DVR composites only samples of opacity > 0; MIP outputs the looked-up RGBA itself, so any
    // non-zero channel is visible there.
    const bool visible = march.mode == core::Mode::Mip
                             ? (e.x != 0.0f || e.y != 0.0f || e.z != 0.0f || e.w != 0.0f)
                             : e.w > 0.0f;
    t.prefix_[size_t(i) + 1] = t.prefix_[size_t(i)] + (visible ? 1 : 0);
    if (visible && t.firstVisible_ == size) t.firstVisible_ = i;
  }
  return t;
}

}  // namespace volcast::accel
