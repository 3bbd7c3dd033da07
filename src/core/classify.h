// Classification: scalar -> normalised TF coordinate -> RGBA from the baked table.
// The table is baked once per frame (src/model/frame_setup.cpp): premultiplied colour and opacity
// already corrected for the step, so the per-sample work is one normalisation and one lerp.
#pragma once

#include "core/vec.h"

namespace volcast::core {

// alpha' = 1 - (1 - alpha)^(dt / dtRef): opacity defined per reference step, made
// step-independent. Used when baking the table.
VOLCAST_HDI float correctOpacity(float alpha, float stepRatio) {
  if (alpha >= 1.0f) return 1.0f;
  return 1.0f - powf(1.0f - alpha, stepRatio);
}

// Map a value in sample units into [0,1] over the value window [lo, lo + 1/invWidth].
VOLCAST_HDI float normalizeScalar(float v, float windowLo, float windowInvWidth) {
  return clampf((v - windowLo) * windowInvWidth, 0.0f, 1.0f);
}

// Linear interpolation between table entries, entry i at s = i / (n - 1) (the same placement a
// 1D texture with linear filtering and coordinate (s * (n - 1) + 0.5) / n uses).
VOLCAST_HDI Vec4 lookupTable(const Vec4* table, int n, float s) {
  const float x = clampf(s, 0.0f, 1.0f) * float(n - 1);
  int i = int(x);
  if (i > n - 2) i = n - 2;
  const float f = x - float(i);
  const Vec4 a = table[i], b = table[i + 1];
  return make4(lerpf(a.x, b.x, f), lerpf(a.y, b.y, f), lerpf(a.z, b.z, f), lerpf(a.w, b.w, f));
}

// The CPU classifier (and the GPU's strict path): the baked table in plain memory.
struct TableClassifier {
  const Vec4* table = nullptr;
  int size = 0;
  VOLCAST_HDI Vec4 operator()(float s) const { return lookupTable(table, size, s); }
};

}  // namespace volcast::core
