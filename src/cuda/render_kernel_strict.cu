// Instantiations of the render kernel for the strict path: core::DenseGrid<T> reading linear
// device memory with float weights and the table from memory — the CPU reference's arithmetic.
// This file is compiled with --fmad=false (src/cuda/cuda_target.cmake) so that products and sums
// round as on the host, which does not contract them either.
#include <cstdint>

#include "cuda/render_launch.h"

namespace volcast::cuda {

namespace {

template <class T, bool kWorklist>
void launchOne(const core::FrameParams& f, const void* voxels, float scale, const GlobalTable& t,
               const RenderLaunch& l) {
  const core::DenseGrid<T> grid{static_cast<const T*>(voxels), f.dims, scale};
  renderTilesKernel<core::DenseGrid<T>, GlobalTable, kWorklist, false>
      <<<l.tileCount, l.blockThreads, size_t(l.layout.bytes()), l.stream>>>(
          f, grid, t, l.worklist, l.layout, l.out, l.counters, l.firstTile);
  VOLCAST_CUDA_CHECK_LAUNCH("renderTilesKernel<strict>");
}

template <class T>
void launchTyped(const core::FrameParams& f, const void* voxels, float scale, const GlobalTable& t,
                 const RenderLaunch& l) {
  l.useWorklist ? launchOne<T, true>(f, voxels, scale, t, l)
                : launchOne<T, false>(f, voxels, scale, t, l);
}

template <class T>
cudaFuncAttributes attributesOf(bool worklist) {
  cudaFuncAttributes a{};
  if (worklist) {
    VOLCAST_CUDA_CHECK(
        cudaFuncGetAttributes(&a, renderTilesKernel<core::DenseGrid<T>, GlobalTable, true, false>));
  } else {
    VOLCAST_CUDA_CHECK(cudaFuncGetAttributes(
        &a, renderTilesKernel<core::DenseGrid<T>, GlobalTable, false, false>));
  }
  return a;
}

}  // namespace

void launchStrictKernel(const core::FrameParams& f, VoxelKind type, const void* voxels, float scale,
                        const GlobalTable& table, const RenderLaunch& launch) {
  switch (type) {
    case VoxelKind::U8:
      return launchTyped<uint8_t>(f, voxels, scale, table, launch);
    case VoxelKind::U16:
      return launchTyped<uint16_t>(f, voxels, scale, table, launch);
    case VoxelKind::I16:
      return launchTyped<int16_t>(f, voxels, scale, table, launch);
    case VoxelKind::F32:
      return launchTyped<float>(f, voxels, scale, table, launch);
  }
}

cudaFuncAttributes strictKernelAttributes(VoxelKind type, bool worklist) {
  switch (type) {
    case VoxelKind::U8:
      return attributesOf<uint8_t>(worklist);
    case VoxelKind::U16:
      return attributesOf<uint16_t>(worklist);
    case VoxelKind::I16:
      return attributesOf<int16_t>(worklist);
    case VoxelKind::F32:
      return attributesOf<float>(worklist);
  }
  return {};
}

}  // namespace volcast::cuda
