// Work-list segments while stage 1 builds them: closed ranges [m0, m1] of the base lattice
// t = m * dt (integers, so merging never suffers rounding). Every operation here only grows the
// covered set of t, so conservativeness survives snapping, merging and capping.
//
// Two containers hold a ray's or a region's spans while stage 1 builds them, with the same
// interface (clear, add, finish, capTo, size, []) and the same resulting list: SpanList here (the
// CPU threads: a growing vector, sorted once at the end) and SpanSet in span_set.h (a GPU thread:
// a fixed array kept sorted). Either way the list is the coalesced union of what was added.
#pragma once

#include <math.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/platform.h"
#include "core/worklist.h"

namespace volcast::accel {

struct LatticeSpan {
  int m0;
  int m1;
};

// [t0, t1] (already padded by the caller as the mode needs) snapped outward to the base lattice,
// after a margin of many ulps: a sample the renderer computes at t >= t0 must not be lost to the
// rounding of t0 = m0 * dt or of its own lattice index ceil((t0 - tBase) / dt).
VOLCAST_HDI LatticeSpan snapOutward(float t0, float t1, float dt) {
  const double a = t0, b = t1, inv = 1.0 / double(dt);
  const double margin = 2e-6 * fmax(fabs(a), fabs(b)) + 1e-4 * double(dt);
  constexpr double kLimit = 1 << 30;
  const double m0 = fmin(fmax(floor((a - margin) * inv), -kLimit), kLimit);
  const double m1 = fmin(fmax(ceil((b + margin) * inv), -kLimit), kLimit);
  return LatticeSpan{int(m0), int(m1)};
}

// Appends a span, merging it into the last one when it follows in order and touches it (the
// common case: a ray's leaves arrive front to back). Returns false when it came out of order
// (the list then needs coalesce()).
inline bool appendSpan(std::vector<LatticeSpan>& s, LatticeSpan v) {
  if (s.empty()) {
    s.push_back(v);
    return true;
  }
  LatticeSpan& last = s.back();
  if (v.m0 < last.m0) {
    s.push_back(v);
    return false;
  }
  if (int64_t(v.m0) <= int64_t(last.m1) + 1) {
    last.m1 = std::max(last.m1, v.m1);
  } else {
    s.push_back(v);
  }
  return true;
}

// Sorts and merges spans that overlap or touch (no base-lattice point between them; with jitter
// this adds at most one sample per merge).
inline void coalesce(std::vector<LatticeSpan>& s) {
  std::sort(s.begin(), s.end(), [](LatticeSpan a, LatticeSpan b) { return a.m0 < b.m0; });
  size_t out = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (out > 0 && int64_t(s[i].m0) <= int64_t(s[out - 1].m1) + 1) {
      s[out - 1].m1 = std::max(s[out - 1].m1, s[i].m1);
    } else {
      s[out++] = s[i];
    }
  }
  s.resize(out);
}

// Merges the smallest gaps (ties: the earliest) of a coalesced list until at most cap spans
// remain. gapOrder is scratch.
inline void capSpans(std::vector<LatticeSpan>& s, int cap, std::vector<int>& gapOrder) {
  if (cap < 1 || int(s.size()) <= cap) return;
  const int gaps = int(s.size()) - 1, merges = int(s.size()) - cap;
  gapOrder.resize(size_t(gaps));
  for (int i = 0; i < gaps; ++i)
    gapOrder[size_t(i)] = i;
  auto gapLess = [&](int a, int b) {
    const int64_t ga = int64_t(s[size_t(a) + 1].m0) - s[size_t(a)].m1;
    const int64_t gb = int64_t(s[size_t(b) + 1].m0) - s[size_t(b)].m1;
    return ga != gb ? ga < gb : a < b;
  };
  std::nth_element(gapOrder.begin(), gapOrder.begin() + (merges - 1), gapOrder.end(), gapLess);
  // The gaps to close, in list order; then one sweep.
  std::sort(gapOrder.begin(), gapOrder.begin() + merges);
  size_t out = 0;
  int next = 0;
  for (int i = 0; i < int(s.size()); ++i) {
    if (next < merges && gapOrder[size_t(next)] == i - 1) {
      s[out - 1].m1 = s[size_t(i)].m1;
      ++next;
    } else {
      s[out++] = s[size_t(i)];
    }
  }
  s.resize(out);
}

// The CPU's container: spans appended as the traversal emits them (mostly in order, merged on
// the way), sorted and merged once by finish() only when one came out of order.
class SpanList {
 public:
  void clear() {
    spans_.clear();
    ordered_ = true;
  }
  void add(LatticeSpan v) { ordered_ = appendSpan(spans_, v) && ordered_; }
  void finish() {
    if (!ordered_) coalesce(spans_);
    ordered_ = true;
  }
  // Merges the smallest gaps down to cap spans; true when there were more.
  bool capTo(int cap) {
    if (int(spans_.size()) <= cap) return false;
    capSpans(spans_, cap, gapScratch_);
    return true;
  }
  int size() const { return int(spans_.size()); }
  LatticeSpan operator[](int i) const { return spans_[size_t(i)]; }
  const std::vector<LatticeSpan>& spans() const { return spans_; }

 private:
  std::vector<LatticeSpan> spans_;
  std::vector<int> gapScratch_;
  bool ordered_ = true;
};

}  // namespace volcast::accel
