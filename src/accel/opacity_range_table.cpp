#include "accel/opacity_range_table.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "volcast/error.h"

namespace volcast::accel {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNever = std::numeric_limits<float>::quiet_NaN();  // every comparison is false

// Non-NaN floats in their numeric order, as unsigned keys (-inf lowest, +inf highest).
uint32_t keyOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
float floatOf(uint32_t k) {
  const uint32_t u = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

// The neighbouring keys lo, hi where pred, monotonic over [-inf, +inf] and different at the two
// ends (the callers check), changes value.
template <class P>
std::pair<uint32_t, uint32_t> bisectKeys(P pred) {
  const bool atLow = pred(-kInf);
  uint32_t lo = keyOf(-kInf), hi = keyOf(kInf);
  while (hi - lo > 1) {
    const uint32_t mid = lo + (hi - lo) / 2;
    (pred(floatOf(mid)) == atLow ? lo : hi) = mid;
  }
  return {lo, hi};
}

// Smallest float with pred true, for pred false...false true...true over [-inf, +inf]; NaN
// (never) when pred is false everywhere.
template <class P>
float lowestTrue(P pred) {
  if (pred(-kInf)) return -kInf;
  if (!pred(kInf)) return kNever;
  return floatOf(bisectKeys(pred).second);
}

// Largest float with pred true, for pred true...true false...false; NaN when never true.
template <class P>
float highestTrue(P pred) {
  if (pred(kInf)) return kInf;
  if (!pred(-kInf)) return kNever;
  return floatOf(bisectKeys(pred).first);
}

}  // namespace

OpacityRangeTable OpacityRangeTable::build(const core::Vec4* table, int size,
                                           const core::MarchParams& march, float valueMagnitude) {
  if (!table || size < 2) {
    throw Error(ErrorKind::Usage,
                "opacity range table: table size: expected >= 2, found " + std::to_string(size));
  }
  OpacityRangeTable t;
  t.rule_.mode = march.mode;
  t.rule_.windowLo = march.windowLo;
  t.rule_.windowInvWidth = march.windowInvWidth;
  t.rule_.iso = march.isoValue;
  t.rule_.size = size;
  t.rule_.eps =
      1e-5f * (std::isfinite(valueMagnitude) && valueMagnitude > 1.0f ? valueMagnitude : 1.0f);
  t.prefix_.resize(size_t(size) + 1);
  t.rule_.firstVisible = size;
  t.prefix_[0] = 0;
  int runs = 0, runBegin = -1, runEnd = -1;
  bool previous = false;
  for (int i = 0; i < size; ++i) {
    const core::Vec4 e = table[i];
    // DVR composites only samples of opacity > 0; MIP outputs the looked-up RGBA itself, so any
    // non-zero channel is visible there.
    const bool visible = march.mode == core::Mode::Mip
                             ? (e.x != 0.0f || e.y != 0.0f || e.z != 0.0f || e.w != 0.0f)
                             : e.w > 0.0f;
    t.prefix_[size_t(i) + 1] = t.prefix_[size_t(i)] + (visible ? 1 : 0);
    if (visible && t.rule_.firstVisible == size) t.rule_.firstVisible = i;
    if (visible && !previous) {
      ++runs;
      runBegin = i;
    }
    if (visible) runEnd = i;
    previous = visible;
  }

  const float eps = t.rule_.eps;
  auto lowEntry = [&t, eps](float v) { return t.entryLo(v - eps); };
  auto highEntry = [&t, eps](float v) { return t.entryHi(v + eps); };
  switch (march.mode) {
    case core::Mode::Dvr:
      if (runs > 1) break;  // the prefix count answers
      t.rule_.thresholds = true;
      if (runs == 0) {
        t.rule_.neededLoMax = t.rule_.neededHiMin = t.rule_.fullLoMin = t.rule_.fullHiMax = kNever;
        break;
      }
      // Reachable entries [lowEntry(lo), highEntry(hi)] meet the run [runBegin, runEnd] ...
      t.rule_.neededHiMin = lowestTrue([&](float v) { return highEntry(v) >= runBegin; });
      t.rule_.neededLoMax = highestTrue([&](float v) { return lowEntry(v) <= runEnd; });
      // ... or lie inside it.
      t.rule_.fullLoMin = lowestTrue([&](float v) { return lowEntry(v) >= runBegin; });
      t.rule_.fullHiMax = highestTrue([&](float v) { return highEntry(v) <= runEnd; });
      break;
    case core::Mode::Mip: {
      t.rule_.thresholds = true;
      const int first = t.rule_.firstVisible;
      t.rule_.neededHiMin = lowestTrue([&](float v) { return highEntry(v) >= first; });
      t.rule_.neededLoMax = kInf;
      t.rule_.fullLoMin = t.rule_.neededHiMin;  // every sub-range's max is at least lo
      t.rule_.fullHiMax = kInf;
      break;
    }
    case core::Mode::Iso: {
      t.rule_.thresholds = true;
      const float iso = t.rule_.iso;
      t.rule_.neededLoMax = highestTrue([&](float v) { return v - eps <= iso; });
      t.rule_.neededHiMin = lowestTrue([&](float v) { return v + eps >= iso; });
      t.rule_.fullLoMin = t.rule_.fullHiMax = kNever;
      break;
    }
  }
  return t;
}

}  // namespace volcast::accel
