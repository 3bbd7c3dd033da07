#include "io/stored_type.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <type_traits>

namespace volcast::io {

std::size_t storedSize(StoredType t) noexcept {
  return visitStoredType(t, [](auto v) { return sizeof v; });
}

std::string_view storedName(StoredType t) noexcept {
  // In the order of StoredType.
  constexpr std::string_view kNames[] = {"int8",   "uint8", "int16",  "uint16",  "int32",
                                         "uint32", "int64", "uint64", "float32", "float64"};
  const auto i = std::size_t(t);
  return i < std::size(kNames) ? kNames[i] : "?";
}

bool isFloat(StoredType t) noexcept {
  return t == StoredType::F32 || t == StoredType::F64;
}

StoredType storedFromVoxel(VoxelType t) noexcept {
  // In the order of VoxelType (core::kVoxelFormats).
  constexpr StoredType kStored[] = {StoredType::U8, StoredType::U16, StoredType::I16,
                                    StoredType::F32};
  const auto i = std::size_t(t);
  return i < std::size(kStored) ? kStored[i] : StoredType::U8;
}

std::pair<double, double> storedLimits(StoredType t) noexcept {
  return visitStoredType(t, [](auto v) -> std::pair<double, double> {
    using T = decltype(v);
    if constexpr (std::is_floating_point_v<T>) {
      return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    } else {
      return {double(std::numeric_limits<T>::lowest()), double(std::numeric_limits<T>::max())};
    }
  });
}

namespace {
bool isWhole(double v) {
  return std::isfinite(v) && v == std::floor(v);
}

// The Volume type whose values are exactly those of the stored type (u8, u16, i16), if any.
std::optional<VoxelType> voxelTypeStoring(StoredType stored) {
  for (VoxelType t : {VoxelType::U8, VoxelType::U16, VoxelType::I16}) {
    if (storedFromVoxel(t) == stored) return t;
  }
  return std::nullopt;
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
    if (stored == StoredType::I8) return {VoxelType::I16, "int8 voxels widened to i16 (exact)"};
    if (const auto t = voxelTypeStoring(stored)) return {*t, ""};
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
