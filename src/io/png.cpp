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

namespace {
// The rows as the PNG stores them: 8-bit sRGB (toSrgba8) or 16-bit linear, big-endian.
std::vector<unsigned char> pngRows(const Image& image, int bitDepth) {
  if (bitDepth == 8) return toSrgba8(image);
  std::vector<unsigned char> rows(image.floatCount() * 2);
  const float* p = image.data();
  for (size_t i = 0; i < image.floatCount(); i += 4) {
    const float a = p[i + 3];
    for (int c = 0; c < 4; ++c) {
      float v = p[i + c];
      if (c < 3) v = a > 0.0f ? v / a : 0.0f;  // premultiplied in memory, straight in the PNG
      const auto q = (unsigned)std::lround(std::fmin(std::fmax(v, 0.0f), 1.0f) * 65535.0f);
      rows[(i + c) * 2] = (unsigned char)(q >> 8);
      rows[(i + c) * 2 + 1] = (unsigned char)(q & 0xff);
    }
  }
  return rows;
}

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void noFlush(png_structp) {}
}  // namespace

std::vector<unsigned char> encodePng(const Image& image, int bitDepth, const std::string& what) {
  if (bitDepth != 8 && bitDepth != 16) {
    throw Error(ErrorKind::Usage,
                "PNG bit depth: expected 8 or 16, found " + std::to_string(bitDepth));
  }
  if (image.width() < 1 || image.height() < 1) {
    throw Error(ErrorKind::Usage, what + ": cannot write an empty image");
  }
  std::string err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngError, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Runtime, what + ": libpng could not start");
  }
  const int w = image.width(), h = image.height();
  const size_t rowBytes = size_t(w) * 4 * (bitDepth / 8);
  std::vector<unsigned char> rows = pngRows(image, bitDepth);
  std::vector<unsigned char> out;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Runtime, what + ": PNG write failed: " + err);
  }
  png_set_write_fn(png, &out, appendBytes, noFlush);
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
  return out;
}

void writePng(const std::string& path, const Image& image, int bitDepth) {
  AtomicOutput out(path);  // checks the path before the work
  const std::vector<unsigned char> bytes = encodePng(image, bitDepth, path);
  out.write(bytes.data(), bytes.size());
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
