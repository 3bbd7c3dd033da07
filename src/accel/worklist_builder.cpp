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

#include "accel/region_builder.h"
#include "volcast/error.h"

namespace volcast::accel {

namespace {

// The CPU's corner rays come from the rows traced before the regions: each corner ray once.
struct SharedCorners {
  const std::vector<int>& xIndex;
  const std::vector<int>& yIndex;
  const WorklistBuilder::CornerRows& rows;
  void operator()(int x, int y, float /*pad: applied when the row was traced*/,
                  SpanList& spans) const {
    const auto& row = rows[size_t(yIndex[size_t(y)])];
    const size_t c = size_t(xIndex[size_t(x)] - row.colFirst);
    for (uint32_t i = row.begin[c]; i < row.begin[c + 1]; ++i)
      spans.add(row.spans[i]);
  }
};

void checkBuild(const core::FrameParams& f, const MinMaxOctree& tree,
                const OpacityRangeTable& table, int tileBegin, int tileEnd,
                const WorklistBuildOptions& o) {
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
  const core::Int3 td = tree.volumeDims();
  if (tree.empty() || td.x != f.dims.x || td.y != f.dims.y || td.z != f.dims.z) {
    throw Error(ErrorKind::Usage, "work lists: the octree was not built from this frame's volume");
  }
  if (!traversable(tree.view(), kOctreeMaxLevels)) {
    throw Error(ErrorKind::Usage, "work lists: octree wider than 2^19 leaves along an axis");
  }
  if (table.mode() != f.march.mode) {
    throw Error(ErrorKind::Usage, "work lists: the opacity range table is for another mode");
  }
}

}  // namespace

WorklistBuildStats WorklistBuilder::build(const core::FrameParams& f,
                                          const OpacityRangeTable& table, int tileBegin,
                                          int tileEnd, const WorklistBuildOptions& o,
                                          Worklist& out) {
  const auto start = std::chrono::steady_clock::now();
  checkBuild(f, *tree_, table, tileBegin, tileEnd, o);
  const int threads = o.threads > 0 ? o.threads : omp_get_num_procs();
  const int rpt = f.tiles.regionsPerTile();
  const int firstRegion = tileBegin * rpt;
  const int regionCount = (tileEnd - tileBegin) * rpt;
  const OctreeView tree = tree_->view();
  const RangeTableView ranges = table.view();

  WorklistBuildStats st;
  st.threads = threads;
  if (o.mode == EssMode::Corners) {
    traceCornerRows(f, tree, ranges, firstRegion, regionCount, threads, st);
  }
  buildRegions(f, tree, ranges, o, firstRegion, regionCount, threads, st);
  compact(firstRegion, regionCount, o.maxSegmentsPerRegion, threads, out);
  st.segments = out.segments.size();
  st.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return st;
}

// Corners: the distinct corner coordinates of the range's regions, and per corner row the
// columns its regions need; then every needed corner ray once.
void WorklistBuilder::indexCorners(const core::TileGeometry& g, int firstRegion, int regionCount) {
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
}

void WorklistBuilder::traceCornerRows(const core::FrameParams& f, const OctreeView& tree,
                                      const RangeTableView& table, int firstRegion, int regionCount,
                                      int threads, WorklistBuildStats& st) {
  indexCorners(f.tiles, firstRegion, regionCount);
  const float pad = f.march.mode == core::Mode::Iso ? f.march.dt : 0.0f;
  const int rowCount = int(ys_.size());
  uint64_t rays = 0, visited = 0;
#pragma omp parallel num_threads(threads) reduction(+ : rays, visited)
  {
    SpanList spans;
#pragma omp for schedule(dynamic, 1)
    for (int j = 0; j < rowCount; ++j) {
      CornerRow& row = rows_[size_t(j)];
      row.colFirst = rowColMin_[size_t(j)];
      row.begin.assign(1, 0);
      row.spans.clear();
      for (int col = rowColMin_[size_t(j)]; col <= rowColMax_[size_t(j)]; ++col) {
        spans.clear();
        visited += uint64_t(traceCornerRay<kOctreeMaxLevels>(f, tree, table, xs_[size_t(col)],
                                                             ys_[size_t(j)], pad, spans));
        spans.finish();
        ++rays;
        row.spans.insert(row.spans.end(), spans.spans().begin(), spans.spans().end());
        row.begin.push_back(uint32_t(row.spans.size()));
      }
    }
  }
  st.rays += rays;
  st.nodesVisited += visited;
}

// Regions: the shared region builder per region, into fixed-stride scratch slots.
void WorklistBuilder::buildRegions(const core::FrameParams& f, const OctreeView& tree,
                                   const RangeTableView& table, const WorklistBuildOptions& o,
                                   int firstRegion, int regionCount, int threads,
                                   WorklistBuildStats& st) {
  const int cap = o.maxSegmentsPerRegion;
  const bool conservative = o.mode == EssMode::Conservative;
  const SharedCorners corners{xIndex_, yIndex_, rows_};
  regionScratch_.resize(size_t(regionCount) * size_t(cap));
  regionCount_.assign(size_t(regionCount), 0);
  uint64_t rays = 0, visited = 0, nonEmpty = 0, capped = 0;
  double inside = 0, listed = 0;
  int maxInRegion = 0;
#pragma omp parallel num_threads(threads) reduction(+ : rays, visited, nonEmpty, capped, inside, \
                                                        listed) reduction(max : maxInRegion)
  {
    SpanList spans;
    RegionTally t;
#pragma omp for schedule(dynamic, 16)
    for (int r = 0; r < regionCount; ++r) {
      core::RaySegment* dst = regionScratch_.data() + size_t(r) * size_t(cap);
      regionCount_[size_t(r)] = uint32_t(buildRegionList<kOctreeMaxLevels>(
          f, tree, table, conservative, cap, firstRegion + r, spans, corners, dst, t));
    }
    rays += t.traversals;
    visited += t.visited;
    nonEmpty += t.regions;
    capped += t.capped;
    inside += t.inside;
    listed += t.listed;
    maxInRegion = std::max(maxInRegion, t.maxSegments);
  }
  st.rays += rays;
  st.nodesVisited += visited;
  st.regions = nonEmpty;
  st.cappedRegions = capped;
  st.insideLength = inside;
  st.listedLength = listed;
  st.maxSegmentsInRegion = maxInRegion;
}

// Compacts the scratch slots into the flat layout.
void WorklistBuilder::compact(int firstRegion, int regionCount, int cap, int threads,
                              Worklist& out) const {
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
}

}  // namespace volcast::accel
