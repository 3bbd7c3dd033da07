// One table of names per enum serves both its toString and its parse function.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace volcast {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

// The first name listed for value (aliases may follow it), or unknown.
template <class E, std::size_t N>
constexpr std::string_view nameOf(const EnumName<E> (&table)[N], E value,
                                  std::string_view unknown = "?") noexcept {
  for (const EnumName<E>& row : table) {
    if (row.value == value) return row.name;
  }
  return unknown;
}

template <class E, std::size_t N>
constexpr std::optional<E> valueNamed(const EnumName<E> (&table)[N],
                                      std::string_view name) noexcept {
  for (const EnumName<E>& row : table) {
    if (row.name == name) return row.value;
  }
  return std::nullopt;
}

}  // namespace volcast
