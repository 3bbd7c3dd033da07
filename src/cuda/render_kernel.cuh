// Stage 2 on the GPU: one thread block per tile; the tile's work lists (and the TF table, when it
// is read from memory) preloaded into shared memory; per pixel the shared core's march loop
// (core::renderPixelFromSegments / renderPixelNoSkip) with a GPU Sampler and Classifier.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "core/frame.h"
#include "cuda/device_samplers.cuh"

namespace volcast::cuda {

// The frame's work lists on the device (core/worklist.h layout).
struct DeviceWorklist {
  const uint32_t* regionBegin = nullptr;
  const core::RaySegment* segments = nullptr;
  int firstRegion = 0;
  int sharedCapacity = 0;  // segments per tile that fit in shared memory
};

// The baked table in device memory, read in place (the strict path: core::TableClassifier).
struct GlobalTable {
  const core::Vec4* table = nullptr;
  int size = 0;
};

// The baked table in device memory, copied into shared memory by each block (the fast path).
struct SharedTable {
  const core::Vec4* table = nullptr;
  int size = 0;
};
constexpr int kMaxSharedTableEntries = 2048;  // 32 KiB; larger tables use the TF texture

// core::lookupTable's arithmetic on a table in shared memory, with 16-byte loads (core::Vec4 is
// only 4-byte aligned, so core's own lookup compiles to scalar generic loads).
struct SharedTableClassifier {
  const float4* table;
  int size;
  __device__ __forceinline__ core::Vec4 operator()(float s) const {
    const float x = core::clampf(s, 0.0f, 1.0f) * float(size - 1);
    int i = int(x);
    if (i > size - 2) i = size - 2;
    const float f = x - float(i);
    const float4 a = table[i], b = table[i + 1];
    return core::make4(core::lerpf(a.x, b.x, f), core::lerpf(a.y, b.y, f), core::lerpf(a.z, b.z, f),
                       core::lerpf(a.w, b.w, f));
  }
};

constexpr int kMaxBlockThreads = 512;

// Shared-memory layout: [table (float4)][regionBegin (rpt + 1, padded to even)][segments].
struct SharedLayout {
  int tableEntries;
  int beginEntries;
  int segmentEntries;
  VOLCAST_HDI int beginOffsetBytes() const { return tableEntries * 16; }
  VOLCAST_HDI int segmentOffsetBytes() const { return beginOffsetBytes() + beginEntries * 4; }
  VOLCAST_HDI int bytes() const { return segmentOffsetBytes() + segmentEntries * 8; }
};

VOLCAST_HDI int paddedBeginEntries(const core::TileGeometry& g) {
  return (g.regionsPerTile() + 1 + 1) & ~1;
}

// Threads are laid out region by region (k x k pixels each, row-major inside a region), so that a
// warp covers whole regions: 2 regions of 4 x 4 = an 8 x 4 pixel footprint for the default tile.
VOLCAST_HDI int blockThreadsFor(const core::TileGeometry& g) {
  const int t = g.regionsPerTile() * g.regionSize * g.regionSize;
  return (t + 31) & ~31;
}

// A thread's pixel: threads are laid out region by region inside the tile (region-major order,
// row-major inside a region). Inactive threads (past the tile's regions, the tile or the image)
// render nothing but take part in the warp's reductions.
struct TilePixel {
  int region;
  int x, y;
  bool active;
};

__device__ __forceinline__ TilePixel tilePixel(const core::TileGeometry& g, int tile, int thread) {
  const int kk = g.regionSize * g.regionSize;
  const int region = thread / kk, inRegion = thread % kk;
  const int px = (region % g.regionsX()) * g.regionSize + inRegion % g.regionSize;
  const int py = (region / g.regionsX()) * g.regionSize + inRegion / g.regionSize;
  const int x = (tile % g.tilesX()) * g.tileWidth + px;
  const int y = (tile / g.tilesX()) * g.tileHeight + py;
  const bool active = region < g.regionsPerTile() && px < g.tileWidth && py < g.tileHeight &&
                      x < g.imageWidth && y < g.imageHeight;
  return TilePixel{region, x, y, active};
}

__device__ __forceinline__ core::TableClassifier makeClassifier(const GlobalTable& in, float4*) {
  return core::TableClassifier{in.table, in.size};
}

__device__ __forceinline__ SharedTableClassifier makeClassifier(const SharedTable& in,
                                                                float4* smem) {
  const float4* src = reinterpret_cast<const float4*>(in.table);
  for (int i = threadIdx.x; i < in.size; i += blockDim.x)
    smem[i] = __ldg(src + i);
  return SharedTableClassifier{smem, in.size};
}

__device__ __forceinline__ TextureClassifier makeClassifier(const TextureClassifier& in, float4*) {
  return in;
}

template <class Sampler, class ClassifierInput, bool kWorklist, bool kCount>
__global__ void __launch_bounds__(kMaxBlockThreads)
    renderTilesKernel(const __grid_constant__ core::FrameParams f, const Sampler sampler,
                      const ClassifierInput classifierInput, const DeviceWorklist wl,
                      const SharedLayout layout, float4* __restrict__ out,
                      unsigned long long* __restrict__ counters, int firstTile) {
  extern __shared__ float4 smem[];
  const core::TileGeometry& g = f.tiles;
  const int tile = firstTile + int(blockIdx.x);
  const auto classify = makeClassifier(classifierInput, smem);

  const core::RaySegment* segs = nullptr;
  uint32_t* sBegin =
      reinterpret_cast<uint32_t*>(reinterpret_cast<char*>(smem) + layout.beginOffsetBytes());
  if constexpr (kWorklist) {
    const int rpt = g.regionsPerTile();
    const int r0 = tile * rpt - wl.firstRegion;
    const uint32_t b0 = __ldg(wl.regionBegin + r0);
    const uint32_t n = __ldg(wl.regionBegin + r0 + rpt) - b0;
    for (int i = threadIdx.x; i <= rpt; i += blockDim.x)
      sBegin[i] = __ldg(wl.regionBegin + r0 + i) - b0;
    if (n <= uint32_t(wl.sharedCapacity)) {
      core::RaySegment* sSeg = reinterpret_cast<core::RaySegment*>(reinterpret_cast<char*>(smem) +
                                                                   layout.segmentOffsetBytes());
      const uint2* src = reinterpret_cast<const uint2*>(wl.segments + b0);
      uint2* dst = reinterpret_cast<uint2*>(sSeg);
      for (uint32_t i = threadIdx.x; i < n; i += blockDim.x)
        dst[i] = __ldg(src + i);
      segs = sSeg;
    } else {
      segs = wl.segments + b0;  // too long for shared memory: read this tile's lists in place
    }
  }
  __syncthreads();

  const TilePixel p = tilePixel(g, tile, int(threadIdx.x));
  const int region = p.region, x = p.x, y = p.y;
  const bool active = p.active;

  unsigned samples = 0, fetches = 0;
  if (active) {
    core::Vec4 c;
    auto renderWith = [&](const auto& s) {
      if constexpr (kWorklist) {
        const uint32_t b = sBegin[region], e = sBegin[region + 1];
        return core::renderPixelFromSegments(s, classify, f, x, y, segs + b, int(e - b), &samples);
      } else {
        return core::renderPixelNoSkip(s, classify, f, x, y, &samples);
      }
    };
    if constexpr (kCount) {
      c = renderWith(CountingSampler<Sampler>{sampler, &fetches});
    } else {
      c = renderWith(sampler);
    }
    out[size_t(y) * g.imageWidth + x] = make_float4(c.x, c.y, c.z, c.w);
  }
  // One atomic per warp (the block is a whole number of warps and no thread has left).
  samples = __reduce_add_sync(0xffffffffu, samples);
  if constexpr (kCount) fetches = __reduce_add_sync(0xffffffffu, fetches);
  if ((threadIdx.x & 31) == 0) {
    atomicAdd(counters, (unsigned long long)samples);
    if constexpr (kCount) atomicAdd(counters + 1, (unsigned long long)fetches);
  }
}

}  // namespace volcast::cuda
