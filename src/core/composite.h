// Front-to-back compositing of premultiplied colour, and the early termination test.
#pragma once

#include "core/vec.h"

namespace volcast::core {

// acc and src are premultiplied (rgb already times alpha).
VOLCAST_HDI void compositeFrontToBack(Vec4& acc, Vec4 src) {
  const float w = 1.0f - acc.w;
  acc.x += w * src.x;
  acc.y += w * src.y;
  acc.z += w * src.z;
  acc.w += w * src.w;
}

VOLCAST_HDI bool opaqueEnough(const Vec4& acc, float threshold) {
  return acc.w >= threshold;
}

// The background (premultiplied) seen through what the ray gathered.
VOLCAST_HDI Vec4 overBackground(Vec4 acc, Vec4 background) {
  Vec4 out = acc;
  compositeFrontToBack(out, background);
  return out;
}

}  // namespace volcast::core
