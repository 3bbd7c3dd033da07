// Front-to-back traversal of the min-max octree along one ray: descends only into nodes whose
// range is needed under the frame's TF and whose (dilated) box the ray crosses, and reports the
// ray-parameter interval of every needed leaf (or of a node all of whose leaves are needed) in
// visiting order. Empty subtrees are cut at their root, so a ray never visits every leaf.
//
// Boxes are dilated per node by a policy: a few hundredths of a voxel for exact rays (so float
// rounding of sample positions cannot move a sample out of its leaf's interval), or by the
// radius of a region's beam for the conservative mode (see worklist_builder.cpp).
//
// Host + device (VOLCAST_HD) over plain views: the CPU builder's threads and the GPU builder's
// kernel run this very code, compiled without FMA contraction on both, so their lists agree
// bit for bit.
#pragma once

#include <math.h>

#include "accel/octree_view.h"
#include "core/ray.h"

namespace volcast::accel {

// A ray in index space: t is the world distance along the world ray (dir = worldDir * invSpacing).
struct IndexRay {
  core::Vec3 origin;
  core::Vec3 dir;
};

// The same dilation for every node (exact rays, orthographic beams).
struct ConstantDilation {
  static constexpr bool kConstant = true;
  core::Vec3 d;
  VOLCAST_HDI core::Vec3 operator()(const core::Aabb&) const { return d; }
  VOLCAST_HDI float axis(int a) const { return a == 0 ? d.x : (a == 1 ? d.y : d.z); }
};

// A perspective beam around a centre ray from the eye: every ray of the beam is, at parameter
// t, within t * spread (world units) of the centre ray's point at the same t. Inside a node no
// beam point is farther from the eye than the node's farthest corner, so dilating the node by
// spread * (farthest corner distance) per axis (converted to index units) catches every beam ray
// that crosses it.
struct ConeDilation {
  static constexpr bool kConstant = false;
  VOLCAST_HDI static float farther(float a, float b) {
    a = a < 0 ? -a : a;
    b = b < 0 ? -b : b;
    return a > b ? a : b;
  }
  core::Vec3 eye;         // index space
  core::Vec3 spacing;     // world units per index unit, per axis
  core::Vec3 invSpacing;  // index units per world unit
  float spread = 0;       // max |d_ray - d_centre| over the beam (unit world directions)
  float delta = 0;        // rounding allowance, index units
  VOLCAST_HDI core::Vec3 operator()(const core::Aabb& b) const {
    // Farthest corner: per axis the farther face (the squared distance is a sum over axes).
    const float fx = farther(b.lo.x - eye.x, b.hi.x - eye.x) * spacing.x;
    const float fy = farther(b.lo.y - eye.y, b.hi.y - eye.y) * spacing.y;
    const float fz = farther(b.lo.z - eye.z, b.hi.z - eye.z) * spacing.z;
    const float r = spread * sqrtf(fx * fx + fy * fy + fz * fz);
    return core::make3(r * invSpacing.x + delta, r * invSpacing.y + delta,
                       r * invSpacing.z + delta);
  }
  // The same in parts, for a traversal that shares them between siblings: the squared world
  // distance to the farther face of [lo, hi] on one axis, and the dilation of an axis given the
  // sum of the three.
  VOLCAST_HDI float farSquared(int a, float lo, float hi) const {
    const float e = a == 0 ? eye.x : (a == 1 ? eye.y : eye.z);
    const float s = a == 0 ? spacing.x : (a == 1 ? spacing.y : spacing.z);
    const float f = farther(lo - e, hi - e) * s;
    return f * f;
  }
  VOLCAST_HDI float radius(float farSquaredSum) const { return spread * sqrtf(farSquaredSum); }
};

// Slab test against [lo, hi] within [tMin, tMax]. A zero direction component constrains nothing
// when the origin lies within that slab, and misses otherwise.
VOLCAST_HDI bool slabInterval(const IndexRay& r, const float inv[3], core::Vec3 lo, core::Vec3 hi,
                              float tMin, float tMax, float& t0, float& t1) {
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

VOLCAST_HDI float maxOf(float a, float b, float c, float d) {
  const float ab = a > b ? a : b, cd = c > d ? c : d;
  return ab > cd ? ab : cd;
}
VOLCAST_HDI float minOf(float a, float b, float c, float d) {
  const float ab = a < b ? a : b, cd = c < d ? c : d;
  return ab < cd ? ab : cd;
}

// A traversal stack entry in 16 bytes (a GPU thread keeps its stack in local memory):
// level << 58 | whole << 57 | x << 38 | y << 19 | z, and the node's interval on the ray.
struct TraversalEntry {
  static constexpr int kAxisBits = 19;  // node coordinates below 2^19 (checked by the builders)
  unsigned long long key;
  float t0, t1;

  VOLCAST_HDI static TraversalEntry make(int level, bool whole, int x, int y, int z, float t0,
                                         float t1) {
    const unsigned long long key =
        (unsigned long long)level << 58 | (unsigned long long)(whole ? 1 : 0) << 57 |
        (unsigned long long)unsigned(x) << 38 | (unsigned long long)unsigned(y) << 19 | unsigned(z);
    return TraversalEntry{key, t0, t1};
  }
  VOLCAST_HDI int level() const { return int(key >> 58); }
  VOLCAST_HDI bool whole() const { return ((key >> 57) & 1) != 0; }  // emit without descending
  VOLCAST_HDI int coord(int axis) const {
    return int((key >> (kAxisBits * (2 - axis))) & ((1u << kAxisBits) - 1));
  }
};

// Whether an octree's node grids fit TraversalEntry's coordinates and a stack of StackLevels.
inline bool traversable(const OctreeView& tree, int stackLevels) {
  if (tree.levels < 1 || tree.levels > stackLevels) return false;
  const core::Int3 d = tree.levelDims[0];  // the widest level
  const int limit = 1 << TraversalEntry::kAxisBits;
  return d.x <= limit && d.y <= limit && d.z <= limit;
}

// Calls emit(t0, t1) per needed leaf (or fully needed node) crossed, front to back (intervals
// of dilated neighbours may overlap and come slightly out of order; callers sort). A node's
// children are tested together: the slab parameters of the three planes per axis that bound
// them are computed once per parent, each child then costs its range test, its dilation and six
// min/max. The children of a level-1 node (leaves) are emitted without touching the stack.
// StackLevels bounds the tree's depth (a pop pushes at most 8: 1 + 7 * (levels - 1) entries).
// Returns the number of nodes tested.
template <int StackLevels, class Dilation, class Emit>
VOLCAST_HDI int traverseOctree(const OctreeView& tree, const RangeTableView& table,
                               const IndexRay& ray, float tMin, float tMax,
                               const Dilation& dilation, Emit&& emit) {
  const float o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const float d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  float inv[3], absInv[3];
  bool flat[3];  // direction component 0: the axis constrains by position, not by t
  for (int a = 0; a < 3; ++a) {
    flat[a] = d[a] == 0.0f;
    inv[a] = flat[a] ? 0.0f : 1.0f / d[a];
    absInv[a] = inv[a] < 0 ? -inv[a] : inv[a];
  }
  const int mask = (d[0] < 0 ? 1 : 0) | (d[1] < 0 ? 2 : 0) | (d[2] < 0 ? 4 : 0);
  const bool anyFlat = flat[0] || flat[1] || flat[2];
  const float last[3] = {float(tree.dims.x - 1), float(tree.dims.y - 1), float(tree.dims.z - 1)};

  TraversalEntry stack[8 * StackLevels];
  int top = 0;
  int visited = 1;
  {
    const int level = tree.levels - 1;
    const NodeRange range = tree.range(level, 0, 0, 0);
    if (!table.needed(range)) return visited;
    const core::Aabb box = tree.nodeBox(level, 0, 0, 0);
    const core::Vec3 g = dilation(box);
    const float full[3] = {1.0f / d[0], 1.0f / d[1], 1.0f / d[2]};
    float t0, t1;
    if (!slabInterval(ray, full, box.lo - g, box.hi + g, tMin, tMax, t0, t1)) return visited;
    const bool whole = level == 0 || table.fullyNeeded(range);
    stack[0] = TraversalEntry::make(level, whole, 0, 0, 0, t0, t1);
    top = 1;
  }
  const int hmask[3] = {mask & 1, (mask >> 1) & 1, (mask >> 2) & 1};
  const float inf = 3.0e38f;
  while (top > 0) {
    const TraversalEntry e = stack[--top];
    if (e.whole()) {
      emit(e.t0, e.t1);
      continue;
    }
    const int ec[3] = {e.coord(0), e.coord(1), e.coord(2)};
    const int cl = e.level() - 1;
    const core::Int3 cd = tree.levelDims[cl];
    const int cdim[3] = {cd.x, cd.y, cd.z};
    const float side = float(tree.nodeSide(cl));
    // Per axis and half h (0 = lower child, 1 = upper): the child's extent [lo, hi], whether it
    // exists, the undilated slab parameters of its two planes (nearest first; a flat axis
    // constrains by position only), and what the dilation needs.
    float lo[3][2], hi[3][2], tNear[3][2], tFar[3][2], enter[3][2], exit[3][2], farSq[3][2];
    bool exists[3][2], inside[3][2];
    for (int a = 0; a < 3; ++a) {
      const float base = float(2 * ec[a]) * side;
      lo[a][0] = base;
      hi[a][0] = lo[a][1] = base + side < last[a] ? base + side : last[a];
      hi[a][1] = base + 2 * side < last[a] ? base + 2 * side : last[a];
      exists[a][0] = true;
      exists[a][1] = 2 * ec[a] + 1 < cdim[a];
      for (int h = 0; h < 2; ++h) {
        if (flat[a]) {
          tNear[a][h] = -inf;
          tFar[a][h] = inf;
        } else {
          const float ta = (lo[a][h] - o[a]) * inv[a], tb = (hi[a][h] - o[a]) * inv[a];
          tNear[a][h] = ta < tb ? ta : tb;
          tFar[a][h] = ta < tb ? tb : ta;
        }
        if constexpr (Dilation::kConstant) {
          const float g = dilation.axis(a);
          enter[a][h] = tNear[a][h] - g * absInv[a];
          exit[a][h] = tFar[a][h] + g * absInv[a];
          inside[a][h] = !flat[a] || (o[a] >= lo[a][h] - g && o[a] <= hi[a][h] + g);
          farSq[a][h] = 0;
        } else {
          farSq[a][h] = dilation.farSquared(a, lo[a][h], hi[a][h]);
          enter[a][h] = exit[a][h] = 0;
          inside[a][h] = true;
        }
      }
    }
    const NodeRange* ranges = tree.levelData(cl);
    TraversalEntry kids[8];
    int n = 0;
    // Children in front-to-back order: near half first on every axis (z outermost).
    for (int jz = 0; jz < 2; ++jz) {
      const int hz = jz ^ hmask[2];
      if (!exists[2][hz]) continue;
      const int cz = 2 * ec[2] + hz;
      for (int jy = 0; jy < 2; ++jy) {
        const int hy = jy ^ hmask[1];
        if (!exists[1][hy]) continue;
        const int cy = 2 * ec[1] + hy;
        const NodeRange* row =
            ranges + ((unsigned long long)cz * unsigned(cd.y) + unsigned(cy)) * unsigned(cd.x);
        for (int jx = 0; jx < 2; ++jx) {
          const int hx = jx ^ hmask[0];
          if (!exists[0][hx]) continue;
          const int cx = 2 * ec[0] + hx;
          ++visited;
          const NodeRange range = *(row + cx);
          if (!table.needed(range)) continue;
          float t0 = e.t0, t1 = e.t1;  // a child's dilated box lies within its parent's
          if constexpr (Dilation::kConstant) {
            t0 = maxOf(t0, enter[0][hx], enter[1][hy], enter[2][hz]);
            t1 = minOf(t1, exit[0][hx], exit[1][hy], exit[2][hz]);
            if (anyFlat && !(inside[0][hx] && inside[1][hy] && inside[2][hz])) continue;
          } else {
            const float r = dilation.radius(farSq[0][hx] + farSq[1][hy] + farSq[2][hz]);
            const float gx = r * dilation.invSpacing.x + dilation.delta;
            const float gy = r * dilation.invSpacing.y + dilation.delta;
            const float gz = r * dilation.invSpacing.z + dilation.delta;
            t0 = maxOf(t0, tNear[0][hx] - gx * absInv[0], tNear[1][hy] - gy * absInv[1],
                       tNear[2][hz] - gz * absInv[2]);
            t1 = minOf(t1, tFar[0][hx] + gx * absInv[0], tFar[1][hy] + gy * absInv[1],
                       tFar[2][hz] + gz * absInv[2]);
            if (anyFlat) {
              const float g[3] = {gx, gy, gz};
              const int hh[3] = {hx, hy, hz};
              bool in = true;
              for (int a = 0; a < 3; ++a) {
                in = in &&
                     (!flat[a] || (o[a] >= lo[a][hh[a]] - g[a] && o[a] <= hi[a][hh[a]] + g[a]));
              }
              if (!in) continue;
            }
          }
          if (!(t0 <= t1)) continue;
          if (cl == 0) {
            emit(t0, t1);  // leaves, already in order
            continue;
          }
          kids[n++] = TraversalEntry::make(cl, table.fullyNeeded(range), cx, cy, cz, t0, t1);
        }
      }
    }
    for (int i = n - 1; i >= 0; --i)
      stack[top++] = kids[i];  // nearest on top
  }
  return visited;
}

}  // namespace volcast::accel
