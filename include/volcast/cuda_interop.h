// Handing device memory to volcast from other CUDA code (e.g. CuPy or PyTorch arrays through
// __cuda_array_interface__): see Volume::wrapDevice for the voxels themselves.
#pragma once

#include <cstdint>

namespace volcast {

// Waits for a CUDA stream given as __cuda_array_interface__ gives it (1: the legacy default
// stream, 2: the per-thread default stream, else a cudaStream_t), so that device voxels written
// on it are complete before the renderer copies them. Throws Error(Runtime) without the CUDA
// backend or when CUDA fails.
void synchronizeCudaStream(std::uintptr_t stream);

}  // namespace volcast
