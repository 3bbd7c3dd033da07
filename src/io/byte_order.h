// Byte swapping for big-endian files on this little-endian host.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace volcast::io {

inline void swapToNative(std::byte* data, uint64_t count, std::size_t size) {
  if (size == 1) return;
  for (uint64_t i = 0; i < count; ++i)
    std::reverse(data + i * size, data + (i + 1) * size);
}

}  // namespace volcast::io
