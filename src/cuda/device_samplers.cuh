// The Sampler and Classifier types the shared core is templated on, for the GPU:
// TextureSampler reads the volume's 3D texture with hardware trilinear filtering,
// TextureClassifier the TF's 1D float4 texture. core::DenseGrid (global memory, float weights)
// and core::TableClassifier serve the strict path unchanged.
#pragma once

#include <cuda_runtime.h>

#include "core/vec.h"

namespace volcast::cuda {

// Index space has voxel centres at integer coordinates; the texture unit samples texel i at
// coordinate i + 0.5 (unnormalised coordinates), so every lookup adds half a texel. Clamp
// addressing repeats the edge voxel, as DenseGrid::fetch does.
struct TextureSampler {
  cudaTextureObject_t tex = 0;
  VOLCAST_HDI float sample(core::Vec3 p) const {
#ifdef __CUDA_ARCH__
    return tex3D<float>(tex, p.x + 0.5f, p.y + 0.5f, p.z + 0.5f);
#else
    (void)p;
    return 0.0f;
#endif
  }
};

// Entry i of an n-entry table sits at s = i / (n - 1): texel coordinate s * (n - 1) + 0.5.
struct TextureClassifier {
  cudaTextureObject_t tex = 0;
  float scale = 1.0f;  // n - 1
  VOLCAST_HDI core::Vec4 operator()(float s) const {
#ifdef __CUDA_ARCH__
    const float4 v = tex1D<float4>(tex, core::clampf(s, 0.0f, 1.0f) * scale + 0.5f);
    return core::make4(v.x, v.y, v.z, v.w);
#else
    (void)s;
    return core::Vec4{};
#endif
  }
};

// Counts every fetch of the wrapped sampler (benchmarks measure the texture work per frame).
template <class Sampler>
struct CountingSampler {
  Sampler inner;
  unsigned* count;
  VOLCAST_HDI float sample(core::Vec3 p) const {
    ++*count;
    return inner.sample(p);
  }
};

}  // namespace volcast::cuda
