// PNG output through libpng: 8-bit sRGB or 16-bit linear RGBA.
#include <png.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/output_file.h"

namespace volcast {

namespace {
[[noreturn]] void pngError(png_structp png, png_const_charp msg) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  *what = msg;
  png_longjmp(png, 1);
}
}  // namespace

void writePng(const std::string& path, const Image& image, int bitDepth) {
  if (bitDepth != 8 && bitDepth != 16) {
    throw Error(ErrorKind::Usage,
                "PNG bit depth: expected 8 or 16, found " + std::to_string(bitDepth));
  }
  if (image.width() < 1 || image.height() < 1) {
    throw Error(ErrorKind::Usage, path + ": cannot write an empty image");
  }
  AtomicOutput out(path);
  std::string err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngError, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Runtime, path + ": libpng could not start");
  }
  const int w = image.width(), h = image.height();
  const size_t rowBytes = size_t(w) * 4 * (bitDepth / 8);
  std::vector<unsigned char> rows(rowBytes * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto px = image.at(x, y);
      for (int c = 0; c < 4; ++c) {
        float v = px[c];
        const float a = px[3];
        // Colour is premultiplied in memory; PNG stores straight alpha.
        if (c < 3) v = a > 0.0f ? v / a : 0.0f;
        if (bitDepth == 8) {
          if (c < 3) v = linearToSrgb(v);
          rows[y * rowBytes + x * 4 + c] =
              (unsigned char)std::lround(std::fmin(std::fmax(v, 0.0f), 1.0f) * 255.0f);
        } else {
          const auto q = (unsigned)std::lround(std::fmin(std::fmax(v, 0.0f), 1.0f) * 65535.0f);
          rows[y * rowBytes + x * 8 + c * 2] = (unsigned char)(q >> 8);  // PNG is big-endian
          rows[y * rowBytes + x * 8 + c * 2 + 1] = (unsigned char)(q & 0xff);
        }
      }
    }
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Runtime, path + ": PNG write failed: " + err);
  }
  png_init_io(png, out.stream());
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), bitDepth, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (bitDepth == 8)
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  else
    png_set_gAMA(png, info, 1.0);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y)
    png_write_row(png, &rows[y * rowBytes]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  out.commit();
}

Image readPng(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) {
    throwBadInput(path, "PNG", "a readable PNG image", img.message);
  }
  img.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> buf(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr)) {
    png_image_free(&img);
    throwBadInput(path, "PNG data", "a decodable PNG image", img.message);
  }
  Image out(int(img.width), int(img.height));
  float* d = out.data();
  for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
    const float a = buf[i * 4 + 3] / 255.0f;
    for (int c = 0; c < 3; ++c)
      d[i * 4 + c] = srgbToLinear(buf[i * 4 + c] / 255.0f) * a;
    d[i * 4 + 3] = a;
  }
  return out;
}

}  // namespace volcast
