// Instantiations of the bricked pass kernel for the strict path: the pool in linear memory read
// by core::BrickGrid (DenseGrid's float arithmetic), the table read in place, compiled without
// FMA contraction like the in-core strict kernel, so its images are the CPU reference's.
#include "cuda/brick_kernel.cuh"

namespace volcast::cuda {

namespace {

template <class T, bool kWorklist>
void launchOne(const core::FrameParams& f, const core::LinearBrickPool<T>& pool,
               const GlobalTable& table, const BrickPassArgs& a) {
  brickPassKernel<core::LinearBrickPool<T>, GlobalTable, kWorklist>
      <<<a.tileCount, a.blockThreads, size_t(a.sharedBytes), a.stream>>>(
          f, pool, table, a.worklist, a.states, a.out, a.requested, a.counters, a.firstPass);
  VOLCAST_CUDA_CHECK_LAUNCH("brickPassKernel<strict>");
}

template <class T>
void launchTyped(const core::FrameParams& f, const void* voxels, const uint32_t* entries,
                 const float* constants, const core::BrickLayout& layout, float scale,
                 const GlobalTable& table, const BrickPassArgs& a) {
  core::LinearBrickPool<T> pool;
  pool.voxels = static_cast<const T*>(voxels);
  pool.entries = entries;
  pool.constants = constants;
  pool.layout = layout;
  pool.scale = scale;
  a.useWorklist ? launchOne<T, true>(f, pool, table, a) : launchOne<T, false>(f, pool, table, a);
}

}  // namespace

void launchBrickPassStrict(const core::FrameParams& f, VoxelKind type, const void* voxels,
                           const uint32_t* entries, const float* constants,
                           const core::BrickLayout& layout, float scale, const GlobalTable& table,
                           const BrickPassArgs& args) {
  if (args.tileCount <= 0) return;
  switch (type) {
    case VoxelKind::U8:
      return launchTyped<uint8_t>(f, voxels, entries, constants, layout, scale, table, args);
    case VoxelKind::U16:
      return launchTyped<uint16_t>(f, voxels, entries, constants, layout, scale, table, args);
    case VoxelKind::I16:
      return launchTyped<int16_t>(f, voxels, entries, constants, layout, scale, table, args);
    case VoxelKind::F32:
      return launchTyped<float>(f, voxels, entries, constants, layout, scale, table, args);
  }
}

}  // namespace volcast::cuda
