// One render pass over the bricked volume: one thread block per tile and the pixel layout of the
// in-core kernel (render_kernel.cuh), the TF table in shared memory (or read in place), per pixel
// core::renderPixelBrickedPass resuming the ray from its saved state. A finished ray writes its
// pixel; a suspended one saves its state and flags the brick it waits for.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "core/brick_march.h"
#include "cuda/brick_samplers.cuh"
#include "cuda/cuda_check.h"
#include "cuda/cuda_renderer.h"
#include "cuda/render_kernel.cuh"

namespace volcast::cuda {

struct BrickPassArgs {
  int tileCount = 0;
  int blockThreads = 0;
  int sharedBytes = 0;
  bool useWorklist = false;
  DeviceWorklist worklist;
  core::RayState* states = nullptr;
  float4* out = nullptr;
  uint8_t* requested = nullptr;            // per brick
  unsigned long long* counters = nullptr;  // [unfinished rays of this pass, samples of the frame]
  int firstPass = 0;
  cudaStream_t stream = nullptr;
};

template <class Pool, class ClassifierInput, bool kWorklist>
__global__ void __launch_bounds__(kMaxBlockThreads)
    brickPassKernel(const __grid_constant__ core::FrameParams f, const Pool pool,
                    const ClassifierInput classifierInput, const DeviceWorklist wl,
                    core::RayState* __restrict__ states, float4* __restrict__ out,
                    uint8_t* __restrict__ requested, unsigned long long* __restrict__ counters,
                    int firstPass) {
  extern __shared__ float4 smem[];
  const auto classify = makeClassifier(classifierInput, smem);
  __syncthreads();
  const core::TileGeometry& g = f.tiles;
  const TilePixel p = tilePixel(g, int(blockIdx.x), int(threadIdx.x));
  const int x = p.x, y = p.y;
  const bool active = p.active;
  unsigned unfinished = 0, samples = 0;
  if (active) {
    const size_t pix = size_t(y) * size_t(g.imageWidth) + size_t(x);
    core::RayState st = firstPass ? core::RayState{} : states[pix];
    if (!st.done) {
      const core::RaySegment* segs = nullptr;
      int count = 0;
      if constexpr (kWorklist) {
        const int r = g.regionOf(x, y) - wl.firstRegion;
        const uint32_t b = __ldg(wl.regionBegin + r), e = __ldg(wl.regionBegin + r + 1);
        segs = wl.segments + b;
        count = int(e - b);
      }
      uint32_t blocked = 0;
      if (core::renderPixelBrickedPass(pool, classify, f, x, y, segs, count, st, &blocked)) {
        const core::Vec4 c = core::finishRay(classify, f.march, st, f.background);
        out[pix] = make_float4(c.x, c.y, c.z, c.w);
        samples = st.samples;
      } else {
        requested[blocked] = 1;
        unfinished = 1;
      }
      states[pix] = st;
    }
  }
  unfinished = __reduce_add_sync(0xffffffffu, unfinished);
  samples = __reduce_add_sync(0xffffffffu, samples);
  if ((threadIdx.x & 31) == 0) {
    if (unfinished) atomicAdd(counters, (unsigned long long)unfinished);
    if (samples) atomicAdd(counters + 1, (unsigned long long)samples);
  }
}

// Launchers, one translation unit per path (the strict one without FMA contraction).
void launchBrickPassTexture(const core::FrameParams& f, const TextureBrickPool& pool,
                            const SharedTable& shared, const GlobalTable& global, bool useShared,
                            const BrickPassArgs& args);
void launchBrickPassStrict(const core::FrameParams& f, VoxelKind type, const void* voxels,
                           const uint32_t* entries, const float* constants,
                           const core::BrickLayout& layout, float scale, const GlobalTable& table,
                           const BrickPassArgs& args);

}  // namespace volcast::cuda
