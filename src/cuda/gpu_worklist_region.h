// GPU stage 1, one region at a time: host + device code (VOLCAST_HD) free of CUDA headers, so
// that the CPU tests run the very code of the GPU kernel (gpu_worklist_builder.cu) against
// src/accel's builder. The functions mirror src/accel/{octree_traversal.h, lattice_spans.h,
// opacity_range_table.h, worklist_builder.cpp} one by one, with the same float and double
// arithmetic (the kernel is compiled without FMA contraction, like the host code), so the lists
// are the same bit for bit; the proof of conservativeness is in worklist_builder.cpp. The one
// difference: a region's spans live in a fixed array of kOpenSpans; past that the smallest gap
// is merged early (only adds samples).
#pragma once

#include <math.h>

#include <cstdint>

#include "core/frame.h"
#include "core/worklist.h"

namespace volcast::cuda::gpustage1 {

constexpr float kFar = 3.0e38f;
constexpr int kMaxLevels = 12;
constexpr int kOpen = 64;
constexpr int kStack = 8 * kMaxLevels;  // > 1 + 7 * (levels - 2): a pop pushes at most 8

struct RangeF {  // accel::NodeRange: x = lo, y = hi
  float x, y;
};
struct Span2 {  // accel::LatticeSpan: x = m0, y = m1
  int x, y;
};

struct DeviceOctree {
  const RangeF* nodes = nullptr;
  int levels = 0;
  int leafSize = 8;
  core::Int3 dims;
  core::Int3 levelDims[kMaxLevels];
  unsigned long long levelOffset[kMaxLevels] = {};
};

struct DeviceRangeTable {
  const int* prefix = nullptr;
  int size = 0;
  int firstVisible = 0;
  int mode = 0;
  float windowLo = 0, windowInvWidth = 1, iso = 0, eps = 1e-5f;
};

// --- accel::OpacityRangeTable (its prefix form; its thresholds give the same answers) ---------

VOLCAST_HDI int entryIndex(const DeviceRangeTable& t, float v) {
  const float x = core::normalizeScalar(v, t.windowLo, t.windowInvWidth) * float(t.size - 1);
  const int i = int(x);
  return i > t.size - 2 ? t.size - 2 : i;
}

VOLCAST_HDI int visibleBetween(const DeviceRangeTable& t, int a, int b) {
  return *(t.prefix + b + 1) - *(t.prefix + a);
}

VOLCAST_HDI bool needed(const DeviceRangeTable& t, RangeF r) {
  switch (t.mode) {
    case int(core::Mode::Dvr):
      return visibleBetween(t, entryIndex(t, r.x - t.eps), entryIndex(t, r.y + t.eps) + 1) > 0;
    case int(core::Mode::Mip):
      return entryIndex(t, r.y + t.eps) + 1 >= t.firstVisible;
    default:
      return r.x - t.eps <= t.iso && r.y + t.eps >= t.iso;
  }
}

VOLCAST_HDI bool fullyNeeded(const DeviceRangeTable& t, RangeF r) {
  switch (t.mode) {
    case int(core::Mode::Dvr): {
      const int a = entryIndex(t, r.x - t.eps), b = entryIndex(t, r.y + t.eps) + 1;
      return visibleBetween(t, a, b) == b - a + 1;
    }
    case int(core::Mode::Mip):
      return entryIndex(t, r.x + t.eps) + 1 >= t.firstVisible;
    default:
      return false;
  }
}

// --- accel::MinMaxOctree ---------------------------------------------------------------------

VOLCAST_HDI RangeF nodeRange(const DeviceOctree& t, int level, int x, int y, int z) {
  const core::Int3 d = t.levelDims[level];
  return *(t.nodes + t.levelOffset[level] +
           ((unsigned long long)z * unsigned(d.y) + unsigned(y)) * unsigned(d.x) + unsigned(x));
}

VOLCAST_HDI int clampHi(int i, int side, int n) {
  const long long hi = (long long)(i + 1) * side;
  return hi < n - 1 ? int(hi) : n - 1;
}

VOLCAST_HDI core::Aabb nodeBox(const DeviceOctree& t, int level, int x, int y, int z) {
  const int s = t.leafSize << level;
  return core::Aabb{core::make3(float(x * s), float(y * s), float(z * s)),
                    core::make3(float(clampHi(x, s, t.dims.x)), float(clampHi(y, s, t.dims.y)),
                                float(clampHi(z, s, t.dims.z)))};
}

// --- accel/octree_traversal.h ----------------------------------------------------------------

struct IndexRay {
  core::Vec3 origin;
  core::Vec3 dir;
};

VOLCAST_HDI float farther(float a, float b) {
  a = a < 0 ? -a : a;
  b = b < 0 ? -b : b;
  return a > b ? a : b;
}

struct ConstantDilation {
  static constexpr bool kConstant = true;
  core::Vec3 d;
  VOLCAST_HDI core::Vec3 operator()(const core::Aabb&) const { return d; }
  VOLCAST_HDI float axis(int a) const { return a == 0 ? d.x : (a == 1 ? d.y : d.z); }
};

struct ConeDilation {
  static constexpr bool kConstant = false;
  core::Vec3 eye, spacing, invSpacing;
  float spread = 0, delta = 0;
  VOLCAST_HDI core::Vec3 operator()(const core::Aabb& b) const {
    const float fx = farther(b.lo.x - eye.x, b.hi.x - eye.x) * spacing.x;
    const float fy = farther(b.lo.y - eye.y, b.hi.y - eye.y) * spacing.y;
    const float fz = farther(b.lo.z - eye.z, b.hi.z - eye.z) * spacing.z;
    const float r = spread * sqrtf(fx * fx + fy * fy + fz * fz);
    return core::make3(r * invSpacing.x + delta, r * invSpacing.y + delta,
                       r * invSpacing.z + delta);
  }
  VOLCAST_HDI float farSquared(int a, float lo, float hi) const {
    const float e = a == 0 ? eye.x : (a == 1 ? eye.y : eye.z);
    const float s = a == 0 ? spacing.x : (a == 1 ? spacing.y : spacing.z);
    const float f = farther(lo - e, hi - e) * s;
    return f * f;
  }
  VOLCAST_HDI float radius(float farSquaredSum) const { return spread * sqrtf(farSquaredSum); }
};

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

// --- accel/lattice_spans.h: an always-coalesced, sorted set of lattice spans ------------------

struct SpanSet {
  Span2 s[kOpen];
  int n = 0;

  // Merges the smallest gap (ties: the earliest); needs n >= 2.
  VOLCAST_HDI void mergeSmallestGap() {
    int best = 0;
    long long bestGap = (long long)s[1].x - s[0].y;
    for (int i = 1; i + 1 < n; ++i) {
      const long long g = (long long)s[i + 1].x - s[i].y;
      if (g < bestGap) {
        bestGap = g;
        best = i;
      }
    }
    s[best].y = s[best + 1].y;
    for (int i = best + 1; i + 1 < n; ++i)
      s[i] = s[i + 1];
    --n;
  }

  // The union with [m0, m1], spans touching (no lattice point between) merged, as coalesce().
  VOLCAST_HDI void insert(int m0, int m1) {
    int i = 0;
    while (i < n && (long long)s[i].y + 1 < m0)
      ++i;
    int j = i, lo = m0, hi = m1;
    while (j < n && (long long)s[j].x <= (long long)hi + 1) {
      lo = lo < s[j].x ? lo : s[j].x;
      hi = hi > s[j].y ? hi : s[j].y;
      ++j;
    }
    if (j > i) {  // replace s[i, j) by one span
      s[i] = Span2(lo, hi);
      const int removed = j - i - 1;
      for (int k = i + 1; k + removed < n; ++k)
        s[k] = s[k + removed];
      n -= removed;
      return;
    }
    if (n == kOpen) {  // full: close the smallest gap first (adds samples, never drops one)
      mergeSmallestGap();
      insert(m0, m1);
      return;
    }
    for (int k = n; k > i; --k)
      s[k] = s[k - 1];
    s[i] = Span2(m0, m1);
    ++n;
  }

  VOLCAST_HDI void cap(int c) {
    while (n > c && n >= 2)
      mergeSmallestGap();
  }
};

VOLCAST_HDI Span2 snapOutward(float t0, float t1, float dt) {
  const double a = t0, b = t1, inv = 1.0 / double(dt);
  const double margin = 2e-6 * fmax(fabs(a), fabs(b)) + 1e-4 * double(dt);
  constexpr double kLimit = 1 << 30;
  const double m0 = fmin(fmax(floor((a - margin) * inv), -kLimit), kLimit);
  const double m1 = fmin(fmax(ceil((b + margin) * inv), -kLimit), kLimit);
  return Span2(int(m0), int(m1));
}

// traverseOctree (children tested together, leaves emitted from their parent) + traceSpans.
struct StackEntry {
  unsigned long long key;  // level << 49 | whole << 48 | x << 32 | y << 16 | z
  float t0, t1;
};

VOLCAST_HDI unsigned long long packEntry(int level, bool whole, int x, int y, int z) {
  return (unsigned long long)level << 49 | (unsigned long long)(whole ? 1 : 0) << 48 |
         (unsigned long long)unsigned(x) << 32 | (unsigned long long)unsigned(y) << 16 |
         (unsigned long long)unsigned(z);
}

template <class Dilation>
VOLCAST_HDI void traceInto(const DeviceOctree& tree, const DeviceRangeTable& table,
                           const IndexRay& ray, const Dilation& dilation, float dt, float pad,
                           SpanSet& set) {
  const float tMin = 0.0f, tMax = kFar;
  auto emit = [&](float a, float b) {
    const Span2 m = snapOutward(a - pad, b + pad, dt);
    set.insert(m.x, m.y);
  };
  const float o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const float d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  float inv[3], absInv[3];
  bool flat[3];
  for (int a = 0; a < 3; ++a) {
    flat[a] = d[a] == 0.0f;
    inv[a] = flat[a] ? 0.0f : 1.0f / d[a];
    absInv[a] = inv[a] < 0 ? -inv[a] : inv[a];
  }
  const int mask = (d[0] < 0 ? 1 : 0) | (d[1] < 0 ? 2 : 0) | (d[2] < 0 ? 4 : 0);
  const bool anyFlat = flat[0] || flat[1] || flat[2];
  const float last[3] = {float(tree.dims.x - 1), float(tree.dims.y - 1), float(tree.dims.z - 1)};

  StackEntry stack[kStack];
  int top = 0;
  {
    const int level = tree.levels - 1;
    const RangeF range = nodeRange(tree, level, 0, 0, 0);
    if (!needed(table, range)) return;
    const core::Aabb box = nodeBox(tree, level, 0, 0, 0);
    const core::Vec3 g = dilation(box);
    const float full[3] = {1.0f / d[0], 1.0f / d[1], 1.0f / d[2]};
    float t0, t1;
    if (!slabInterval(ray, full, box.lo - g, box.hi + g, tMin, tMax, t0, t1)) return;
    stack[0] =
        StackEntry{packEntry(level, level == 0 || fullyNeeded(table, range), 0, 0, 0), t0, t1};
    top = 1;
  }
  const int hmask[3] = {mask & 1, (mask >> 1) & 1, (mask >> 2) & 1};
  const float inf = 3.0e38f;
  while (top > 0) {
    const StackEntry e = stack[--top];
    const int elevel = int(e.key >> 49);
    if ((e.key >> 48) & 1) {
      emit(e.t0, e.t1);
      continue;
    }
    const int ec[3] = {int((e.key >> 32) & 0xffff), int((e.key >> 16) & 0xffff),
                       int(e.key & 0xffff)};
    const int cl = elevel - 1;
    const core::Int3 cd = tree.levelDims[cl];
    const int cdim[3] = {cd.x, cd.y, cd.z};
    const float side = float(tree.leafSize << cl);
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
    const RangeF* ranges = tree.nodes + tree.levelOffset[cl];
    StackEntry kids[8];
    int n = 0;
    for (int jz = 0; jz < 2; ++jz) {
      const int hz = jz ^ hmask[2];
      if (!exists[2][hz]) continue;
      const int cz = 2 * ec[2] + hz;
      for (int jy = 0; jy < 2; ++jy) {
        const int hy = jy ^ hmask[1];
        if (!exists[1][hy]) continue;
        const int cy = 2 * ec[1] + hy;
        const RangeF* row =
            ranges + ((unsigned long long)cz * unsigned(cd.y) + unsigned(cy)) * unsigned(cd.x);
        for (int jx = 0; jx < 2; ++jx) {
          const int hx = jx ^ hmask[0];
          if (!exists[0][hx]) continue;
          const int cx = 2 * ec[0] + hx;
          const RangeF range = *(row + cx);
          if (!needed(table, range)) continue;
          float t0 = e.t0, t1 = e.t1;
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
            emit(t0, t1);
            continue;
          }
          kids[n++] = StackEntry{packEntry(cl, fullyNeeded(table, range), cx, cy, cz), t0, t1};
        }
      }
    }
    for (int i = n - 1; i >= 0; --i)
      stack[top++] = kids[i];
  }
}

// --- worklist_builder.cpp ---------------------------------------------------------------------

VOLCAST_HDI float roundingAllowance(core::Vec3 o, core::Int3 d) {
  const float s = fmaxf(fmaxf(fmaxf(fabsf(o.x), fabsf(o.y)), fmaxf(fabsf(o.z), float(d.x))),
                        fmaxf(float(d.y), float(d.z)));
  return 1e-3f + 1e-5f * s;
}

VOLCAST_HDI IndexRay indexRayOf(const core::Ray& world, const core::FrameParams& f) {
  const core::Ray r = core::toIndexSpace(world, f.volumeOrigin, f.invSpacing);
  return IndexRay{r.origin, r.dir};
}

VOLCAST_HDI void traceRegionBeam(const DeviceOctree& tree, const DeviceRangeTable& table,
                                 const core::FrameParams& f, core::PixelRect p,
                                 const core::Ray& centre, float pad, SpanSet& set) {
  const core::CameraFrame& c = f.camera;
  const core::Ray corner[4] = {core::pixelRay(c, p.x0, p.y0), core::pixelRay(c, p.x1 - 1, p.y0),
                               core::pixelRay(c, p.x0, p.y1 - 1),
                               core::pixelRay(c, p.x1 - 1, p.y1 - 1)};
  const IndexRay r = indexRayOf(centre, f);
  const float delta = roundingAllowance(r.origin, f.dims);
  if (c.orthographic) {
    float rho = 0;
    for (const core::Ray& q : corner)
      rho = fmaxf(rho, core::length(q.origin - centre.origin));
    rho = rho * (1.0f + 1e-4f);
    const ConstantDilation g{core::make3(rho * f.invSpacing.x + delta, rho * f.invSpacing.y + delta,
                                         rho * f.invSpacing.z + delta)};
    traceInto(tree, table, r, g, f.march.dt, pad, set);
    return;
  }
  float spread = 0;
  for (const core::Ray& q : corner)
    spread = fmaxf(spread, core::length(q.dir - centre.dir));
  ConeDilation cone;
  cone.eye = r.origin;
  cone.invSpacing = f.invSpacing;
  cone.spacing = core::make3(1.0f / f.invSpacing.x, 1.0f / f.invSpacing.y, 1.0f / f.invSpacing.z);
  cone.spread = spread * (1.0f + 1e-4f) + 1e-6f;
  cone.delta = delta;
  traceInto(tree, table, r, cone, f.march.dt, pad, set);
}

// The list of region r (global index) into out[0 .. cap): returns its length. Adds the centre
// ray's coverage (accel's measureCoverage) to inside and listed; traced: the region holds pixels
// (one traversal, or four corner rays).
VOLCAST_HD inline int buildRegionList(const core::FrameParams& f, const DeviceOctree& tree,
                                      const DeviceRangeTable& table, bool conservative, int cap,
                                      int r, core::RaySegment* out, double& inside, double& listed,
                                      bool& traced) {
  const core::TileGeometry& g = f.tiles;
  const core::PixelRect p = g.regionPixels(r);
  const float dt = f.march.dt;
  const float pad = f.march.mode == core::Mode::Iso ? dt : 0.0f;
  traced = false;
  if (p.empty()) return 0;  // a region whose rays all miss gets no list from the traversal itself
  traced = true;
  const core::Ray centre =
      core::generateRay(f.camera, 0.5f * float(p.x0 + p.x1), 0.5f * float(p.y0 + p.y1));
  SpanSet set;
  if (conservative) {
    traceRegionBeam(tree, table, f, p, centre, pad, set);
  } else {
    const int xs[2] = {p.x0, p.x1}, ys[2] = {p.y0, p.y1};
    for (int cy = 0; cy < 2; ++cy) {
      for (int cx = 0; cx < 2; ++cx) {
        const core::Ray ray = core::generateRay(f.camera, float(xs[cx]), float(ys[cy]));
        const IndexRay ir = indexRayOf(ray, f);
        const float d = roundingAllowance(ir.origin, f.dims);
        traceInto(tree, table, ir, ConstantDilation{core::make3(d, d, d)}, dt, pad, set);
      }
    }
  }
  set.cap(cap);
  const int n = set.n;
  const core::Ray ci = core::toIndexSpace(centre, f.volumeOrigin, f.invSpacing);
  const core::Interval box = core::intersect(ci, f.march.box, 0.0f, kFar);
  if (!core::isEmpty(box)) {
    inside += double(box.t1) - double(box.t0);
    for (int i = 0; i < n; ++i) {
      const double a = fmax(double(set.s[i].x) * dt, double(box.t0));
      const double b = fmin(double(set.s[i].y) * dt, double(box.t1));
      if (b > a) listed += b - a;
    }
  }
  for (int i = 0; i < n; ++i) {
    out[i] = core::RaySegment{float(double(set.s[i].x) * dt), float(double(set.s[i].y) * dt)};
  }
  return n;
}

}  // namespace volcast::cuda::gpustage1
