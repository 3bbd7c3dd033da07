// File-name patterns with one printf integer conversion (frames_%04d.png, slice%03d.raw): the
// readers and the CLI accept different conversions but walk the pattern the same way.
#pragma once

#include <string_view>

namespace volcast {

// Whether pattern formats exactly one value and every conversion in it is one that accept allows
// (%% is a literal percent sign). accept sees the conversion's text after the '%': its flags and
// width, then the letter ("04d").
bool formatsOneValue(std::string_view pattern, bool (*accept)(std::string_view conversion));

}  // namespace volcast
