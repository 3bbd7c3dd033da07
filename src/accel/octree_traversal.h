// Front-to-back traversal of the min-max octree along one ray: descends only into nodes whose
// range is needed under the frame's TF and whose (dilated) box the ray crosses, and reports the
// ray-parameter interval of every needed leaf (or of a node all of whose leaves are needed) in
// visiting order. Empty subtrees are cut at their root, so a ray never visits every leaf.
//
// Boxes are dilated per node by a policy: a few hundredths of a voxel for exact rays (so float
// rounding of sample positions cannot move a sample out of its leaf's interval), or by the
// radius of a region's beam for the conservative mode (see worklist_builder.cpp).
#pragma once

#include <cmath>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "core/ray.h"

namespace volcast::accel {

// A ray in index space: t is the world distance along the world ray (dir = worldDir * invSpacing).
struct IndexRay {
  core::Vec3 origin;
  core::Vec3 dir;
};

// The same dilation for every node (exact rays, orthographic beams).
struct ConstantDilation {
  core::Vec3 d;
  core::Vec3 operator()(const core::Aabb&) const noexcept { return d; }
};

// A perspective beam around a centre ray from the eye: every ray of the beam is, at parameter
// t, within t * spread (world units) of the centre ray's point at the same t. Inside a node no
// beam point is farther from the eye than the node's farthest corner, so dilating the node by
// spread * (farthest corner distance) per axis (converted to index units) catches every beam ray
// that crosses it.
struct ConeDilation {
  core::Vec3 eye;         // index space
  core::Vec3 spacing;     // world units per index unit, per axis
  core::Vec3 invSpacing;  // index units per world unit
  float spread = 0;       // max |d_ray - d_centre| over the beam (unit world directions)
  float delta = 0;        // rounding allowance, index units
  core::Vec3 operator()(const core::Aabb& b) const noexcept {
    const float fx = fmaxf(fabsf(b.lo.x - eye.x), fabsf(b.hi.x - eye.x)) * spacing.x;
    const float fy = fmaxf(fabsf(b.lo.y - eye.y), fabsf(b.hi.y - eye.y)) * spacing.y;
    const float fz = fmaxf(fabsf(b.lo.z - eye.z), fabsf(b.hi.z - eye.z)) * spacing.z;
    const float r = spread * sqrtf(fx * fx + fy * fy + fz * fz);
    return core::make3(r * invSpacing.x + delta, r * invSpacing.y + delta,
                       r * invSpacing.z + delta);
  }
};

// Slab test against [lo, hi] within [tMin, tMax]. A zero direction component constrains nothing
// when the origin lies within that slab, and misses otherwise.
inline bool slabInterval(const IndexRay& r, const float inv[3], core::Vec3 lo, core::Vec3 hi,
                         float tMin, float tMax, float& t0, float& t1) noexcept {
  const float o[3] = {r.origin.x, r.origin.y, r.origin.z};
  const float d[3] = {r.dir.x, r.dir.y, r.dir.z};
  const float l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (o[a] < l[a] || o[a] > h[a]) return false;
      continue;
    }
    float ta = (l[a] - o[a]) * inv[a], tb = (h[a] - o[a]) * inv[a];
    if (ta > tb) {
      const float s = ta;
      ta = tb;
      tb = s;
    }
    tMin = ta > tMin ? ta : tMin;
    tMax = tb < tMax ? tb : tMax;
  }
  t0 = tMin;
  t1 = tMax;
  return tMin <= tMax;
}

// Calls emit(t0, t1) per needed leaf (or fully needed node) crossed, front to back (intervals
// of dilated neighbours may overlap and come slightly out of order; callers sort). Returns the
// number of nodes visited.
template <class Dilation, class Emit>
int traverseOctree(const MinMaxOctree& tree, const OpacityRangeTable& table, const IndexRay& ray,
                   float tMin, float tMax, const Dilation& dilation, Emit&& emit) {
  struct Entry {
    int level, x, y, z;
  };
  Entry stack[8 * MinMaxOctree::kMaxLevels];
  int top = 0;
  const float inv[3] = {1.0f / ray.dir.x, 1.0f / ray.dir.y, 1.0f / ray.dir.z};
  const int mask = (ray.dir.x < 0 ? 1 : 0) | (ray.dir.y < 0 ? 2 : 0) | (ray.dir.z < 0 ? 4 : 0);
  stack[top++] = Entry{tree.levelCount() - 1, 0, 0, 0};
  int visited = 0;
  while (top > 0) {
    const Entry e = stack[--top];
    ++visited;
    const NodeRange range = tree.range(e.level, e.x, e.y, e.z);
    if (!table.needed(range)) continue;
    const core::Aabb box = tree.nodeBox(e.level, e.x, e.y, e.z);
    const core::Vec3 g = dilation(box);
    float t0, t1;
    if (!slabInterval(ray, inv, box.lo - g, box.hi + g, tMin, tMax, t0, t1)) continue;
    if (e.level == 0 || table.fullyNeeded(range)) {
      emit(t0, t1);
      continue;
    }
    // Children in front-to-back order: near half first on every axis (octant index ^ mask
    // ascending), pushed in reverse so the nearest pops first.
    const int cl = e.level - 1;
    const core::Int3 cd = tree.levelDims(cl);
    for (int c = 7; c >= 0; --c) {
      const int oct = c ^ mask;
      const int cx = 2 * e.x + (oct & 1), cy = 2 * e.y + ((oct >> 1) & 1),
                cz = 2 * e.z + ((oct >> 2) & 1);
      if (cx < cd.x && cy < cd.y && cz < cd.z) stack[top++] = Entry{cl, cx, cy, cz};
    }
  }
  return visited;
}

}  // namespace volcast::accel
