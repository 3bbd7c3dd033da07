// The GPU thread's container of lattice spans (lattice_spans.h names the interface): a fixed
// array kept sorted and coalesced on every insert, since a thread cannot grow memory. When all
// Capacity slots are taken the smallest gap is closed first (only adds samples, never drops
// one); below that the list is SpanList's, bit for bit.
#pragma once

#include "accel/lattice_spans.h"
#include "core/platform.h"

namespace volcast::accel {

template <int Capacity>
struct SpanSet {
  LatticeSpan s[Capacity];
  int n = 0;

  VOLCAST_HDI void clear() { n = 0; }
  VOLCAST_HDI void finish() {}
  VOLCAST_HDI int size() const { return n; }
  VOLCAST_HDI LatticeSpan operator[](int i) const { return s[i]; }

  // Merges the smallest gap (ties: the earliest); needs n >= 2. Closing gaps one at a time, the
  // smallest first, closes the same gaps as capSpans (a merge leaves the other gaps as they are).
  VOLCAST_HDI void mergeSmallestGap() {
    int best = 0;
    long long bestGap = (long long)s[1].m0 - s[0].m1;
    for (int i = 1; i + 1 < n; ++i) {
      const long long g = (long long)s[i + 1].m0 - s[i].m1;
      if (g < bestGap) {
        bestGap = g;
        best = i;
      }
    }
    s[best].m1 = s[best + 1].m1;
    for (int i = best + 1; i + 1 < n; ++i)
      s[i] = s[i + 1];
    --n;
  }

  // The union with v, spans touching (no lattice point between) merged, as coalesce() does.
  VOLCAST_HDI void add(LatticeSpan v) {
    int i = 0;
    while (i < n && (long long)s[i].m1 + 1 < v.m0)
      ++i;
    int j = i, lo = v.m0, hi = v.m1;
    while (j < n && (long long)s[j].m0 <= (long long)hi + 1) {
      lo = lo < s[j].m0 ? lo : s[j].m0;
      hi = hi > s[j].m1 ? hi : s[j].m1;
      ++j;
    }
    if (j > i) {  // replace s[i, j) by one span
      s[i] = LatticeSpan{lo, hi};
      const int removed = j - i - 1;
      for (int k = i + 1; k + removed < n; ++k)
        s[k] = s[k + removed];
      n -= removed;
      return;
    }
    if (n == Capacity) {  // full: close the smallest gap first
      mergeSmallestGap();
      add(v);
      return;
    }
    for (int k = n; k > i; --k)
      s[k] = s[k - 1];
    s[i] = v;
    ++n;
  }

  VOLCAST_HDI bool capTo(int cap) {
    if (n <= cap) return false;
    while (n > cap && n >= 2)
      mergeSmallestGap();
    return true;
  }
};

}  // namespace volcast::accel
