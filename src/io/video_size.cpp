// The one rule on a movie's size, with or without FFmpeg: 4:2:0 chroma needs even sides.
#include "volcast/error.h"
#include "volcast/video.h"

namespace volcast {

void checkVideoSize(int width, int height, const std::string& flag) {
  if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0) {
    throw Error(ErrorKind::Usage, flag +
                                      ": expected an even width and height for MP4 (4:2:0 "
                                      "video), found " +
                                      std::to_string(width) + "x" + std::to_string(height));
  }
}

}  // namespace volcast
