// A work list's segments as text ("[t0, t1]" each, 9 digits): what a failing list comparison
// prints (the CPU's and the GPU's stage-1 tests).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "core/worklist.h"

namespace volcast::testing {

inline std::string listText(const core::RaySegment* s, uint32_t n) {
  std::string out;
  char buf[64];
  for (uint32_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "[%.9g, %.9g]", double(s[i].t0), double(s[i].t1));
    out += buf;
  }
  return out;
}

}  // namespace volcast::testing
