// Voxel types as files store them, and the Volume type each becomes. The renderer supports
// u8/u16/i16/f32; int8 widens exactly to i16, wider integers and float64 become f32 (noted).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "volcast/volume.h"

namespace volcast::io {

enum class StoredType { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

// The C++ element type of each StoredType, in the enum's order.
using StoredElements = std::tuple<int8_t, uint8_t, int16_t, uint16_t, int32_t, uint32_t, int64_t,
                                  uint64_t, float, double>;

namespace detail {
template <class F, class... Ts>
decltype(auto) visitElement(std::size_t index, F& f, std::tuple<Ts...>*) {
  using R = decltype(f(std::tuple_element_t<0, std::tuple<Ts...>>{}));
  R (*const calls[])(F&) = {[](F& g) -> R { return g(Ts{}); }...};
  return calls[index < sizeof...(Ts) ? index : 0](f);
}
}  // namespace detail

// Calls f with a value-initialised element of t's C++ type (int8_t{} .. double{}) and returns what
// f returns: the one dispatch for code that instantiates a template per stored type.
template <class F>
decltype(auto) visitStoredType(StoredType t, F&& f) {
  return detail::visitElement(std::size_t(t), f, static_cast<StoredElements*>(nullptr));
}

std::size_t storedSize(StoredType t) noexcept;
std::string_view storedName(StoredType t) noexcept;  // "int8", "uint16", "float64", ...
bool isFloat(StoredType t) noexcept;
StoredType storedFromVoxel(VoxelType t) noexcept;
// The full value range of a stored type (for choosing an exact output type).
std::pair<double, double> storedLimits(StoredType t) noexcept;

// value = stored * slope + intercept (NIfTI scl_*, DICOM Rescale*).
struct Scaling {
  double slope = 1, intercept = 0;
  bool identity() const noexcept { return slope == 1 && intercept == 0; }
};

struct TypeChoice {
  VoxelType type;
  std::string note;  // non-empty when the conversion is worth telling the user
};

// The Volume type for stored values after scaling. storedRange narrows the stored limits (e.g.
// DICOM BitsStored 12 -> 0..4095) so that exact integer results keep an integer type.
TypeChoice chooseVoxelType(StoredType stored, Scaling scaling,
                           std::optional<std::pair<double, double>> storedRange = std::nullopt);

}  // namespace volcast::io
