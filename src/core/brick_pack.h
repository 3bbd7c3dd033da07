// Packing one brick (with its apron) out of an x-fastest volume into S^3 contiguous voxels,
// clamped to the volume as DenseGrid::fetch clamps. Host only: the CPU reference pool and the
// GPU's pinned staging buffers are filled with it. Rows that lie inside the volume are one
// memcpy each; only the bricks on the volume's faces take the per-voxel clamped path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/brick_layout.h"
#include "core/sampling.h"

namespace volcast::core {

inline void packBrick(const std::byte* volume, std::size_t voxelBytes, const BrickLayout& l,
                      uint32_t brick, std::byte* out) {
  const Int3 b = l.brickCoord(brick);
  const Int3 lo = l.storedOrigin(b);
  const int s = l.stored();
  const Int3 n = l.dims;
  const std::size_t rowBytes = std::size_t(s) * voxelBytes;
  const bool rowInside = lo.x >= 0 && lo.x + s - 1 <= n.x - 1;
  for (int z = 0; z < s; ++z) {
    const int gz = clampi(lo.z + z, 0, n.z - 1);
    for (int y = 0; y < s; ++y) {
      const int gy = clampi(lo.y + y, 0, n.y - 1);
      const std::byte* row = volume + ((int64_t(gz) * n.y + gy) * int64_t(n.x)) * voxelBytes;
      std::byte* dst = out + (std::size_t(z) * s + y) * rowBytes;
      if (rowInside) {
        std::memcpy(dst, row + std::size_t(lo.x) * voxelBytes, rowBytes);
      } else {
        for (int x = 0; x < s; ++x) {
          const int gx = clampi(lo.x + x, 0, n.x - 1);
          std::memcpy(dst + std::size_t(x) * voxelBytes, row + std::size_t(gx) * voxelBytes,
                      voxelBytes);
        }
      }
    }
  }
}

}  // namespace volcast::core
