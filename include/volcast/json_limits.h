// Bounds on JSON from outside (TF files, raw sidecars, vtk.js index.json, viewer messages):
// nesting is checked by a scan before any parser sees the text, so 100 000 levels of '[' are
// one BadInput message instead of a parser or destructor recursing through the stack.
#pragma once

#include <string>
#include <string_view>

namespace volcast {

constexpr int kMaxJsonDepth = 64;  // volcast's own documents nest at most 4 deep

// Depth of [ and { nesting outside strings (for a caller with its own limit and message).
int jsonNestingDepth(std::string_view text);

// BadInput "source: JSON: expected nesting at most 64 levels deep, found 65 at byte N".
void checkJsonNesting(std::string_view text, const std::string& source,
                      int maxDepth = kMaxJsonDepth);

}  // namespace volcast
