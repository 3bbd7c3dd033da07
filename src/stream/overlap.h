// The interval algebra behind a streamed frame's statistics (milliseconds on the frame's clock):
// how long stage 1 and stage 2 were busy, how long the device waited, how much they overlapped.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

namespace volcast::stream {

using Interval = std::pair<double, double>;  // [first, second], empty when second <= first

// Sorted, disjoint union.
inline std::vector<Interval> unionOf(std::vector<Interval> v) {
  v.erase(
      std::remove_if(v.begin(), v.end(), [](const Interval& i) { return !(i.second > i.first); }),
      v.end());
  std::sort(v.begin(), v.end());
  std::vector<Interval> out;
  for (const Interval& i : v) {
    if (!out.empty() && i.first <= out.back().second) {
      out.back().second = std::max(out.back().second, i.second);
    } else {
      out.push_back(i);
    }
  }
  return out;
}

inline double lengthOf(const std::vector<Interval>& disjoint) {
  double s = 0;
  for (const Interval& i : disjoint)
    s += i.second - i.first;
  return s;
}

// |A ∩ B| of two sorted, disjoint unions.
inline double intersectionLength(const std::vector<Interval>& a, const std::vector<Interval>& b) {
  double s = 0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first), hi = std::min(a[i].second, b[j].second);
    if (hi > lo) s += hi - lo;
    if (a[i].second < b[j].second) {
      ++i;
    } else {
      ++j;
    }
  }
  return s;
}

struct OverlapSummary {
  double stage1Ms = 0;   // |union of stage-1 intervals|
  double stage2Ms = 0;   // |union of kernel intervals|: GPU busy
  double gpuWaitMs = 0;  // [frameStart, last kernel end] not busy
  double overlapFraction = 0;
};

// stage1: build intervals; stage2: kernel intervals; frameStart: when the GPU could first have
// worked (the frame's start event).
inline OverlapSummary summarizeOverlap(const std::vector<Interval>& stage1,
                                       const std::vector<Interval>& stage2, double frameStart) {
  OverlapSummary s;
  const std::vector<Interval> a = unionOf(stage1), b = unionOf(stage2);
  s.stage1Ms = lengthOf(a);
  s.stage2Ms = lengthOf(b);
  if (!b.empty()) s.gpuWaitMs = std::max(0.0, (b.back().second - frameStart) - s.stage2Ms);
  const double shorter = std::min(s.stage1Ms, s.stage2Ms);
  s.overlapFraction = shorter > 0 ? std::clamp(intersectionLength(a, b) / shorter, 0.0, 1.0) : 0.0;
  return s;
}

}  // namespace volcast::stream
