// Stage 1 on the GPU. Compiled without FMA contraction (src/cuda/cuda_target.cmake) so that
// every slab test, dilation and lattice snap rounds as the host builder's does; the functions
// below mirror src/accel/{octree_traversal.h, lattice_spans.h, worklist_builder.cpp} one by one
// (the proof of conservativeness is in worklist_builder.cpp).
#include "cuda/gpu_worklist_builder.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cub/device/device_scan.cuh>
#include <string>

#include "cuda/cuda_check.h"
#include "cuda/device_buffer.h"
#include "volcast/error.h"

namespace volcast::cuda {

namespace {

constexpr float kFar = 3.0e38f;
constexpr int kMaxLevels = GpuWorklistBuilder::kMaxLevels;
constexpr int kOpen = GpuWorklistBuilder::kMaxOpenSpans;
constexpr int kStack = 8 * kMaxLevels;  // > 1 + 7 * (levels - 2): pops push at most 8
constexpr int kBuildThreads = 128;

struct DeviceOctree {
  const float2* nodes = nullptr;
  int levels = 0;
  int leafSize = 8;
  core::Int3 dims;
  core::Int3 levelDims[kMaxLevels];
  unsigned long long levelOffset[kMaxLevels];
};

struct DeviceRangeTable {
  const int* prefix = nullptr;
  int size = 0;
  int firstVisible = 0;
  int mode = 0;
  float windowLo = 0, windowInvWidth = 1, iso = 0, eps = 1e-5f;
};

// --- accel::OpacityRangeTable (its prefix form; its thresholds give the same answers) ---------

__device__ int entryIndex(const DeviceRangeTable& t, float v) {
  const float x = core::normalizeScalar(v, t.windowLo, t.windowInvWidth) * float(t.size - 1);
  const int i = int(x);
  return i > t.size - 2 ? t.size - 2 : i;
}

__device__ int visibleBetween(const DeviceRangeTable& t, int a, int b) {
  return __ldg(t.prefix + b + 1) - __ldg(t.prefix + a);
}

__device__ bool needed(const DeviceRangeTable& t, float2 r) {
  switch (t.mode) {
    case int(core::Mode::Dvr):
      return visibleBetween(t, entryIndex(t, r.x - t.eps), entryIndex(t, r.y + t.eps) + 1) > 0;
    case int(core::Mode::Mip):
      return entryIndex(t, r.y + t.eps) + 1 >= t.firstVisible;
    default:
      return r.x - t.eps <= t.iso && r.y + t.eps >= t.iso;
  }
}

__device__ bool fullyNeeded(const DeviceRangeTable& t, float2 r) {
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

__device__ float2 nodeRange(const DeviceOctree& t, int level, int x, int y, int z) {
  const core::Int3 d = t.levelDims[level];
  return __ldg(t.nodes + t.levelOffset[level] +
               ((unsigned long long)z * unsigned(d.y) + unsigned(y)) * unsigned(d.x) + unsigned(x));
}

__device__ int clampHi(int i, int side, int n) {
  const long long hi = (long long)(i + 1) * side;
  return hi < n - 1 ? int(hi) : n - 1;
}

__device__ core::Aabb nodeBox(const DeviceOctree& t, int level, int x, int y, int z) {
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

__device__ float farther(float a, float b) {
  a = a < 0 ? -a : a;
  b = b < 0 ? -b : b;
  return a > b ? a : b;
}

struct ConstantDilation {
  static constexpr bool kConstant = true;
  core::Vec3 d;
  __device__ core::Vec3 operator()(const core::Aabb&) const { return d; }
  __device__ float axis(int a) const { return a == 0 ? d.x : (a == 1 ? d.y : d.z); }
};

struct ConeDilation {
  static constexpr bool kConstant = false;
  core::Vec3 eye, spacing, invSpacing;
  float spread = 0, delta = 0;
  __device__ core::Vec3 operator()(const core::Aabb& b) const {
    const float fx = farther(b.lo.x - eye.x, b.hi.x - eye.x) * spacing.x;
    const float fy = farther(b.lo.y - eye.y, b.hi.y - eye.y) * spacing.y;
    const float fz = farther(b.lo.z - eye.z, b.hi.z - eye.z) * spacing.z;
    const float r = spread * sqrtf(fx * fx + fy * fy + fz * fz);
    return core::make3(r * invSpacing.x + delta, r * invSpacing.y + delta,
                       r * invSpacing.z + delta);
  }
  __device__ float farSquared(int a, float lo, float hi) const {
    const float e = a == 0 ? eye.x : (a == 1 ? eye.y : eye.z);
    const float s = a == 0 ? spacing.x : (a == 1 ? spacing.y : spacing.z);
    const float f = farther(lo - e, hi - e) * s;
    return f * f;
  }
  __device__ float radius(float farSquaredSum) const { return spread * sqrtf(farSquaredSum); }
};

__device__ bool slabInterval(const IndexRay& r, const float inv[3], core::Vec3 lo, core::Vec3 hi,
                             float tMin, float tMax, float& t0, float& t1) {
  const float o[3] = {r.origin.x, r.origin.y, r.origin.z};
  const float d[3] = {r.dir.x, r.dir.y, r.dir.z};
  const float l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
#pragma unroll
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

__device__ float maxOf(float a, float b, float c, float d) {
  const float ab = a > b ? a : b, cd = c > d ? c : d;
  return ab > cd ? ab : cd;
}
__device__ float minOf(float a, float b, float c, float d) {
  const float ab = a < b ? a : b, cd = c < d ? c : d;
  return ab < cd ? ab : cd;
}

// --- accel/lattice_spans.h: an always-coalesced, sorted set of lattice spans ------------------

struct SpanSet {
  int2 s[kOpen];
  int n = 0;

  // Merges the smallest gap (ties: the earliest); needs n >= 2.
  __device__ void mergeSmallestGap() {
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
  __device__ void insert(int m0, int m1) {
    int i = 0;
    while (i < n && (long long)s[i].y + 1 < m0)
      ++i;
    int j = i, lo = m0, hi = m1;
    while (j < n && (long long)s[j].x <= (long long)hi + 1) {
      lo = min(lo, s[j].x);
      hi = max(hi, s[j].y);
      ++j;
    }
    if (j > i) {  // replace s[i, j) by one span
      s[i] = make_int2(lo, hi);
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
    s[i] = make_int2(m0, m1);
    ++n;
  }

  __device__ void cap(int c) {
    while (n > c && n >= 2)
      mergeSmallestGap();
  }
};

__device__ int2 snapOutward(float t0, float t1, float dt) {
  const double a = t0, b = t1, inv = 1.0 / double(dt);
  const double margin = 2e-6 * fmax(fabs(a), fabs(b)) + 1e-4 * double(dt);
  constexpr double kLimit = 1 << 30;
  const double m0 = fmin(fmax(floor((a - margin) * inv), -kLimit), kLimit);
  const double m1 = fmin(fmax(ceil((b + margin) * inv), -kLimit), kLimit);
  return make_int2(int(m0), int(m1));
}

// traverseOctree (children tested together, leaves emitted from their parent) + traceSpans.
struct StackEntry {
  unsigned long long key;  // level << 49 | whole << 48 | x << 32 | y << 16 | z
  float t0, t1;
};

__device__ unsigned long long packEntry(int level, bool whole, int x, int y, int z) {
  return (unsigned long long)level << 49 | (unsigned long long)(whole ? 1 : 0) << 48 |
         (unsigned long long)unsigned(x) << 32 | (unsigned long long)unsigned(y) << 16 |
         (unsigned long long)unsigned(z);
}

template <class Dilation>
__device__ void traceInto(const DeviceOctree& tree, const DeviceRangeTable& table,
                          const IndexRay& ray, const Dilation& dilation, float dt, float pad,
                          SpanSet& set) {
  const float tMin = 0.0f, tMax = kFar;
  auto emit = [&](float a, float b) {
    const int2 m = snapOutward(a - pad, b + pad, dt);
    set.insert(m.x, m.y);
  };
  const float o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const float d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
  float inv[3], absInv[3];
  bool flat[3];
#pragma unroll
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
    const float2 range = nodeRange(tree, level, 0, 0, 0);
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
#pragma unroll
    for (int a = 0; a < 3; ++a) {
      const float base = float(2 * ec[a]) * side;
      lo[a][0] = base;
      hi[a][0] = lo[a][1] = base + side < last[a] ? base + side : last[a];
      hi[a][1] = base + 2 * side < last[a] ? base + 2 * side : last[a];
      exists[a][0] = true;
      exists[a][1] = 2 * ec[a] + 1 < cdim[a];
#pragma unroll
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
    const float2* ranges = tree.nodes + tree.levelOffset[cl];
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
        const float2* row =
            ranges + ((unsigned long long)cz * unsigned(cd.y) + unsigned(cy)) * unsigned(cd.x);
        for (int jx = 0; jx < 2; ++jx) {
          const int hx = jx ^ hmask[0];
          if (!exists[0][hx]) continue;
          const int cx = 2 * ec[0] + hx;
          const float2 range = __ldg(row + cx);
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

__device__ float roundingAllowance(core::Vec3 o, core::Int3 d) {
  const float s = fmaxf(fmaxf(fmaxf(fabsf(o.x), fabsf(o.y)), fmaxf(fabsf(o.z), float(d.x))),
                        fmaxf(float(d.y), float(d.z)));
  return 1e-3f + 1e-5f * s;
}

__device__ IndexRay indexRayOf(const core::Ray& world, const core::FrameParams& f) {
  const core::Ray r = core::toIndexSpace(world, f.volumeOrigin, f.invSpacing);
  return IndexRay{r.origin, r.dir};
}

__device__ void traceRegionBeam(const DeviceOctree& tree, const DeviceRangeTable& table,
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

__device__ double warpSum(double v) {
  for (int o = 16; o > 0; o >>= 1)
    v += __shfl_down_sync(0xffffffffu, v, o);
  return v;
}

// One thread per region: its list into scratch[r * cap ...], its length into counts[r].
__global__ void __launch_bounds__(kBuildThreads)
    buildRegionsKernel(const __grid_constant__ core::FrameParams f,
                       const __grid_constant__ DeviceOctree tree, const DeviceRangeTable table,
                       int conservative, int cap, int regionCount, core::RaySegment* scratch,
                       uint32_t* counts, double* coverage) {
  // coverage: [inside, listed, traced regions], summed per warp (the block is whole warps)
  const int r = int(blockIdx.x) * blockDim.x + int(threadIdx.x);
  double inside = 0, listed = 0, traced = 0;
  if (r < regionCount) {
    const core::TileGeometry& g = f.tiles;
    const core::PixelRect p = g.regionPixels(r);
    const float dt = f.march.dt;
    const float pad = f.march.mode == core::Mode::Iso ? dt : 0.0f;
    int n = 0;
    if (!p.empty()) {  // a region whose rays all miss gets no list from the traversal itself
      traced = 1;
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
      n = set.n;
      // measureCoverage on the centre ray.
      const core::Ray ci = core::toIndexSpace(centre, f.volumeOrigin, f.invSpacing);
      const core::Interval box = core::intersect(ci, f.march.box, 0.0f, kFar);
      if (!core::isEmpty(box)) {
        inside = double(box.t1) - double(box.t0);
        for (int i = 0; i < n; ++i) {
          const double a = fmax(double(set.s[i].x) * dt, double(box.t0));
          const double b = fmin(double(set.s[i].y) * dt, double(box.t1));
          if (b > a) listed += b - a;
        }
      }
      core::RaySegment* dst = scratch + size_t(r) * size_t(cap);
      for (int i = 0; i < n; ++i) {
        dst[i] = core::RaySegment{float(double(set.s[i].x) * dt), float(double(set.s[i].y) * dt)};
      }
    }
    counts[r] = uint32_t(n);
  }
  inside = warpSum(inside);
  listed = warpSum(listed);
  traced = warpSum(traced);
  if ((threadIdx.x & 31) == 0 && traced != 0) {
    atomicAdd(coverage, inside);
    atomicAdd(coverage + 1, listed);
    atomicAdd(coverage + 2, traced);
  }
}

// Moves each region's list from its fixed-stride scratch slot to the flat layout, and the
// largest tile total into maxTile.
__global__ void compactKernel(const core::RaySegment* scratch, const uint32_t* begin, int cap,
                              int regionCount, int regionsPerTile, core::RaySegment* out,
                              unsigned* maxTile) {
  const int r = int(blockIdx.x) * blockDim.x + int(threadIdx.x);
  if (r >= regionCount) return;
  const uint32_t b = begin[r], n = begin[r + 1] - b;
  const core::RaySegment* src = scratch + size_t(r) * size_t(cap);
  for (uint32_t i = 0; i < n; ++i)
    out[b + i] = src[i];
  if (r % regionsPerTile == 0) atomicMax(maxTile, begin[r + regionsPerTile] - b);
}

}  // namespace

RangeTableUpload makeRangeTable(const core::Vec4* table, int size, const core::MarchParams& m,
                                float valueMagnitude) {
  if (!table || size < 2) {
    throw Error(ErrorKind::Usage,
                "GPU stage 1: table size: expected >= 2, found " + std::to_string(size));
  }
  RangeTableUpload t;
  t.size = size;
  t.mode = m.mode;
  t.windowLo = m.windowLo;
  t.windowInvWidth = m.windowInvWidth;
  t.iso = m.isoValue;
  t.eps = 1e-5f * (std::isfinite(valueMagnitude) && valueMagnitude > 1.0f ? valueMagnitude : 1.0f);
  t.prefix.assign(size_t(size) + 1, 0);
  t.firstVisible = size;
  for (int i = 0; i < size; ++i) {
    const core::Vec4 e = table[i];
    const bool visible = m.mode == core::Mode::Mip
                             ? (e.x != 0.0f || e.y != 0.0f || e.z != 0.0f || e.w != 0.0f)
                             : e.w > 0.0f;
    t.prefix[size_t(i) + 1] = t.prefix[size_t(i)] + (visible ? 1 : 0);
    if (visible && t.firstVisible == size) t.firstVisible = i;
  }
  return t;
}

struct GpuWorklistBuilder::Impl {
  DeviceOctree tree;
  DeviceBuffer<float2> nodes;
  DeviceBuffer<int> prefix;
  DeviceBuffer<core::RaySegment> scratch, segments;
  DeviceBuffer<uint32_t> counts, begin;
  DeviceBuffer<std::byte> scanTemp;
  DeviceBuffer<double> coverage;
  DeviceBuffer<unsigned> maxTile;
  PinnedBuffer<unsigned char> readback;  // total, maxTile (uint32 each), coverage (3 doubles)
  Stream stream;
  Event start, stop;
  int regionCount = 0;
  uint64_t segmentCount = 0;
};

GpuWorklistBuilder::GpuWorklistBuilder() : impl_(std::make_unique<Impl>()) {
  impl_->coverage.resize(3);
  impl_->maxTile.resize(1);
  impl_->readback.resize(64);
}

GpuWorklistBuilder::~GpuWorklistBuilder() = default;

bool GpuWorklistBuilder::hasOctree() const noexcept {
  return impl_->tree.levels > 0;
}

void GpuWorklistBuilder::setOctree(const OctreeUpload& t) {
  if (!supports(t.levels) || int(t.levelDims.size()) != t.levels ||
      int(t.levelOffset.size()) != t.levels || !t.nodes || t.nodeCount == 0) {
    throw Error(ErrorKind::Usage, "GPU stage 1: octree: expected 1.." + std::to_string(kMaxLevels) +
                                      " levels with nodes, found " + std::to_string(t.levels));
  }
  for (const core::Int3& d : t.levelDims) {
    if (d.x > 0xffff || d.y > 0xffff || d.z > 0xffff) {
      throw Error(ErrorKind::Usage, "GPU stage 1: octree level wider than 65535 nodes");
    }
  }
  Impl& m = *impl_;
  m.tree = DeviceOctree{};
  m.nodes.upload(reinterpret_cast<const float2*>(t.nodes), t.nodeCount, m.stream.get());
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(m.stream.get()));
  m.tree.nodes = m.nodes.get();
  m.tree.levels = t.levels;
  m.tree.leafSize = t.leafSize;
  m.tree.dims = t.dims;
  for (int l = 0; l < t.levels; ++l) {
    m.tree.levelDims[l] = t.levelDims[size_t(l)];
    m.tree.levelOffset[l] = t.levelOffset[size_t(l)];
  }
}

GpuBuildResult GpuWorklistBuilder::build(const core::FrameParams& f, const RangeTableUpload& table,
                                         GpuEssMode mode, int cap, void* streamHandle) {
  Impl& m = *impl_;
  if (!hasOctree()) throw Error(ErrorKind::Usage, "GPU stage 1: no octree was uploaded");
  if (f.dims.x != m.tree.dims.x || f.dims.y != m.tree.dims.y || f.dims.z != m.tree.dims.z) {
    throw Error(ErrorKind::Usage, "GPU stage 1: the octree was not built from this frame's volume");
  }
  if (cap < 1 || cap > core::kMaxSegmentsPerRegion) {
    throw Error(ErrorKind::Usage, "GPU stage 1: segments per region: expected 1.." +
                                      std::to_string(core::kMaxSegmentsPerRegion) + ", found " +
                                      std::to_string(cap));
  }
  if (table.size < 2 || table.prefix.size() != size_t(table.size) + 1 ||
      table.mode != f.march.mode) {
    throw Error(ErrorKind::Usage, "GPU stage 1: the range table does not fit the frame");
  }
  cudaStream_t s = streamHandle ? static_cast<cudaStream_t>(streamHandle) : m.stream.get();
  const core::TileGeometry& g = f.tiles;
  const int rpt = g.regionsPerTile();
  const long long regions = (long long)g.tileCount() * rpt;
  if (regions > (1LL << 30)) throw Error(ErrorKind::Usage, "GPU stage 1: too many regions");
  const int rc = int(regions);

  m.prefix.upload(table.prefix.data(), table.prefix.size(), s);
  DeviceRangeTable dt;
  dt.prefix = m.prefix.get();
  dt.size = table.size;
  dt.firstVisible = table.firstVisible;
  dt.mode = int(table.mode);
  dt.windowLo = table.windowLo;
  dt.windowInvWidth = table.windowInvWidth;
  dt.iso = table.iso;
  dt.eps = table.eps;

  m.scratch.resize(std::max<size_t>(size_t(rc) * size_t(cap), 1));
  m.segments.resize(std::max<size_t>(size_t(rc) * size_t(cap), 1));
  m.counts.resize(size_t(rc) + 1);
  m.begin.resize(size_t(rc) + 1);
  size_t tempBytes = 0;
  VOLCAST_CUDA_CHECK(
      cub::DeviceScan::ExclusiveSum(nullptr, tempBytes, m.counts.get(), m.begin.get(), rc + 1, s));
  m.scanTemp.resize(std::max<size_t>(tempBytes, 1));

  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.coverage.get(), 0, 3 * sizeof(double), s));
  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.maxTile.get(), 0, sizeof(unsigned), s));
  VOLCAST_CUDA_CHECK(cudaMemsetAsync(m.counts.get() + rc, 0, sizeof(uint32_t), s));
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.start.get(), s));
  const int blocks = (rc + kBuildThreads - 1) / kBuildThreads;
  if (rc > 0) {
    buildRegionsKernel<<<blocks, kBuildThreads, 0, s>>>(
        f, m.tree, dt, mode == GpuEssMode::Conservative ? 1 : 0, cap, rc, m.scratch.get(),
        m.counts.get(), m.coverage.get());
    VOLCAST_CUDA_CHECK_LAUNCH("buildRegionsKernel");
  }
  VOLCAST_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(m.scanTemp.get(), tempBytes, m.counts.get(),
                                                   m.begin.get(), rc + 1, s));
  if (rc > 0) {
    compactKernel<<<blocks, kBuildThreads, 0, s>>>(m.scratch.get(), m.begin.get(), cap, rc, rpt,
                                                   m.segments.get(), m.maxTile.get());
    VOLCAST_CUDA_CHECK_LAUNCH("compactKernel");
  }
  VOLCAST_CUDA_CHECK(cudaEventRecord(m.stop.get(), s));
  unsigned char* rb = m.readback.get();
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(rb, m.begin.get() + rc, 4, cudaMemcpyDeviceToHost, s));
  VOLCAST_CUDA_CHECK(cudaMemcpyAsync(rb + 4, m.maxTile.get(), 4, cudaMemcpyDeviceToHost, s));
  VOLCAST_CUDA_CHECK(
      cudaMemcpyAsync(rb + 8, m.coverage.get(), 3 * sizeof(double), cudaMemcpyDeviceToHost, s));
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(s));
  float ms = 0;
  VOLCAST_CUDA_CHECK(cudaEventElapsedTime(&ms, m.start.get(), m.stop.get()));

  GpuBuildResult r;
  uint32_t total = 0, maxTile = 0;
  double cov[3] = {0, 0, 0};
  std::memcpy(&total, rb, 4);
  std::memcpy(&maxTile, rb + 4, 4);
  std::memcpy(cov, rb + 8, sizeof cov);
  r.regionBegin = m.begin.get();
  r.segments = m.segments.get();
  r.regionCount = rc;
  r.ms = ms;
  r.segmentCount = total;
  r.maxSegmentsPerTile = int(maxTile);
  r.insideLength = cov[0];
  r.listedLength = cov[1];
  // Traversals: one beam per traced region, or its four corner rays.
  const uint64_t traced = uint64_t(cov[2]);
  r.rays = mode == GpuEssMode::Conservative ? traced : 4 * traced;
  m.regionCount = rc;
  m.segmentCount = total;
  return r;
}

void GpuWorklistBuilder::download(std::vector<uint32_t>& regionBegin,
                                  std::vector<core::RaySegment>& segments) const {
  const Impl& m = *impl_;
  regionBegin.assign(size_t(m.regionCount) + 1, 0);
  segments.assign(size_t(m.segmentCount), core::RaySegment{0, 0});
  if (m.regionCount == 0) return;
  VOLCAST_CUDA_CHECK(cudaMemcpy(regionBegin.data(), m.begin.get(),
                                regionBegin.size() * sizeof(uint32_t), cudaMemcpyDeviceToHost));
  if (!segments.empty()) {
    VOLCAST_CUDA_CHECK(cudaMemcpy(segments.data(), m.segments.get(),
                                  segments.size() * sizeof(core::RaySegment),
                                  cudaMemcpyDeviceToHost));
  }
}

}  // namespace volcast::cuda
