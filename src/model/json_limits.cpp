#include "volcast/json_limits.h"

#include <algorithm>

#include "volcast/error.h"

namespace volcast {

int jsonNestingDepth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool inString = false, escaped = false;
  for (char ch : text) {
    if (inString) {
      if (escaped) {
        escaped = false;
      } else if (ch == '\\') {
        escaped = true;
      } else if (ch == '"') {
        inString = false;
      }
      continue;
    }
    if (ch == '"') {
      inString = true;
    } else if (ch == '[' || ch == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (ch == ']' || ch == '}') {
      --depth;  // unbalanced text is the parser's to report
    }
  }
  return deepest;
}

void checkJsonNesting(std::string_view text, const std::string& source, int maxDepth) {
  if (const int depth = jsonNestingDepth(text); depth > maxDepth) {
    throwBadInput(source, "JSON", "nesting at most " + std::to_string(maxDepth) + " levels deep",
                  std::to_string(depth) + " levels");
  }
}

}  // namespace volcast
