// Why the conservative lists lose no visible sample (DVR; MIP and iso follow below).
//  1. A sample the renderer takes at computed position p reads the eight voxels of cell
//     floor(p) (clamped), which all belong to the leaf L whose box holds that cell; its value is
//     a convex combination of them, so it lies in L's range (widened by 1e-5 for rounding). If
//     its opacity is non-zero, L is needed, and p lies in L's box.
//  2. The pixel ray's exact point at that t is within rounding of p, far less than the
//     allowance delta every box is dilated by.
//  3. Perspective: all rays leave the eye with unit world directions, so at the same t the
//     pixel ray's point is within t * |d_pixel - d_centre| <= t * spread of the centre ray's
//     point. spread is taken over the region's four extreme pixel rays: the angle to the centre
//     direction is quasi-convex over the image plane (its sublevel sets are cone sections), so
//     its maximum over the region's pixels is at a corner pixel. t <= the node's farthest-corner
//     distance, so the centre ray's point at t lies in L dilated by spread * that distance per
//     axis (converted to index units), plus delta. Orthographic rays are parallel: the offset is
//     constant, the largest corner-to-centre origin distance.
//  4. The slab test of the centre ray against that dilated box therefore returns an interval
//     holding t; outward snapping and merging only grow it. Parents hold their children's
//     dilated boxes (box and farthest distance both grow), so no needed leaf is cut off above.
//  MIP keeps every node whose max reaches the lowest visible value: the ray's maximum sample, if
//  visible, lies in such a leaf and is taken; if it is not visible, neither is any sample, and
//  the pixel is the background with or without skipping. Iso: between two consecutive samples
//  on opposite sides of the iso value the field passes through (iso +- rounding) at some point q
//  (intermediate values); q's leaf is needed, its interval holds a t within [t_{k-1}, t_k], and
//  lists are padded by dt on both sides in iso mode, so both samples of the pair are taken,
//  consecutive, and the first crossing is the same one.
#include "accel/worklist_builder.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "accel/octree_traversal.h"
#include "volcast/error.h"

namespace volcast::accel {

namespace {

constexpr float kFar = 3.0e38f;

// Index-space dilation that covers float rounding of sample positions and slab parameters
// (hundreds of ulps of the largest coordinate involved).
float roundingAllowance(core::Vec3 origin, core::Int3 dims) {
  const float s = std::max({std::fabs(origin.x), std::fabs(origin.y), std::fabs(origin.z),
                            float(dims.x), float(dims.y), float(dims.z)});
  return 1e-3f + 1e-5f * s;
}

IndexRay indexRayOf(const core::Ray& world, const core::FrameParams& f) {
  const core::Ray r = core::toIndexSpace(world, f.volumeOrigin, f.invSpacing);
  return IndexRay{r.origin, r.dir};
}

// Spans of one ray; pad widens every leaf interval (dt in iso mode, see the proof above).
template <class Dilation>
int traceSpans(const MinMaxOctree& tree, const OpacityRangeTable& table, const IndexRay& ray,
               const Dilation& dilation, float dt, float pad, std::vector<LatticeSpan>& out) {
  out.clear();
  bool ordered = true;
  const int visited = traverseOctree(tree, table, ray, 0.0f, kFar, dilation, [&](float a, float b) {
    ordered = appendSpan(out, snapOutward(a - pad, b + pad, dt)) && ordered;
  });
  if (!ordered) coalesce(out);
  return visited;
}

// One exact ray (corners mode): dilated by the rounding allowance only.
int traceExactRay(const MinMaxOctree& tree, const OpacityRangeTable& table,
                  const core::FrameParams& f, const core::Ray& world, float pad,
                  std::vector<LatticeSpan>& out) {
  const IndexRay r = indexRayOf(world, f);
  const float d = roundingAllowance(r.origin, f.dims);
  return traceSpans(tree, table, r, ConstantDilation{core::make3(d, d, d)}, f.march.dt, pad, out);
}

// The region's centre ray against the octree dilated by the region's beam (conservative mode).
int traceRegionBeam(const MinMaxOctree& tree, const OpacityRangeTable& table,
                    const core::FrameParams& f, core::PixelRect p, const core::Ray& centre,
                    float pad, std::vector<LatticeSpan>& out) {
  const core::CameraFrame& c = f.camera;
  const core::Ray corner[4] = {core::pixelRay(c, p.x0, p.y0), core::pixelRay(c, p.x1 - 1, p.y0),
                               core::pixelRay(c, p.x0, p.y1 - 1),
                               core::pixelRay(c, p.x1 - 1, p.y1 - 1)};
  const IndexRay r = indexRayOf(centre, f);
  const float delta = roundingAllowance(r.origin, f.dims);
  if (c.orthographic) {
    float rho = 0;
    for (const core::Ray& q : corner)
      rho = std::max(rho, core::length(q.origin - centre.origin));
    rho = rho * (1.0f + 1e-4f);
    const core::Vec3 g = core::make3(rho * f.invSpacing.x + delta, rho * f.invSpacing.y + delta,
                                     rho * f.invSpacing.z + delta);
    return traceSpans(tree, table, r, ConstantDilation{g}, f.march.dt, pad, out);
  }
  float spread = 0;
  for (const core::Ray& q : corner)
    spread = std::max(spread, core::length(q.dir - centre.dir));
  ConeDilation cone;
  cone.eye = r.origin;
  cone.invSpacing = f.invSpacing;
  cone.spacing = core::make3(1.0f / f.invSpacing.x, 1.0f / f.invSpacing.y, 1.0f / f.invSpacing.z);
  cone.spread = spread * (1.0f + 1e-4f) + 1e-6f;
  cone.delta = delta;
  return traceSpans(tree, table, r, cone, f.march.dt, pad, out);
}

// Length of [T0, T1] (the centre ray inside the box) and of its part inside the spans.
void measureCoverage(const core::FrameParams& f, const core::Ray& centre,
                     const std::vector<LatticeSpan>& spans, double& inside, double& listed) {
  const core::Ray r = core::toIndexSpace(centre, f.volumeOrigin, f.invSpacing);
  const core::Interval box = core::intersect(r, f.march.box, 0.0f, kFar);
  if (core::isEmpty(box)) return;
  inside += double(box.t1) - double(box.t0);
  for (const LatticeSpan& s : spans) {
    const double a = std::max(double(s.m0) * f.march.dt, double(box.t0));
    const double b = std::min(double(s.m1) * f.march.dt, double(box.t1));
    if (b > a) listed += b - a;
  }
}

core::Ray regionCentreRay(const core::FrameParams& f, core::PixelRect p) {
  return core::generateRay(f.camera, 0.5f * float(p.x0 + p.x1), 0.5f * float(p.y0 + p.y1));
}

}  // namespace

WorklistBuildStats WorklistBuilder::build(const core::FrameParams& f,
                                          const OpacityRangeTable& table, int tileBegin,
                                          int tileEnd, const WorklistBuildOptions& o,
                                          Worklist& out) {
  const auto start = std::chrono::steady_clock::now();
  const core::TileGeometry& g = f.tiles;
  if (tileBegin < 0 || tileEnd < tileBegin || tileEnd > g.tileCount()) {
    throw Error(ErrorKind::Usage, "work lists: tile range: expected within [0, " +
                                      std::to_string(g.tileCount()) + "], found [" +
                                      std::to_string(tileBegin) + ", " + std::to_string(tileEnd) +
                                      ")");
  }
  if (o.mode != EssMode::Corners && o.mode != EssMode::Conservative) {
    throw Error(ErrorKind::Usage, "work lists: mode: expected corners or conservative");
  }
  if (o.maxSegmentsPerRegion < 1 || o.maxSegmentsPerRegion > core::kMaxSegmentsPerRegion) {
    throw Error(ErrorKind::Usage, "work lists: segments per region: expected 1.." +
                                      std::to_string(core::kMaxSegmentsPerRegion) + ", found " +
                                      std::to_string(o.maxSegmentsPerRegion));
  }
  const core::Int3 td = tree_->volumeDims();
  if (tree_->empty() || td.x != f.dims.x || td.y != f.dims.y || td.z != f.dims.z) {
    throw Error(ErrorKind::Usage, "work lists: the octree was not built from this frame's volume");
  }
  if (table.mode() != f.march.mode) {
    throw Error(ErrorKind::Usage, "work lists: the opacity range table is for another mode");
  }

  const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
  const int cap = o.maxSegmentsPerRegion;
  const int rpt = g.regionsPerTile();
  const int firstRegion = tileBegin * rpt;
  const int regionCount = (tileEnd - tileBegin) * rpt;
  const float dt = f.march.dt;
  const float pad = f.march.mode == core::Mode::Iso ? dt : 0.0f;
  const MinMaxOctree& tree = *tree_;

  WorklistBuildStats st;
  st.threads = threads;
  regionScratch_.resize(size_t(regionCount) * size_t(cap));
  regionCount_.assign(size_t(regionCount), 0);

  // Corners: the distinct corner coordinates of the range's regions, and per corner row the
  // columns its regions need; then every needed corner ray once.
  if (o.mode == EssMode::Corners) {
    xIndex_.assign(size_t(g.imageWidth) + 1, -1);
    yIndex_.assign(size_t(g.imageHeight) + 1, -1);
    for (int r = 0; r < regionCount; ++r) {
      const core::PixelRect p = g.regionPixels(firstRegion + r);
      if (p.empty()) continue;
      xIndex_[size_t(p.x0)] = xIndex_[size_t(p.x1)] = 0;
      yIndex_[size_t(p.y0)] = yIndex_[size_t(p.y1)] = 0;
    }
    xs_.clear();
    ys_.clear();
    for (int x = 0; x <= g.imageWidth; ++x) {
      if (xIndex_[size_t(x)] == 0) {
        xIndex_[size_t(x)] = int(xs_.size());
        xs_.push_back(x);
      }
    }
    for (int y = 0; y <= g.imageHeight; ++y) {
      if (yIndex_[size_t(y)] == 0) {
        yIndex_[size_t(y)] = int(ys_.size());
        ys_.push_back(y);
      }
    }
    rowColMin_.assign(ys_.size(), int(xs_.size()));
    rowColMax_.assign(ys_.size(), -1);
    for (int r = 0; r < regionCount; ++r) {
      const core::PixelRect p = g.regionPixels(firstRegion + r);
      if (p.empty()) continue;
      for (int y : {p.y0, p.y1}) {
        const size_t j = size_t(yIndex_[size_t(y)]);
        rowColMin_[j] = std::min(rowColMin_[j], xIndex_[size_t(p.x0)]);
        rowColMax_[j] = std::max(rowColMax_[j], xIndex_[size_t(p.x1)]);
      }
    }
    if (rows_.size() < ys_.size()) rows_.resize(ys_.size());
    const int rowCount = int(ys_.size());
    uint64_t rays = 0, visited = 0;
#pragma omp parallel num_threads(threads) reduction(+ : rays, visited)
    {
      std::vector<LatticeSpan> spans;
#pragma omp for schedule(dynamic, 1)
      for (int j = 0; j < rowCount; ++j) {
        CornerRow& row = rows_[size_t(j)];
        row.colFirst = rowColMin_[size_t(j)];
        row.begin.assign(1, 0);
        row.spans.clear();
        for (int col = rowColMin_[size_t(j)]; col <= rowColMax_[size_t(j)]; ++col) {
          const core::Ray ray =
              core::generateRay(f.camera, float(xs_[size_t(col)]), float(ys_[size_t(j)]));
          visited += uint64_t(traceExactRay(tree, table, f, ray, pad, spans));
          ++rays;
          row.spans.insert(row.spans.end(), spans.begin(), spans.end());
          row.begin.push_back(uint32_t(row.spans.size()));
        }
      }
    }
    st.rays += rays;
    st.nodesVisited += visited;
  }

  // Regions: union of the corner lists, or the region's beam; then cap and stage.
  uint64_t rays = 0, visited = 0, nonEmpty = 0, capped = 0;
  double inside = 0, listed = 0;
  int maxInRegion = 0;
#pragma omp parallel num_threads(threads) reduction(+ : rays, visited, nonEmpty, capped, inside, \
                                                        listed) reduction(max : maxInRegion)
  {
    std::vector<LatticeSpan> spans;
    std::vector<int> gapScratch;
#pragma omp for schedule(dynamic, 16)
    for (int r = 0; r < regionCount; ++r) {
      const core::PixelRect p = g.regionPixels(firstRegion + r);
      if (p.empty()) continue;
      ++nonEmpty;
      const core::Ray centre = regionCentreRay(f, p);
      if (o.mode == EssMode::Conservative) {
        visited += uint64_t(traceRegionBeam(tree, table, f, p, centre, pad, spans));
        ++rays;
      } else {
        spans.clear();
        for (int y : {p.y0, p.y1}) {
          const CornerRow& row = rows_[size_t(yIndex_[size_t(y)])];
          for (int x : {p.x0, p.x1}) {
            const size_t c = size_t(xIndex_[size_t(x)] - row.colFirst);
            spans.insert(spans.end(), row.spans.begin() + row.begin[c],
                         row.spans.begin() + row.begin[c + 1]);
          }
        }
        coalesce(spans);
      }
      if (int(spans.size()) > cap) {
        capSpans(spans, cap, gapScratch);
        ++capped;
      }
      measureCoverage(f, centre, spans, inside, listed);
      core::RaySegment* dst = regionScratch_.data() + size_t(r) * size_t(cap);
      for (size_t i = 0; i < spans.size(); ++i) {
        dst[i] = core::RaySegment{float(double(spans[i].m0) * dt), float(double(spans[i].m1) * dt)};
      }
      regionCount_[size_t(r)] = uint32_t(spans.size());
      maxInRegion = std::max(maxInRegion, int(spans.size()));
    }
  }
  st.rays += rays;
  st.nodesVisited += visited;
  st.regions = nonEmpty;
  st.cappedRegions = capped;
  st.insideLength = inside;
  st.listedLength = listed;
  st.maxSegmentsInRegion = maxInRegion;

  // Compact into the flat layout.
  out.firstRegion = firstRegion;
  out.regionBegin.resize(size_t(regionCount) + 1);
  out.regionBegin[0] = 0;
  for (int r = 0; r < regionCount; ++r) {
    out.regionBegin[size_t(r) + 1] = out.regionBegin[size_t(r)] + regionCount_[size_t(r)];
  }
  out.segments.resize(out.regionBegin[size_t(regionCount)]);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int r = 0; r < regionCount; ++r) {
    std::copy_n(regionScratch_.data() + size_t(r) * size_t(cap), regionCount_[size_t(r)],
                out.segments.data() + out.regionBegin[size_t(r)]);
  }
  st.segments = out.segments.size();
  st.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return st;
}

}  // namespace volcast::accel
