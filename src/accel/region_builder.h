// Stage 1 for one region, host + device (VOLCAST_HD): its list of ray segments from the octree,
// the opacity range table and the frame. The CPU builder's threads (worklist_builder.cpp) and the
// GPU builder's kernel (cuda/gpu_worklist_builder.cu) both call buildRegionList; they differ
// only in the span container (SpanList / SpanSet) and in where corner rays come from (the CPU
// traces each corner once and shares it between the four regions that meet there; a GPU thread
// traces its region's four). worklist_builder.cpp holds the proof that the lists are conservative.
#pragma once

#include <math.h>

#include <cstdint>

#include "accel/lattice_spans.h"
#include "accel/octree_traversal.h"
#include "accel/octree_view.h"
#include "core/frame.h"
#include "core/worklist.h"

namespace volcast::accel {

inline constexpr float kFar = 3.0e38f;

// What a builder sums over its regions.
struct RegionTally {
  double inside = 0;  // length of the centre rays inside the volume box
  double listed = 0;  // the part of it inside the lists
  uint64_t regions = 0, traversals = 0, visited = 0, capped = 0;
  int maxSegments = 0;
};

// Index-space dilation that covers float rounding of sample positions and slab parameters
// (hundreds of ulps of the largest coordinate involved).
VOLCAST_HDI float roundingAllowance(core::Vec3 o, core::Int3 d) {
  const float s = fmaxf(fmaxf(fmaxf(fabsf(o.x), fabsf(o.y)), fmaxf(fabsf(o.z), float(d.x))),
                        fmaxf(float(d.y), float(d.z)));
  return 1e-3f + 1e-5f * s;
}

VOLCAST_HDI IndexRay indexRayOf(const core::Ray& world, const core::FrameParams& f) {
  const core::Ray r = core::toIndexSpace(world, f.volumeOrigin, f.invSpacing);
  return IndexRay{r.origin, r.dir};
}

// Adds one ray's spans; pad widens every leaf interval (dt in iso mode, see the proof).
template <int StackLevels, class Dilation, class Spans>
VOLCAST_HDI int traceSpans(const OctreeView& tree, const RangeTableView& table, const IndexRay& ray,
                           const Dilation& dilation, float dt, float pad, Spans& spans) {
  return traverseOctree<StackLevels>(tree, table, ray, 0.0f, kFar, dilation, [&](float a, float b) {
    spans.add(snapOutward(a - pad, b + pad, dt));
  });
}

// One exact ray through pixel corner (x, y) (corners mode): dilated by the rounding allowance.
template <int StackLevels, class Spans>
VOLCAST_HDI int traceCornerRay(const core::FrameParams& f, const OctreeView& tree,
                               const RangeTableView& table, int x, int y, float pad, Spans& spans) {
  const IndexRay r = indexRayOf(core::generateRay(f.camera, float(x), float(y)), f);
  const float d = roundingAllowance(r.origin, f.dims);
  return traceSpans<StackLevels>(tree, table, r, ConstantDilation{core::make3(d, d, d)}, f.march.dt,
                                 pad, spans);
}

// The region's centre ray against the octree dilated by the region's beam (conservative mode).
template <int StackLevels, class Spans>
VOLCAST_HDI int traceRegionBeam(const core::FrameParams& f, const OctreeView& tree,
                                const RangeTableView& table, core::PixelRect p,
                                const core::Ray& centre, float pad, Spans& spans) {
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
    return traceSpans<StackLevels>(tree, table, r, g, f.march.dt, pad, spans);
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
  return traceSpans<StackLevels>(tree, table, r, cone, f.march.dt, pad, spans);
}

// Adds the length of [T0, T1] (the centre ray inside the box) and of its part inside the spans.
template <class Spans>
VOLCAST_HDI void measureCoverage(const core::FrameParams& f, const core::Ray& centre,
                                 const Spans& spans, RegionTally& tally) {
  const core::Ray r = core::toIndexSpace(centre, f.volumeOrigin, f.invSpacing);
  const core::Interval box = core::intersect(r, f.march.box, 0.0f, kFar);
  if (core::isEmpty(box)) return;
  tally.inside += double(box.t1) - double(box.t0);
  const double dt = f.march.dt;
  for (int i = 0; i < spans.size(); ++i) {
    const double a = fmax(double(spans[i].m0) * dt, double(box.t0));
    const double b = fmin(double(spans[i].m1) * dt, double(box.t1));
    if (b > a) tally.listed += b - a;
  }
}

// The corner rays of a GPU thread: traced here, for its region alone.
template <int StackLevels>
struct TraceCorners {
  const core::FrameParams& f;
  const OctreeView& tree;
  const RangeTableView& table;
  template <class Spans>
  VOLCAST_HDI void operator()(int x, int y, float pad, Spans& spans) const {
    traceCornerRay<StackLevels>(f, tree, table, x, y, pad, spans);
  }
};

// The list of region r (global index) into out[0 .. cap); returns its length. Conservative: the
// region's beam; corners: the union of corners(x, y, pad, spans) over its four pixel corners.
// A region without pixels gets no list.
template <int StackLevels, class Spans, class Corners>
VOLCAST_HD inline int buildRegionList(const core::FrameParams& f, const OctreeView& tree,
                                      const RangeTableView& table, bool conservative, int cap,
                                      int r, Spans& spans, const Corners& corners,
                                      core::RaySegment* out, RegionTally& tally) {
  const core::PixelRect p = f.tiles.regionPixels(r);
  if (p.empty()) return 0;
  ++tally.regions;
  const float dt = f.march.dt;
  const float pad = f.march.mode == core::Mode::Iso ? dt : 0.0f;
  const core::Ray centre =
      core::generateRay(f.camera, 0.5f * float(p.x0 + p.x1), 0.5f * float(p.y0 + p.y1));
  spans.clear();
  if (conservative) {
    tally.visited += uint64_t(traceRegionBeam<StackLevels>(f, tree, table, p, centre, pad, spans));
    ++tally.traversals;
  } else {
    corners(p.x0, p.y0, pad, spans);
    corners(p.x1, p.y0, pad, spans);
    corners(p.x0, p.y1, pad, spans);
    corners(p.x1, p.y1, pad, spans);
  }
  spans.finish();
  if (spans.capTo(cap)) ++tally.capped;
  measureCoverage(f, centre, spans, tally);
  const int n = spans.size();
  for (int i = 0; i < n; ++i) {
    out[i] = core::RaySegment{float(double(spans[i].m0) * dt), float(double(spans[i].m1) * dt)};
  }
  tally.maxSegments = n > tally.maxSegments ? n : tally.maxSegments;
  return n;
}

}  // namespace volcast::accel
