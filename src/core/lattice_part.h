// Data-parallel rendering (src/dist, docs/distributed.md): a frame that takes only one part's
// share of a larger ("whole") volume's samples. The renderer's volume is the part's voxels plus
// ghost layers, in its own index space, so samplers, octree and skipping are unchanged; which
// lattice samples are the part's is decided here, on the whole volume's index ray, which every
// part computes bit for bit as a single process does. The parts' samples are therefore exactly
// the single process's: none taken twice, none missed.
#pragma once

#include "core/aabb.h"
#include "core/integrate.h"

namespace volcast::core {

struct LatticePart {
  int enabled = 0;
  // Isosurfaces: a part the ray enters through a split face also takes the sample before it, so
  // that a crossing between the last sample of the part in front and its first one is found.
  int lookBehind = 0;
  int splitFaces = 0;  // bit 2a: own.lo on axis a is a split plane; bit 2a + 1: own.hi is
  Vec3 wholeOrigin;    // world position of the whole volume's voxel (0,0,0)
  Aabb sampled;        // the whole volume's sampled box (clip box applied), whole index space
  Aabb own;            // this part's cells, whole index space
};

// The lattice index of a split plane's crossing at t: samples k >= K lie past it. Clamped so
// that a plane nearly parallel to the ray (t huge) still gives an ordered, finite index.
VOLCAST_HDI int planeCrossingIndex(float t, float tBase, float dt) {
  return int(ceilf(clampf((t - tBase) / dt, -1.0e9f, 1.0e9f)));
}

// The interval of `world` (lattice base tBase) whose samples are this part's, within `local`
// (the ray's interval in the part's own, larger, box). The whole ray's samples are the single
// process's range [ceil, floor] of its box interval; each split face cuts it at its crossing K,
// which the parts on both sides compute identically: the side the ray leaves keeps k < K, the
// side it enters k >= K. A ray parallel to a split plane belongs to the side holding its origin
// (the low face closed, the high face open). The result's ends sit half a step off the lattice,
// so the march's own ceil/floor give back exactly these indices.
VOLCAST_HDI Interval partInterval(const LatticePart& p, float dt, Vec3 invSpacing, const Ray& world,
                                  float tBase, Interval local) {
  const Interval none{1.0f, 0.0f};
  const Ray g = toIndexSpace(world, p.wholeOrigin, invSpacing);
  const Interval whole = intersect(g, p.sampled, 0.0f, 3.0e38f);
  if (isEmpty(whole) || isEmpty(local)) return none;
  const int wholeFirst = firstLatticeIndex(whole.t0, tBase, dt);
  int first = wholeFirst, last = lastLatticeIndex(whole.t1, tBase, dt);
  const float o[3] = {g.origin.x, g.origin.y, g.origin.z};
  const float d[3] = {g.dir.x, g.dir.y, g.dir.z};
  const float lo[3] = {p.own.lo.x, p.own.lo.y, p.own.lo.z};
  const float hi[3] = {p.own.hi.x, p.own.hi.y, p.own.hi.z};
  for (int a = 0; a < 3; ++a) {
    const bool splitLo = (p.splitFaces >> (2 * a)) & 1, splitHi = (p.splitFaces >> (2 * a + 1)) & 1;
    if (d[a] == 0.0f) {
      if ((splitLo && !(o[a] >= lo[a])) || (splitHi && !(o[a] < hi[a]))) return none;
      continue;
    }
    const float inv = 1.0f / d[a];
    if (splitLo) {
      const int k = planeCrossingIndex((lo[a] - o[a]) * inv, tBase, dt);
      if (d[a] > 0.0f) {
        first = first > k ? first : k;
      } else {
        last = last < k - 1 ? last : k - 1;
      }
    }
    if (splitHi) {
      const int k = planeCrossingIndex((hi[a] - o[a]) * inv, tBase, dt);
      if (d[a] > 0.0f) {
        last = last < k - 1 ? last : k - 1;
      } else {
        first = first > k ? first : k;
      }
    }
  }
  if (p.lookBehind && first > wholeFirst) --first;
  if (first > last) return none;
  const Interval mine{tBase + (float(first) - 0.5f) * dt, tBase + (float(last) + 0.5f) * dt};
  // The local box is larger than the part's samples by a voxel; this only keeps reads in bounds.
  return Interval{maxf(mine.t0, local.t0), minf(mine.t1, local.t1)};
}

}  // namespace volcast::core
