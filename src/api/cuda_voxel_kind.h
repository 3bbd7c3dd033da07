// The CUDA backends' one mapping from the public voxel type to the device's texture kind.
#pragma once

#include "cuda/cuda_renderer.h"
#include "volcast/volume.h"

namespace volcast {

inline cuda::VoxelKind cudaVoxelKind(VoxelType t) {
  switch (t) {
    case VoxelType::U8:
      return cuda::VoxelKind::U8;
    case VoxelType::U16:
      return cuda::VoxelKind::U16;
    case VoxelType::I16:
      return cuda::VoxelKind::I16;
    case VoxelType::F32:
      return cuda::VoxelKind::F32;
  }
  return cuda::VoxelKind::U8;
}

}  // namespace volcast
