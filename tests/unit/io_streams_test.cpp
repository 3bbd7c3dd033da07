// The byte streams under the readers: zlib/gzip (members, corruption, truncation), base64 with
// VTK's separately padded runs, ASCII numbers, the size plausibility check, and the progress bar.
#include <cstdio>
#include <random>

#include "io/progress.h"
#include "io/streams.h"
#include "io_test_util.h"

namespace volcast::io {
namespace {

std::span<const std::byte> span(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

std::string randomText(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& c : s)
    c = char(rng() % 7);  // compressible but not trivial
  return s;
}

std::string readAll(ByteReader& r) {
  std::string out;
  char buf[1000];
  for (;;) {
    const std::size_t got = r.read(reinterpret_cast<std::byte*>(buf), sizeof buf);
    out.append(buf, got);
    if (got < sizeof buf) return out;
  }
}

TEST(InflateReader, ReadsGzipZlibAndConcatenatedMembers) {
  const std::string a = randomText(100000, 1), b = randomText(5000, 2);
  // (The compressed bytes must outlive the reader, which only views them.)
  const std::string gz = iotest::compress(a, true), zl = iotest::compress(a, false);
  {
    InflateReader r(span(gz), "f", "data");
    EXPECT_EQ(readAll(r), a);
  }
  {
    InflateReader r(span(zl), "f", "data");
    EXPECT_EQ(readAll(r), a);
  }
  {
    const std::string two = iotest::compress(a) + iotest::compress(b);
    InflateReader r(span(two), "f", "data");
    EXPECT_EQ(readAll(r), a + b);
  }
}

TEST(InflateReader, CorruptOrTruncatedStreamsAreBadInputNamingTheField) {
  const std::string a = randomText(50000, 3);
  std::string z = iotest::compress(a);
  std::string corrupt = z;
  for (std::size_t i = 20; i < 60; ++i)
    corrupt[i] = char(corrupt[i] ^ 0x5a);
  iotest::expectBadInput(
      [&] {
        InflateReader r(span(corrupt), "vol.nrrd", "gzip data");
        readAll(r);
      },
      {"vol.nrrd", "gzip data"});
  const std::string cut = z.substr(0, z.size() / 2);
  iotest::expectBadInput(
      [&] {
        InflateReader r(span(cut), "vol.nrrd", "gzip data");
        readAll(r);
      },
      {"vol.nrrd", "gzip data", "truncated"});
}

TEST(Base64Reader, DecodesRunsPaddedSeparately) {
  // VTK encodes a 4-byte header and the data as two base64 runs, each padded on its own.
  Base64Reader r("AQAAAA==AAECAwQ=\n", "f", "b64");
  EXPECT_EQ(readAll(r), std::string("\x01\0\0\0\x00\x01\x02\x03\x04", 9));
  Base64Reader bad("AQ$A", "f.vti", "DataArray base64");
  iotest::expectBadInput([&] { readAll(bad); }, {"f.vti", "DataArray base64", "'$'"});
}

TEST(AsciiNumbers, ParsesAndRejectsGarbage) {
  AsciiNumbers n("1 2.5\n-3e2\tnan", "f", "ascii");
  double v;
  ASSERT_TRUE(n.next(v));
  EXPECT_EQ(v, 1);
  ASSERT_TRUE(n.next(v));
  EXPECT_EQ(v, 2.5);
  ASSERT_TRUE(n.next(v));
  EXPECT_EQ(v, -300);
  ASSERT_TRUE(n.next(v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_FALSE(n.next(v));
  AsciiNumbers bad("1 x2", "a.vtk", "SCALARS data");
  ASSERT_TRUE(bad.next(v));
  iotest::expectBadInput([&] { bad.next(v); }, {"a.vtk", "SCALARS data", "'x2'"});
}

TEST(PlausibleSize, RefusesDimsTheFileCannotHold) {
  iotest::expectBadInput(
      [] { checkPlausibleSize("tiny.nrrd", "sizes", 1e9L, 200.0L, kMaxDeflateRatio, "gzip data"); },
      {"tiny.nrrd", "sizes", "200 bytes of gzip data"});
  EXPECT_NO_THROW(checkPlausibleSize("ok", "sizes", 1e6L, 2000.0L, kMaxDeflateRatio, "gzip"));
}

TEST(Progress, DrawnOnlyOnATerminalAfterTheDelay) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress quiet("loading x", 100, f, /*terminal=*/false, 0.0);
    quiet.update(50);
    EXPECT_FALSE(quiet.drawn());
  }
  {
    Progress slowStart("loading x", 100, f, true, /*delay=*/3600.0);
    slowStart.update(50);
    EXPECT_FALSE(slowStart.drawn());  // a load quicker than the delay stays silent
  }
  EXPECT_EQ(std::ftell(f), 0L);
  {
    Progress bar("loading x", 100, f, true, 0.0);
    bar.update(50);
    EXPECT_TRUE(bar.drawn());
  }
  std::rewind(f);
  char buf[256] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  const std::string out(buf, n);
  EXPECT_NE(out.find("loading x ["), std::string::npos) << out;
  EXPECT_NE(out.find(" 50%"), std::string::npos) << out;
  EXPECT_NE(out.find("\033[K"), std::string::npos) << "the bar's line is cleared at the end";
}

TEST(VolumeSummary, ClosedFormOnARamp) {
  // Values 0..99 once each along x: uniform histogram, exact fractions.
  Volume v = Volume::allocate({100, 1, 1}, VoxelType::U8, "ramp");
  for (int i = 0; i < 100; ++i)
    v.mutableAs<uint8_t>()[i] = uint8_t(i);
  const VolumeSummary s = summarizeVolume(v, 10, 24.0);
  EXPECT_EQ(s.range.min, 0);
  EXPECT_EQ(s.range.max, 99);
  EXPECT_DOUBLE_EQ(s.fractionBelow, 0.25);
  EXPECT_NEAR(s.mean, 49.5, 1e-9);
  EXPECT_NEAR(s.stddev, std::sqrt((100.0 * 100.0 - 1) / 12.0), 1e-9);
  for (uint64_t c : s.histogram)
    EXPECT_EQ(c, 10u);
  EXPECT_NEAR(s.percentiles[2], 49.5, 1.0);
  EXPECT_NEAR(s.percentiles[4], 98.0, 1.0);
  // Default threshold: min + 1 % of the range.
  EXPECT_NEAR(summarizeVolume(v).threshold, 0.99, 1e-9);
  EXPECT_DOUBLE_EQ(summarizeVolume(v).fractionBelow, 0.01);
}

TEST(OrientationCode, LettersAndObliqueMarks) {
  EXPECT_EQ(orientationCode({1, 0, 0, 0, 1, 0, 0, 0, 1}), "LPS");
  EXPECT_EQ(orientationCode({-1, 0, 0, 0, -1, 0, 0, 0, 1}), "RAS");
  EXPECT_EQ(orientationCode({-1, 0, 0, 0, 0, 1, 0, -1, 0}), "RIP");  // columns -x, -z, +y
  EXPECT_EQ(orientationCode({0.9f, 0.436f, 0, -0.436f, 0.9f, 0, 0, 0, 1}), "lpS");
}

}  // namespace
}  // namespace volcast::io
