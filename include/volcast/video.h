// Movies: MP4 through FFmpeg's libavcodec/libavformat/libswscale (Debian's -dev packages), H.264
// (libx264) when the library has it, else MPEG-4 Part 2 with a note. Optional: without FFmpeg at
// build time videoSupport().available is false and VideoWriter throws a Runtime error.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "volcast/image.h"

namespace volcast {

struct VideoSupport {
  bool available = false;  // built with FFmpeg
  std::string encoder;     // what VideoWriter uses: "libx264", or "mpeg4" without H.264
  std::string codec;       // "H.264", "MPEG-4 Part 2"
  std::string library;     // "libavcodec 59.37.100"
};
VideoSupport videoSupport();

struct VideoOptions {
  double fps = 24;  // frames per second, 1/1000 to 1000 (stored as a rational: 29.97 = 30000/1001)
  int crf = 16;     // H.264 constant rate factor, 0 (lossless) to 51: 16 keeps frames >= 40 dB
  // libavcodec's encoder by name; empty: H.264 when the library has it, else MPEG-4 Part 2.
  std::string encoder;
};

// Writes frames to an MP4 file atomically (volcast/output_file.h: a temporary file beside the
// target, renamed by finish(); removed when finish() is never reached). Frames are the PNG's
// 8-bit sRGB image composited over black (alpha is dropped), as 4:2:0 BT.709 video.
class VideoWriter {
 public:
  // Width and height must be even (4:2:0 chroma): a Usage error otherwise.
  VideoWriter(const std::string& path, int width, int height, const VideoOptions& options = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const Image& frame);  // the size given to the constructor
  void finish();                   // flushes the encoder, writes the trailer, renames the file
  const std::string& encoder() const noexcept;  // "libx264", "mpeg4", ...
  const std::string& codec() const noexcept;    // "H.264", "MPEG-4 Part 2"
  int64_t frames() const noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Even sides for 4:2:0 video: Usage error naming the flag otherwise.
void checkVideoSize(int width, int height, const std::string& flag);

}  // namespace volcast
