// Stage 1 on the GPU: one thread per region runs accel/region_builder.h (the CPU builder's
// code, host + device), then a scan and a compaction give the flat layout. Compiled without FMA
// contraction (src/cuda/cuda_target.cmake) so that it rounds as the host builder does.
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

using accel::NodeRange;
using accel::OctreeView;
using accel::RangeTableView;
constexpr int kBuildThreads = 128;
static_assert(GpuWorklistBuilder::kMaxLevels <= accel::kOctreeMaxLevels);

__device__ double warpSum(double v) {
  for (int o = 16; o > 0; o >>= 1)
    v += __shfl_down_sync(0xffffffffu, v, o);
  return v;
}

// One thread per region: its list into scratch[r * cap ...], its length into counts[r].
__global__ void __launch_bounds__(kBuildThreads)
    buildRegionsKernel(const __grid_constant__ core::FrameParams f,
                       const __grid_constant__ OctreeView tree, const RangeTableView table,
                       int conservative, int cap, int regionCount, core::RaySegment* scratch,
                       uint32_t* counts, double* coverage) {
  // coverage: [inside, listed, traced regions], summed per warp (the block is whole warps)
  const int r = int(blockIdx.x) * blockDim.x + int(threadIdx.x);
  accel::RegionTally tally;
  if (r < regionCount) {
    const int n = gpuRegionList(f, tree, table, conservative != 0, cap, r,
                                scratch + size_t(r) * size_t(cap), tally);
    counts[r] = uint32_t(n);
  }
  const double inside = warpSum(tally.inside);
  const double listed = warpSum(tally.listed);
  const double traced = warpSum(double(tally.regions));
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

struct GpuWorklistBuilder::Impl {
  OctreeView tree;
  DeviceBuffer<NodeRange> nodes;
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
  m.tree = OctreeView{};
  m.nodes.upload(reinterpret_cast<const NodeRange*>(t.nodes), t.nodeCount, m.stream.get());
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
  const RangeTableView dt = prefixView(table, m.prefix.get());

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
