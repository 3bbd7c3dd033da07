// The one switch over VoxelType for code that instantiates a template per voxel type.
#pragma once

#include <cstdint>

#include "volcast/volume.h"

namespace volcast {

// Calls f with a value-initialised voxel of t's C++ type (uint8_t{}, uint16_t{}, int16_t{} or
// float{}) and returns what f returns; the template is written once and chosen at run time.
template <class F>
decltype(auto) visitVoxelType(VoxelType t, F&& f) {
  switch (t) {
    case VoxelType::U16:
      return f(uint16_t{});
    case VoxelType::I16:
      return f(int16_t{});
    case VoxelType::F32:
      return f(float{});
    case VoxelType::U8:
      break;
  }
  return f(uint8_t{});
}

}  // namespace volcast
