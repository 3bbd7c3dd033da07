// Stage 1 on the GPU (the modern alternative to the seed's CPU stage): one thread per region
// runs the CPU builder's own code (accel/region_builder.h: corner rays or the conservative
// region beam, lattice snapping, union, capping) over the min-max octree, uploaded once per
// volume, and writes the flat layout of core/worklist.h on the device. A region's list is the
// CPU builder's list whenever it has at most kMaxOpenSpans disjoint spans before capping; beyond
// that the smallest gaps are merged early, which only adds samples (still conservative).
// The interface is free of CUDA headers (the api layer compiles it with the host compiler).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "accel/octree_view.h"
#include "accel/region_builder.h"
#include "accel/span_set.h"
#include "core/frame.h"
#include "core/worklist.h"
#include "volcast/error.h"

namespace volcast::cuda {

// The octree as src/accel/minmax_octree.h lays it out: a pyramid of x-fastest grids of
// {lo, hi} float pairs, level 0 the leaves, concatenated.
struct OctreeUpload {
  const float* nodes = nullptr;  // 2 floats per node
  std::size_t nodeCount = 0;
  int levels = 0;
  int leafSize = 8;
  core::Int3 dims;                       // volume dims
  std::vector<core::Int3> levelDims;     // levels entries
  std::vector<std::size_t> levelOffset;  // node index of each level's first node
};

// The opacity range table of src/accel/opacity_range_table.h: a prefix count of visible table
// entries (size + 1 entries) and what the lookup needs.
struct RangeTableUpload {
  std::vector<int32_t> prefix;
  int size = 0;
  int firstVisible = 0;
  core::Mode mode = core::Mode::Dvr;
  float windowLo = 0, windowInvWidth = 1, iso = 0;
  float eps = 1e-5f;  // ranges widened by it (accel::OpacityRangeTable::epsilon())
};
// The same visibility rule and widening as accel::OpacityRangeTable::build; valueMagnitude as
// there (MinMaxOctree::finiteMagnitude()).
inline RangeTableUpload makeRangeTable(const core::Vec4* table, int size,
                                       const core::MarchParams& m, float valueMagnitude = 1.0f) {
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

// The table's prefix form as the kernel reads it (thresholds off: any table), prefix pointing at
// a copy of t.prefix (on the device, or the host for tests).
inline accel::RangeTableView prefixView(const RangeTableUpload& t, const int32_t* prefix) {
  return accel::RangeTableView{prefix,     t.size,           t.firstVisible, t.mode,
                               t.windowLo, t.windowInvWidth, t.iso,          t.eps};
}

enum class GpuEssMode { Corners, Conservative };

struct GpuBuildResult {
  // Device pointers, valid until the next build or setOctree.
  const uint32_t* regionBegin = nullptr;  // regionCount + 1
  const core::RaySegment* segments = nullptr;
  int regionCount = 0;
  double ms = 0;  // CUDA events around the build kernels
  uint64_t segmentCount = 0;
  uint64_t rays = 0;                          // traversals
  double insideLength = 0, listedLength = 0;  // as WorklistBuildStats
  int maxSegmentsPerTile = 0;
};

class GpuWorklistBuilder {
 public:
  static constexpr int kMaxLevels = 12;  // traversal stack: 7 * (levels - 1) + 1 entries
  static constexpr int kMaxOpenSpans = 64;

  GpuWorklistBuilder();
  ~GpuWorklistBuilder();
  GpuWorklistBuilder(const GpuWorklistBuilder&) = delete;
  GpuWorklistBuilder& operator=(const GpuWorklistBuilder&) = delete;

  // Throws Error(Usage) for trees deeper than kMaxLevels (callers fall back to CPU stage 1).
  void setOctree(const OctreeUpload& tree);
  bool hasOctree() const noexcept;
  static bool supports(int levels) noexcept { return levels >= 1 && levels <= kMaxLevels; }

  // The whole frame's lists (every tile), built and synchronised; `stream` is a cudaStream_t
  // (null: the builder's own stream). maxSegmentsPerRegion in 1..kMaxSegmentsPerRegion.
  GpuBuildResult build(const core::FrameParams& frame, const RangeTableUpload& table,
                       GpuEssMode mode, int maxSegmentsPerRegion, void* stream = nullptr);

  // Host copies of the last build's lists (tests compare them with the CPU builder's).
  void download(std::vector<uint32_t>& regionBegin, std::vector<core::RaySegment>& segments) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One build thread's work, region r's list: the kernel's body (the CPU tests run it too).
VOLCAST_HD inline int gpuRegionList(const core::FrameParams& f, const accel::OctreeView& tree,
                                    const accel::RangeTableView& table, bool conservative, int cap,
                                    int r, core::RaySegment* out, accel::RegionTally& tally) {
  constexpr int kLevels = GpuWorklistBuilder::kMaxLevels;
  accel::SpanSet<GpuWorklistBuilder::kMaxOpenSpans> spans;
  const accel::TraceCorners<kLevels> corners{f, tree, table};
  return accel::buildRegionList<kLevels>(f, tree, table, conservative, cap, r, spans, corners, out,
                                         tally);
}

}  // namespace volcast::cuda
