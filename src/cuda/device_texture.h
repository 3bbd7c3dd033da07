// RAII owners of CUDA arrays and texture objects, and the two textures the renderer reads:
// the volume (3D, hardware trilinear) and the baked transfer-function table (1D float4, linear).
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <utility>

#include "core/vec.h"
#include "cuda/cuda_check.h"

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

}  // namespace volcast::cuda
