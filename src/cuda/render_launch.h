// Host-side launchers of the render kernel instantiations (one translation unit per path, so the
// strict path can be compiled without FMA contraction, like the CPU reference).
#pragma once

#include <cuda_runtime.h>

#include "cuda/cuda_check.h"
#include "cuda/cuda_renderer.h"
#include "cuda/render_kernel.cuh"

namespace volcast::cuda {

struct RenderLaunch {
  int firstTile = 0;
  int tileCount = 0;
  int blockThreads = 0;
  SharedLayout layout{0, 0, 0};
  bool useWorklist = false;
  DeviceWorklist worklist;
  float4* out = nullptr;
  unsigned long long* counters = nullptr;  // [samples, fetches]
  cudaStream_t stream = nullptr;
};

// The threads per block the frame's tiles need; Error(Usage) beyond kMaxBlockThreads.
int checkedBlockThreads(const core::TileGeometry& g);

// The fast path: the volume's 3D texture; the table from shared memory or its 1D texture.
// tablePath Shared needs table.size <= kMaxSharedTableEntries and launch.layout sized for it.
void launchTextureKernel(const core::FrameParams& f, TextureSampler sampler, TablePath tablePath,
                         const SharedTable& table, TextureClassifier tableTexture,
                         bool countFetches, const RenderLaunch& launch);
cudaFuncAttributes textureKernelAttributes(TablePath tablePath, bool worklist, bool countFetches);

// The strict path: core::DenseGrid on linear device memory, the table from memory.
void launchStrictKernel(const core::FrameParams& f, VoxelKind type, const void* voxels, float scale,
                        const GlobalTable& table, const RenderLaunch& launch);
cudaFuncAttributes strictKernelAttributes(VoxelKind type, bool worklist);

}  // namespace volcast::cuda
