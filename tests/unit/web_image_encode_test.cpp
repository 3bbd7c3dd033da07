// Frames on the wire: the sRGB conversion matches the CLI's PNGs, PNG frames decode to exactly
// the same bytes, JPEG frames to nearly the same.
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cmath>
#include <random>

#include "server/image_encode.h"
#include "test_seed.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast::web {
namespace {

Image randomImage(int w, int h, unsigned seed, bool smooth) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* p = img.data() + (size_t(y) * w + x) * 4;
      for (int c = 0; c < 3; ++c) {
        p[c] = smooth ? 0.5f + 0.45f * std::sin(0.07f * x * (c + 1) + 0.05f * y + float(seed % 7))
                      : u(rng);
      }
      p[3] = 1.0f;
    }
  }
  return img;
}

TEST(WebImageEncode, SrgbBytesMatchTheFormula) {
  const unsigned seed = volcast::testing::testSeed();
  Image img = randomImage(37, 11, seed, false);
  img.data()[0] = -0.5f;  // out of range on both sides and NaN clamp
  img.data()[1] = 7.0f;
  img.data()[2] = std::nanf("");
  const Rgb8 rgb = toSrgb8(img);
  ASSERT_EQ(rgb.pixels.size(), size_t(37 * 11 * 3));
  EXPECT_EQ(rgb.pixels[0], 0);
  EXPECT_EQ(rgb.pixels[1], 255);
  EXPECT_EQ(rgb.pixels[2], 0);
  for (size_t i = 1; i < size_t(37 * 11); ++i) {
    for (int c = 0; c < 3; ++c) {
      const float v = img.data()[i * 4 + size_t(c)];
      const int expected = int(std::lround(linearToSrgb(v) * 255.0f));
      ASSERT_NEAR(rgb.pixels[i * 3 + size_t(c)], expected, 1) << "seed " << seed << " at " << i;
    }
  }
}

TEST(WebImageEncode, PngFramesAreLossless) {
  const unsigned seed = volcast::testing::testSeed();
  const Rgb8 rgb = toSrgb8(randomImage(53, 29, seed, false));
  const std::vector<unsigned char> png = encodePng(rgb, 1);
  const std::string path = testing::testOutputPath("web_frame.png");
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  std::fwrite(png.data(), 1, png.size(), f);
  std::fclose(f);
  const Image back = readPng(path);  // linear float again
  ASSERT_EQ(back.width(), 53);
  ASSERT_EQ(back.height(), 29);
  for (size_t i = 0; i < size_t(53 * 29); ++i) {
    for (int c = 0; c < 3; ++c) {
      const int b = int(std::lround(linearToSrgb(back.data()[i * 4 + size_t(c)]) * 255.0f));
      ASSERT_EQ(b, rgb.pixels[i * 3 + size_t(c)]) << "seed " << seed << " pixel " << i;
    }
  }
}

TEST(WebImageEncode, JpegFramesDecodeCloseToTheImage) {
  const Rgb8 rgb = toSrgb8(randomImage(96, 64, 3, true));
  JpegEncoder encoder;
  const std::vector<unsigned char> jpeg = encoder.encode(rgb, 90);
  ASSERT_GT(jpeg.size(), 100u);
  EXPECT_LT(jpeg.size(), rgb.pixels.size() / 4) << "a smooth image should compress";
  tjhandle d = tjInitDecompress();
  std::vector<unsigned char> out(rgb.pixels.size());
  ASSERT_EQ(
      tjDecompress2(d, jpeg.data(), (unsigned long)jpeg.size(), out.data(), 96, 0, 64, TJPF_RGB, 0),
      0)
      << tjGetErrorStr2(d);
  tjDestroy(d);
  double sum = 0;
  for (size_t i = 0; i < out.size(); ++i)
    sum += std::abs(int(out[i]) - int(rgb.pixels[i]));
  EXPECT_LT(sum / double(out.size()), 3.0);
}

TEST(WebImageEncode, RefusesInconsistentImages) {
  Rgb8 bad;
  bad.width = 4;
  bad.height = 4;
  bad.pixels.resize(10);
  JpegEncoder encoder;
  EXPECT_THROW(encoder.encode(bad), Error);
  EXPECT_THROW(encodePng(bad), Error);
}

}  // namespace
}  // namespace volcast::web
