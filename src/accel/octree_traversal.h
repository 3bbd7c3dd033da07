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
  static float farther(float a, float b) noexcept {
    a = a < 0 ? -a : a;
    b = b < 0 ? -b : b;
    return a > b ? a : b;
  }
  core::Vec3 eye;         // index space
  core::Vec3 spacing;     // world units per index unit, per axis
  core::Vec3 invSpacing;  // index units per world unit
  float spread = 0;       // max |d_ray - d_centre| over the beam (unit world directions)
  float delta = 0;        // rounding allowance, index units
  core::Vec3 operator()(const core::Aabb& b) const noexcept {
    // Farthest corner: per axis the farther face (the squared distance is a sum over axes).
    const float fx = farther(b.lo.x - eye.x, b.hi.x - eye.x) * spacing.x;
    const float fy = farther(b.lo.y - eye.y, b.hi.y - eye.y) * spacing.y;
    const float fz = farther(b.lo.z - eye.z, b.hi.z - eye.z) * spacing.z;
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
// of dilated neighbours may overlap and come slightly out of order; callers sort). Children are
// tested before they are pushed, and the children of a level-1 node (leaves) are emitted without
// touching the stack. Returns the number of nodes tested.
template <class Dilation, class Emit>
int traverseOctree(const MinMaxOctree& tree, const OpacityRangeTable& table, const IndexRay& ray,
                   float tMin, float tMax, const Dilation& dilation, Emit&& emit) {
  struct Entry {
    int level, x, y, z;
    float t0, t1;
    bool whole;  // a leaf, or every leaf below is needed: emit without descending
  };
  Entry stack[8 * MinMaxOctree::kMaxLevels];
  int top = 0;
  const float inv[3] = {1.0f / ray.dir.x, 1.0f / ray.dir.y, 1.0f / ray.dir.z};
  const int mask = (ray.dir.x < 0 ? 1 : 0) | (ray.dir.y < 0 ? 2 : 0) | (ray.dir.z < 0 ? 4 : 0);
  int visited = 0;
  auto test = [&](int level, int x, int y, int z, Entry& out) {
    ++visited;
    const NodeRange range = tree.range(level, x, y, z);
    if (!table.needed(range)) return false;
    const core::Aabb box = tree.nodeBox(level, x, y, z);
    const core::Vec3 g = dilation(box);
    if (!slabInterval(ray, inv, box.lo - g, box.hi + g, tMin, tMax, out.t0, out.t1)) return false;
    out.level = level;
    out.x = x;
    out.y = y;
    out.z = z;
    out.whole = level == 0 || table.fullyNeeded(range);
    return true;
  };
  if (!test(tree.levelCount() - 1, 0, 0, 0, stack[0])) return visited;
  top = 1;
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.whole) {
      emit(e.t0, e.t1);
      continue;
    }
    // Children in front-to-back order: near half first on every axis (octant index ^ mask
    // ascending).
    const int cl = e.level - 1;
    const core::Int3 cd = tree.levelDims(cl);
    Entry kids[8];
    int n = 0;
    for (int c = 0; c < 8; ++c) {
      const int oct = c ^ mask;
      const int cx = 2 * e.x + (oct & 1), cy = 2 * e.y + ((oct >> 1) & 1),
                cz = 2 * e.z + ((oct >> 2) & 1);
      if (cx < cd.x && cy < cd.y && cz < cd.z && test(cl, cx, cy, cz, kids[n])) ++n;
    }
    if (cl == 0) {
      for (int i = 0; i < n; ++i)
        emit(kids[i].t0, kids[i].t1);
    } else {
      for (int i = n - 1; i >= 0; --i)
        stack[top++] = kids[i];  // nearest on top
    }
  }
  return visited;
}

}  // namespace volcast::accel
