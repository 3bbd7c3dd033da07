#include "io/stored_type.h"

#include <cmath>
#include <limits>

namespace volcast::io {

std::size_t storedSize(StoredType t) noexcept {
  switch (t) {
    case StoredType::I8:
    case StoredType::U8:
      return 1;
    case StoredType::I16:
    case StoredType::U16:
      return 2;
    case StoredType::I32:
    case StoredType::U32:
    case StoredType::F32:
      return 4;
    case StoredType::I64:
    case StoredType::U64:
    case StoredType::F64:
      return 8;
  }
  return 1;
}

std::string_view storedName(StoredType t) noexcept {
  switch (t) {
    case StoredType::I8:
      return "int8";
    case StoredType::U8:
      return "uint8";
    case StoredType::I16:
      return "int16";
    case StoredType::U16:
      return "uint16";
    case StoredType::I32:
      return "int32";
    case StoredType::U32:
      return "uint32";
    case StoredType::I64:
      return "int64";
    case StoredType::U64:
      return "uint64";
    case StoredType::F32:
      return "float32";
    case StoredType::F64:
      return "float64";
  }
  return "?";
}

bool isFloat(StoredType t) noexcept {
  return t == StoredType::F32 || t == StoredType::F64;
}

StoredType storedFromVoxel(VoxelType t) noexcept {
  switch (t) {
    case VoxelType::U8:
      return StoredType::U8;
    case VoxelType::U16:
      return StoredType::U16;
    case VoxelType::I16:
      return StoredType::I16;
    case VoxelType::F32:
      return StoredType::F32;
  }
  return StoredType::U8;
}

std::pair<double, double> storedLimits(StoredType t) noexcept {
  switch (t) {
    case StoredType::I8:
      return {-128, 127};
    case StoredType::U8:
      return {0, 255};
    case StoredType::I16:
      return {-32768, 32767};
    case StoredType::U16:
      return {0, 65535};
    case StoredType::I32:
      return {-2147483648.0, 2147483647.0};
    case StoredType::U32:
      return {0, 4294967295.0};
    case StoredType::I64:
      return {-9.2233720368547758e18, 9.2233720368547758e18};
    case StoredType::U64:
      return {0, 1.8446744073709552e19};
    case StoredType::F32:
    case StoredType::F64:
      return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  return {0, 0};
}

namespace {
bool isWhole(double v) {
  return std::isfinite(v) && v == std::floor(v);
}

std::optional<VoxelType> integerTypeHolding(double lo, double hi) {
  if (lo >= 0 && hi <= 255) return VoxelType::U8;
  if (lo >= 0 && hi <= 65535) return VoxelType::U16;
  if (lo >= -32768 && hi <= 32767) return VoxelType::I16;
  return std::nullopt;
}
}  // namespace

TypeChoice chooseVoxelType(StoredType stored, Scaling s,
                           std::optional<std::pair<double, double>> storedRange) {
  const std::string name(storedName(stored));
  if (isFloat(stored)) {
    if (stored == StoredType::F32) return {VoxelType::F32, ""};
    return {VoxelType::F32, "float64 voxels converted to f32 (the renderer's float type)"};
  }
  auto [lo, hi] = storedRange.value_or(storedLimits(stored));
  if (s.identity()) {
    switch (stored) {
      case StoredType::U8:
        return {VoxelType::U8, ""};
      case StoredType::U16:
        return {VoxelType::U16, ""};
      case StoredType::I16:
        return {VoxelType::I16, ""};
      case StoredType::I8:
        return {VoxelType::I16, "int8 voxels widened to i16 (exact)"};
      default:
        break;
    }
    if (storedRange) {
      if (const auto t = integerTypeHolding(lo, hi)) {
        return {*t, name + " voxels (range " + std::to_string((long long)lo) + ".." +
                        std::to_string((long long)hi) + ") stored as " + std::string(toString(*t)) +
                        " (exact)"};
      }
    }
    return {VoxelType::F32, name +
                                " voxels converted to f32, the renderer's nearest type (integers "
                                "beyond +-2^24 lose precision)"};
  }
  if (isWhole(s.slope) && isWhole(s.intercept)) {
    double a = lo * s.slope + s.intercept, b = hi * s.slope + s.intercept;
    if (a > b) std::swap(a, b);
    if (const auto t = integerTypeHolding(a, b)) return {*t, ""};
  }
  return {VoxelType::F32, "scaled values (slope " + std::to_string(s.slope) + ", intercept " +
                              std::to_string(s.intercept) + ") stored as f32"};
}

}  // namespace volcast::io
