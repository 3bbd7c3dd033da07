// Render output by extension: OpenEXR for .exr, PNG otherwise.
#include <algorithm>
#include <filesystem>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {

void writeImage(const std::string& path, const Image& image, int bitDepth) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".exr") {
    writeExr(path, image, bitDepth == 16);
    return;
  }
  writePng(path, image, bitDepth);
}

}  // namespace volcast
