// Stage 1: the contributing-segment work lists of a range of tiles, in the flat layout of
// core/worklist.h, multithreaded over corner rows and regions (OpenMP).
//
// Two modes (EssMode):
//  - Corners (the seed's approximation, section 6.4.1): one exact ray through every region
//    corner (pixel coordinates x0, x1 = x0 + k, ...: a ray every k-th pixel, shared by the up to
//    four regions meeting there); a region gets the union of its four corner lists. Rays inside
//    the region may cross non-empty space none of its corners crosses: the image can differ.
//  - Conservative: one ray through the region's centre against an octree whose boxes are dilated
//    by the region's beam radius (perspective: spread * distance; orthographic: constant); every
//    pixel ray of the region that crosses a non-empty leaf does so at a t inside the list, so
//    the image is identical to rendering without skipping (proof in worklist_builder.cpp).
// Segments are merged, snapped outward to the base lattice m * dt and capped at
// maxSegmentsPerRegion by merging the smallest gaps. They lie within the traversing ray's interval
// of the volume box (corners: the corner ray's; conservative: the centre ray's against the box
// dilated by the beam radius, which holds every pixel ray's box interval), widened by the
// snapping (< dt) and, in iso mode, by the dt padding; a region whose rays all miss gets none.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/lattice_spans.h"
#include "accel/minmax_octree.h"
#include "accel/octree_view.h"
#include "accel/opacity_range_table.h"
#include "core/frame.h"
#include "volcast/render_options.h"

namespace volcast::accel {

struct WorklistBuildOptions {
  EssMode mode = EssMode::Conservative;                    // Corners or Conservative
  int maxSegmentsPerRegion = core::kMaxSegmentsPerRegion;  // 1 .. kMaxSegmentsPerRegion
  int threads = 0;                                         // 0 = all hardware threads
};

struct WorklistBuildStats {
  double ms = 0;               // wall time of build()
  uint64_t rays = 0;           // octree traversals (corner rays or region centre rays)
  uint64_t nodesVisited = 0;   // octree nodes popped over all traversals
  uint64_t regions = 0;        // regions holding pixels
  uint64_t segments = 0;       // segments written
  uint64_t cappedRegions = 0;  // regions whose list was merged down to the cap
  int maxSegmentsInRegion = 0;
  // On each region's centre ray: length inside the volume box, and the part of it inside the
  // region's list (t units). 1 - listed / inside estimates the fraction of samples skipped.
  double insideLength = 0;
  double listedLength = 0;
  int threads = 0;
  double skippedEstimate() const {
    return insideLength > 0 ? 1.0 - listedLength / insideLength : 0;
  }
};

// Host-side owner of one build's lists; view() is what the renderers consume.
struct Worklist {
  std::vector<uint32_t> regionBegin;  // regionCount() + 1 offsets into segments; [0] == 0
  std::vector<core::RaySegment> segments;
  int firstRegion = 0;  // global index of the first region (tileBegin * regionsPerTile)

  int regionCount() const { return regionBegin.empty() ? 0 : int(regionBegin.size()) - 1; }
  core::WorklistView view() const {
    return core::WorklistView{regionBegin.data(), segments.data(), firstRegion, regionCount()};
  }
};

// The CPU's stage 1: accel/region_builder.h's buildRegionList per region, on OpenMP threads.
class WorklistBuilder {
 public:
  explicit WorklistBuilder(const MinMaxOctree& tree) : tree_(&tree) {}

  // Builds the lists of tiles [tileBegin, tileEnd) of the frame. The octree must be built from
  // the frame's volume; table from the frame's baked TF. Not reentrant: concurrent builds need
  // one builder each (they may share the octree).
  WorklistBuildStats build(const core::FrameParams& frame, const OpacityRangeTable& table,
                           int tileBegin, int tileEnd, const WorklistBuildOptions& options,
                           Worklist& out);

  // Corner rays of one row of region corners: lists of columns [colFirst, colFirst + count).
  struct CornerRow {
    int colFirst = 0;
    std::vector<uint32_t> begin;  // count + 1 offsets into spans
    std::vector<LatticeSpan> spans;
  };
  using CornerRows = std::vector<CornerRow>;

 private:
  void indexCorners(const core::TileGeometry& g, int firstRegion, int regionCount);
  void traceCornerRows(const core::FrameParams& f, const OctreeView& tree,
                       const RangeTableView& table, int firstRegion, int regionCount, int threads,
                       WorklistBuildStats& st);
  void buildRegions(const core::FrameParams& f, const OctreeView& tree, const RangeTableView& table,
                    const WorklistBuildOptions& o, int firstRegion, int regionCount, int threads,
                    WorklistBuildStats& st);
  void compact(int firstRegion, int regionCount, int cap, int threads, Worklist& out) const;

  const MinMaxOctree* tree_;
  std::vector<int> xIndex_, yIndex_, xs_, ys_, rowColMin_, rowColMax_;
  CornerRows rows_;
  std::vector<core::RaySegment> regionScratch_;
  std::vector<uint32_t> regionCount_;
};

}  // namespace volcast::accel
