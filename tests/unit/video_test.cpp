// MP4 output (volcast/video.h) through the library: H.264 by default, the MPEG-4 Part 2 fallback
// by name, both decoded back with libavformat (frame count, rate, PSNR); odd sizes refused; a
// movie never finished leaves no file.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli/movie_decode.h"
#include "unit/io_test_util.h"
#include "volcast/error.h"
#include "volcast/video.h"

namespace volcast {
namespace {

// A smooth moving gradient, opaque.
Image gradient(int w, int h, int t) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = img.data() + (std::size_t(y) * w + x) * 4;
      p[0] = float(x + 2 * t) / float(w + 8);
      p[1] = float(y) / float(h);
      p[2] = 0.5f;
      p[3] = 1.0f;
    }
  return img;
}

#ifdef VOLCAST_TEST_VIDEO
void expectMovie(const std::string& encoder, const std::string& decoder, double minPsnr) {
  iotest::TempDir dir;
  const std::string path = dir.file("m.mp4");
  VideoOptions o;
  o.fps = 10;
  o.encoder = encoder;
  {
    VideoWriter w(path, 64, 48, o);
    for (int t = 0; t < 3; ++t)
      w.write(gradient(64, 48, t));
    w.finish();
    EXPECT_EQ(w.frames(), 3);
  }
  const movietest::Movie m = movietest::decodeMovie(path);
  ASSERT_TRUE(m.error.empty()) << m.error;
  EXPECT_EQ(m.codec, decoder);
  EXPECT_EQ(m.rate.num, 10);
  EXPECT_EQ(m.rate.den, 1);
  ASSERT_EQ(m.frames.size(), 3u);
  for (int t = 0; t < 3; ++t) {
    const double db = movietest::psnr(m.frames[std::size_t(t)], toSrgba8(gradient(64, 48, t)));
    EXPECT_GE(db, minPsnr) << encoder << " frame " << t;
  }
}

TEST(Video, H264ByDefaultAndTheMpeg4FallbackByName) {
  ASSERT_TRUE(videoSupport().available);
  // A synthetic gradient at the default CRF (the CLI tests hold renders to 40 dB).
  if (videoSupport().codec == "H.264") expectMovie("", "h264", 37);
  expectMovie("mpeg4", "mpeg4", 30);  // what a libavcodec without H.264 writes
}
#endif

TEST(Video, OddSizesAreRefusedAndAnUnfinishedMovieLeavesNothing) {
  iotest::TempDir dir;
  const std::string path = dir.file("m.mp4");
  try {
    VideoWriter w(path, 63, 48);
    ADD_FAILURE() << "an odd width was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), videoSupport().available ? ErrorKind::Usage : ErrorKind::Runtime)
        << e.what();
  }
  if (videoSupport().available) {
    {
      VideoWriter w(path, 64, 48);
      w.write(gradient(64, 48, 0));
    }  // never finished: an exception, a signal
    EXPECT_FALSE(std::filesystem::exists(path));
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
      ADD_FAILURE() << "left behind: " << e.path();
  }
}

}  // namespace
}  // namespace volcast
