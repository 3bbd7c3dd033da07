// Rendered frames to bytes for the wire: JPEG (TurboJPEG) while the view moves, lossless PNG
// (libpng) when it rests. Both take 8-bit sRGB RGB, the same encoding `volcast render` writes.
#pragma once

#include <memory>
#include <vector>

#include "volcast/image.h"

namespace volcast::web {

struct Rgb8 {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;  // width * height * 3, row 0 at the top
};

// Linear premultiplied RGBA over black to sRGB RGB (the page's background is black too).
Rgb8 toSrgb8(const Image& image);

class JpegEncoder {
 public:
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;
  // quality 1..100; 4:2:0 chroma.
  std::vector<unsigned char> encode(const Rgb8& image, int quality = 85);

 private:
  void* handle_ = nullptr;
};

// compressionLevel 0..9 (zlib); frames favour speed.
std::vector<unsigned char> encodePng(const Rgb8& image, int compressionLevel = 1);

}  // namespace volcast::web
