// Without OpenEXR at build time: EXR output says so instead of failing later.
#ifndef VOLCAST_WITH_EXR
#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {

bool exrAvailable() noexcept {
  return false;
}

void writeExr(const std::string& path, const Image&, bool) {
  throw Error(ErrorKind::Runtime,
              path + ": OpenEXR output: volcast was built without OpenEXR (libopenexr-dev)");
}

Image readExr(const std::string& path) {
  throw Error(ErrorKind::Runtime,
              path + ": OpenEXR input: volcast was built without OpenEXR (libopenexr-dev)");
}

}  // namespace volcast
#endif
