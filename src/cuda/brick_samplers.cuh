// The bricked volume on the GPU as the shared march (core/brick_march.h) reads it: the pool is a
// 3D texture atlas of slots of S^3 texels (slot s at ((s % X), (s / X) % Y, s / (X * Y)) * S),
// the indirection table and the per-brick constants sit in device memory. A resident brick's
// sampler is the texture unit's trilinear filter at the sample's position relative to the
// brick, shifted into its slot.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "core/brick_layout.h"
#include "core/vec.h"

namespace volcast::cuda {

// One resident brick in the atlas. The position relative to the brick is formed first (exact:
// p and the brick's origin are close), then moved into the slot; it is clamped to the stored
// block so that a sample can never read a neighbouring slot (only rounding at a brick border,
// where the march's step position and the loop's may differ by an ulp, gets there).
struct BrickTextureSampler {
  cudaTextureObject_t tex = 0;
  core::Vec3 brickLo;    // global index of the brick's first cell
  core::Vec3 atlasLo;    // that cell's texel in the atlas, + 0.5 (texel centres sit at i + 0.5)
  float lo = 0, hi = 0;  // the stored block relative to brickLo: [-g, B + g]
  VOLCAST_HDI float sample(core::Vec3 p) const {
#ifdef __CUDA_ARCH__
    const float x = core::clampf(p.x - brickLo.x, lo, hi) + atlasLo.x;
    const float y = core::clampf(p.y - brickLo.y, lo, hi) + atlasLo.y;
    const float z = core::clampf(p.z - brickLo.z, lo, hi) + atlasLo.z;
    return tex3D<float>(tex, x, y, z);
#else
    (void)p;
    return 0.0f;
#endif
  }
};

struct TextureBrickPool {
  cudaTextureObject_t atlas = 0;
  const uint32_t* entries = nullptr;
  const float* constants = nullptr;
  core::BrickLayout layout;
  int slotsX = 1, slotsY = 1;

  __device__ __forceinline__ uint32_t entry(uint32_t brick) const { return __ldg(entries + brick); }
  __device__ __forceinline__ float constant(uint32_t brick) const {
    return __ldg(constants + brick);
  }
  __device__ __forceinline__ BrickTextureSampler sampler(uint32_t slot, core::Int3 b) const {
    const int s = layout.stored(), g = layout.apron;
    const int sx = int(slot % uint32_t(slotsX)),
              sy = int((slot / uint32_t(slotsX)) % uint32_t(slotsY));
    const int sz = int(slot / (uint32_t(slotsX) * uint32_t(slotsY)));
    const core::Int3 c = layout.cellOrigin(b);
    BrickTextureSampler r;
    r.tex = atlas;
    r.brickLo = core::make3(float(c.x), float(c.y), float(c.z));
    r.atlasLo =
        core::make3(float(sx * s + g) + 0.5f, float(sy * s + g) + 0.5f, float(sz * s + g) + 0.5f);
    r.lo = -float(g);
    r.hi = float(layout.side() + g);
    return r;
  }
};

}  // namespace volcast::cuda
