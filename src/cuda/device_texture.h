// RAII owners of CUDA arrays and texture objects, and how the renderers' volume textures are made
// (3D, hardware trilinear, the voxels' channel format): the in-core volume's and the brick atlas.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <utility>

#include "core/vec.h"
#include "cuda/cuda_check.h"
#include "cuda/cuda_renderer.h"

namespace volcast::cuda {

class CudaArray {
 public:
  CudaArray() = default;
  CudaArray(const CudaArray&) = delete;
  CudaArray& operator=(const CudaArray&) = delete;
  CudaArray(CudaArray&& o) noexcept : a_(std::exchange(o.a_, nullptr)) {}
  CudaArray& operator=(CudaArray&& o) noexcept {
    if (this != &o) {
      reset();
      a_ = std::exchange(o.a_, nullptr);
    }
    return *this;
  }
  ~CudaArray() { reset(); }
  // Takes ownership of an array made by cudaMalloc3DArray / cudaMallocArray.
  static CudaArray adopt(cudaArray_t a) noexcept {
    CudaArray r;
    r.a_ = a;
    return r;
  }
  cudaArray_t get() const noexcept { return a_; }
  void reset() noexcept {
    if (a_) (void)cudaFreeArray(a_);
    a_ = nullptr;
  }

 private:
  cudaArray_t a_ = nullptr;
};

class TextureObject {
 public:
  TextureObject() = default;
  TextureObject(const TextureObject&) = delete;
  TextureObject& operator=(const TextureObject&) = delete;
  TextureObject(TextureObject&& o) noexcept : t_(std::exchange(o.t_, 0)) {}
  TextureObject& operator=(TextureObject&& o) noexcept {
    if (this != &o) {
      reset();
      t_ = std::exchange(o.t_, 0);
    }
    return *this;
  }
  ~TextureObject() { reset(); }
  static TextureObject create(const cudaResourceDesc& res, const cudaTextureDesc& tex) {
    TextureObject r;
    VOLCAST_CUDA_CHECK(cudaCreateTextureObject(&r.t_, &res, &tex, nullptr));
    return r;
  }
  cudaTextureObject_t get() const noexcept { return t_; }
  void reset() noexcept {
    if (t_) (void)cudaDestroyTextureObject(t_);
    t_ = 0;
  }

 private:
  cudaTextureObject_t t_ = 0;
};

// A resource description naming the whole array.
inline cudaResourceDesc arrayResource(cudaArray_t a) {
  cudaResourceDesc res{};
  res.resType = cudaResourceTypeArray;
  res.res.array.array = a;
  return res;
}

// The channel format a voxel type is stored with.
inline cudaChannelFormatDesc voxelChannel(VoxelKind k) {
  switch (k) {
    case VoxelKind::U8:
      return cudaCreateChannelDesc(8, 0, 0, 0, cudaChannelFormatKindUnsigned);
    case VoxelKind::U16:
      return cudaCreateChannelDesc(16, 0, 0, 0, cudaChannelFormatKindUnsigned);
    case VoxelKind::I16:
      return cudaCreateChannelDesc(16, 0, 0, 0, cudaChannelFormatKindSigned);
    case VoxelKind::F32:
      return cudaCreateChannelDesc(32, 0, 0, 0, cudaChannelFormatKindFloat);
  }
  return cudaCreateChannelDesc(8, 0, 0, 0, cudaChannelFormatKindUnsigned);
}

// A 3D texture over the array in unnormalised coordinates, clamped at the edges and filtered as
// asked. `normalised`: integers read as normalised floats (u8 / 255, u16 / 65535, i16 / 32767:
// the same "sample units" as the CPU's sampleScale); otherwise values are read as they are.
inline TextureObject makeVolumeTexture(cudaArray_t a, bool normalised,
                                       cudaTextureFilterMode filter = cudaFilterModeLinear) {
  cudaTextureDesc tex{};
  for (int i = 0; i < 3; ++i)
    tex.addressMode[i] = cudaAddressModeClamp;
  tex.filterMode = filter;
  tex.readMode = normalised ? cudaReadModeNormalizedFloat : cudaReadModeElementType;
  tex.normalizedCoords = 0;
  return TextureObject::create(arrayResource(a), tex);
}

// The volume texture of a voxel type: floats as they are, integers normalised.
inline TextureObject makeVoxelTexture(cudaArray_t a, VoxelKind k) {
  return makeVolumeTexture(a, k != VoxelKind::F32);
}

}  // namespace volcast::cuda
