// Axis-aligned boxes and the slab test.
#pragma once

#include "core/ray.h"

namespace volcast::core {

struct Aabb {
  Vec3 lo;
  Vec3 hi;
};

struct Interval {
  float t0;
  float t1;
};

VOLCAST_HDI bool isEmpty(Interval i) {
  return !(i.t0 <= i.t1);
}

// Slab test; handles rays parallel to a face (IEEE division gives +-inf) and NaNs from 0*inf by
// the ordered min/max below. Returns an empty interval (t0 > t1) on a miss.
VOLCAST_HDI Interval intersect(const Ray& r, const Aabb& box, float tMin, float tMax) {
  const Vec3 inv = make3(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z);
  const float ax[3] = {r.origin.x, r.origin.y, r.origin.z};
  const float ad[3] = {inv.x, inv.y, inv.z};
  const float lo[3] = {box.lo.x, box.lo.y, box.lo.z};
  const float hi[3] = {box.hi.x, box.hi.y, box.hi.z};
  float t0 = tMin, t1 = tMax;
  for (int a = 0; a < 3; ++a) {
    float ta = (lo[a] - ax[a]) * ad[a];
    float tb = (hi[a] - ax[a]) * ad[a];
    if (ad[a] != ad[a] || (ta != ta) || (tb != tb)) {
      // Direction component is zero and the origin lies on a slab plane: treat as inside.
      if (ax[a] < lo[a] || ax[a] > hi[a]) return Interval{1.0f, 0.0f};
      continue;
    }
    if (ta > tb) {
      const float s = ta;
      ta = tb;
      tb = s;
    }
    t0 = maxf(t0, ta);
    t1 = minf(t1, tb);
  }
  return Interval{t0, t1};
}

VOLCAST_HDI bool contains(const Aabb& b, Vec3 p) {
  return p.x >= b.lo.x && p.y >= b.lo.y && p.z >= b.lo.z && p.x <= b.hi.x && p.y <= b.hi.y &&
         p.z <= b.hi.z;
}

}  // namespace volcast::core
