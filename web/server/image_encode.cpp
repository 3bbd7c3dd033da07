#include "server/image_encode.h"

#include <png.h>
#include <turbojpeg.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "volcast/error.h"

namespace volcast::web {

namespace {
// Linear [0,1] -> sRGB byte, 4096 steps: finer than 8-bit sRGB needs near black.
const std::array<unsigned char, 4097>& srgbTable() {
  static const auto table = [] {
    std::array<unsigned char, 4097> t{};
    for (int i = 0; i <= 4096; ++i) {
      t[size_t(i)] = (unsigned char)std::lround(linearToSrgb(float(i) / 4096.0f) * 255.0f);
    }
    return t;
  }();
  return table;
}

void checkSize(const Rgb8& image, const char* what) {
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != size_t(image.width) * size_t(image.height) * 3) {
    throw Error(ErrorKind::Runtime, std::string(what) + ": image of " +
                                        std::to_string(image.width) + "x" +
                                        std::to_string(image.height) + " has " +
                                        std::to_string(image.pixels.size()) + " bytes");
  }
}
}  // namespace

Rgb8 toSrgb8(const Image& image) {
  Rgb8 out;
  out.width = image.width();
  out.height = image.height();
  const size_t n = size_t(out.width) * size_t(out.height);
  out.pixels.resize(n * 3);
  const auto& table = srgbTable();
  const float* src = image.data();
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = src[i * 4 + size_t(c)];
      // NaN compares false and lands on 0.
      const int q = v > 0.0f ? int(std::min(v, 1.0f) * 4096.0f + 0.5f) : 0;
      out.pixels[i * 3 + size_t(c)] = table[size_t(q)];
    }
  }
  return out;
}

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {
  if (!handle_) throw Error(ErrorKind::Runtime, "TurboJPEG: tjInitCompress failed");
}

JpegEncoder::~JpegEncoder() {
  tjDestroy(static_cast<tjhandle>(handle_));
}

std::vector<unsigned char> JpegEncoder::encode(const Rgb8& image, int quality) {
  checkSize(image, "JPEG");
  auto* h = static_cast<tjhandle>(handle_);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const int rc =
      tjCompress2(h, image.pixels.data(), image.width, 0, image.height, TJPF_RGB, &buffer, &size,
                  TJSAMP_420, std::clamp(quality, 1, 100), TJFLAG_FASTDCT);
  if (rc != 0) {
    const std::string why = tjGetErrorStr2(h);
    tjFree(buffer);
    throw Error(ErrorKind::Runtime, "TurboJPEG: " + why);
  }
  std::vector<unsigned char> out(buffer, buffer + size);
  tjFree(buffer);
  return out;
}

namespace {
struct PngSink {
  std::vector<unsigned char>* out;
  std::string error;
};
void pngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  sink->out->insert(sink->out->end(), data, data + length);
}
void pngFlush(png_structp) {}
[[noreturn]] void pngFail(png_structp png, png_const_charp message) {
  static_cast<PngSink*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}
}  // namespace

std::vector<unsigned char> encodePng(const Rgb8& image, int compressionLevel) {
  checkSize(image, "PNG");
  std::vector<unsigned char> out;
  PngSink sink{&out, {}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, pngFail, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Runtime, "PNG: libpng could not start");
  }
  std::vector<png_const_bytep> rows(size_t(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[size_t(y)] = image.pixels.data() + size_t(y) * size_t(image.width) * 3;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Runtime, "PNG: encoding failed: " + sink.error);
  }
  png_set_write_fn(png, &sink, pngWrite, pngFlush);
  png_set_compression_level(png, std::clamp(compressionLevel, 0, 9));
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace volcast::web
