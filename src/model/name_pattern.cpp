#include "volcast/name_pattern.h"

#include <cctype>
#include <cstddef>

namespace volcast {

bool formatsOneValue(std::string_view p, bool (*accept)(std::string_view conversion)) {
  int conversions = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] != '%') continue;
    if (i + 1 < p.size() && p[i + 1] == '%') {
      ++i;
      continue;
    }
    // Flags, width and precision run up to the conversion letter.
    std::size_t j = i + 1;
    while (j < p.size() && !std::isalpha((unsigned char)p[j]))
      ++j;
    if (j >= p.size() || !accept(p.substr(i + 1, j - i))) return false;
    ++conversions;
    i = j;
  }
  return conversions == 1;
}

}  // namespace volcast
