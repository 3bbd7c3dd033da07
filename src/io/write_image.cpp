// Render output by extension: OpenEXR for .exr, PNG for .png, nothing else.
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/output_file.h"

namespace volcast {

ImageFormat imageFormatFor(const std::string& path, const std::string& flag) {
  if (path.empty()) throw Error(ErrorKind::Usage, flag + ": expected an image path, found ''");
  const std::string ext = outputExtension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") {
    if (!exrAvailable()) {
      throw Error(ErrorKind::Runtime,
                  flag + ": " + path + ": OpenEXR output: volcast was built without OpenEXR");
    }
    return ImageFormat::Exr;
  }
  throw Error(ErrorKind::Usage, flag +
                                    ": expected a .png or .exr path (the format is chosen by "
                                    "the extension), found '" +
                                    path + "'");
}

void writeImage(const std::string& path, const Image& image, int bitDepth) {
  if (imageFormatFor(path, "output") == ImageFormat::Exr) {
    writeExr(path, image, bitDepth == 16);
    return;
  }
  writePng(path, image, bitDepth);
}

}  // namespace volcast
