// Without FFmpeg at build time: movies say so (animate writes PNG sequences instead).
#ifndef VOLCAST_WITH_VIDEO
#include "volcast/error.h"
#include "volcast/video.h"

namespace volcast {

VideoSupport videoSupport() {
  return {};
}

struct VideoWriter::Impl {};

VideoWriter::VideoWriter(const std::string& path, int, int, const VideoOptions&) {
  throw Error(ErrorKind::Runtime,
              path +
                  ": MP4 output: volcast was built without FFmpeg (libavcodec-dev, "
                  "libavformat-dev, libswscale-dev): write a PNG sequence instead");
}

VideoWriter::~VideoWriter() = default;
void VideoWriter::write(const Image&) {}
void VideoWriter::finish() {}

const std::string& VideoWriter::encoder() const noexcept {
  static const std::string none;
  return none;
}

const std::string& VideoWriter::codec() const noexcept {
  return encoder();
}

int64_t VideoWriter::frames() const noexcept {
  return 0;
}

}  // namespace volcast
#endif
