// PNG in memory (encodePng, for Jupyter) is the file writePng writes, and its 8-bit pixels are
// toSrgba8's: straight alpha, sRGB-encoded, read back by readPng within one code.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {
namespace {

Image gradient() {
  Image im(7, 3);
  for (int i = 0; i < 21; ++i) {
    const float a = float(i) / 20.0f;  // premultiplied: colour <= alpha
    float* p = im.data() + i * 4;
    p[0] = 0.5f * a, p[1] = 0.25f * a, p[2] = a, p[3] = a;
  }
  return im;
}

TEST(PngMemory, EncodeEqualsTheWrittenFile) {
  const Image im = gradient();
  const auto path = std::filesystem::temp_directory_path() / "volcast_png_memory_test.png";
  for (int bits : {8, 16}) {
    writePng(path.string(), im, bits);
    std::ifstream in(path, std::ios::binary);
    const std::vector<unsigned char> file{std::istreambuf_iterator<char>(in), {}};
    EXPECT_EQ(encodePng(im, bits), file) << bits << "-bit";
  }
  std::filesystem::remove(path);
  EXPECT_THROW(encodePng(Image(), 8), Error);
  EXPECT_THROW(encodePng(im, 12), Error);
}

TEST(PngMemory, EightBitPixelsAreStraightSrgb) {
  const Image im = gradient();
  const std::vector<uint8_t> px = toSrgba8(im);
  ASSERT_EQ(px.size(), 21u * 4);
  EXPECT_EQ(px[0], 0);  // alpha 0: colour 0
  EXPECT_EQ(px[20 * 4 + 0], uint8_t(std::lround(linearToSrgb(0.5f) * 255)));
  EXPECT_EQ(px[20 * 4 + 2], 255);
  EXPECT_EQ(px[10 * 4 + 3], uint8_t(std::lround(0.5f * 255)));
}

}  // namespace
}  // namespace volcast
