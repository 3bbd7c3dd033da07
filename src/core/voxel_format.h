// The renderer's four voxel formats, one row each, so that the model (VoxelType) and the CUDA
// layer (cuda::VoxelKind, which sees no public header) read sizes, names and scales from one place.
#pragma once

#include <cstddef>

namespace volcast::core {

struct VoxelFormat {
  std::size_t bytes;
  const char* name;
  float scale;  // stored value -> [0, 1] ([-1, 1] for i16) as the samplers normalise it
};

// In the order of VoxelType and cuda::VoxelKind (U8, U16, I16, F32): both index it.
inline constexpr VoxelFormat kVoxelFormats[] = {{1, "u8", 1.0f / 255.0f},
                                                {2, "u16", 1.0f / 65535.0f},
                                                {2, "i16", 1.0f / 32767.0f},
                                                {4, "f32", 1.0f}};

// A value outside the enum gets one byte, the name "?" and scale 1.
template <class E>
constexpr VoxelFormat voxelFormat(E type) noexcept {
  const auto i = std::size_t(type);
  return i < sizeof kVoxelFormats / sizeof kVoxelFormats[0] ? kVoxelFormats[i]
                                                            : VoxelFormat{1, "?", 1.0f};
}

}  // namespace volcast::core
