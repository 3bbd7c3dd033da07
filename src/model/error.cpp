#include "volcast/error.h"

namespace volcast {

void throwBadInput(const std::string& file, const std::string& field, const std::string& expected,
                   const std::string& found) {
  throw Error(ErrorKind::BadInput,
              file + ": " + field + ": expected " + expected + ", found " + found);
}

int exitCodeFor(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::Usage:
      return 1;
    case ErrorKind::BadInput:
      return 2;
    case ErrorKind::Runtime:
      return 3;
  }
  return 3;
}

}  // namespace volcast
