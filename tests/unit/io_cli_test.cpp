// The I/O commands through the real CLI binary: info (text and JSON), convert to NRRD, render
// to 16-bit PNG and OpenEXR; bad input exits 2 with a message naming file and field; no
// progress bar when stderr is not a terminal.
#include "io_test_util.h"
#include "test_support.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using iotest::TempDir;

struct CliRun {
  int code = -1;
  std::string out, err;
};

// stdout and stderr apart: the tests check that messages go to stderr only.
CliRun runCli(const std::string& args, const TempDir& dir) {
  const std::string errFile = dir.file("stderr.txt");
  const testing::CommandResult r =
      testing::runShell(std::string(VOLCAST_CLI_PATH) + " " + args + " 2>" + errFile);
  return {r.exitCode, r.output, iotest::readBytes(errFile)};
}

TEST(IoCli, InfoPrintsGeometryStatisticsAndEmptiness) {
  VOLCAST_REQUIRE_DATASET(path, "vtk-data/HeadMRVolume.mhd");
  TempDir dir;
  const CliRun text = runCli("info " + path, dir);
  ASSERT_EQ(text.code, 0) << text.err;
  for (const char* want : {"48 x 62 x 42", "u8", "spacing      4, 4, 4", "orientation  LPS",
                           "histogram", "memory", "empty        45.6%"})
    EXPECT_NE(text.out.find(want), std::string::npos) << want << "\n" << text.out;
  EXPECT_EQ(text.err.find('\r'), std::string::npos) << "no progress bar when not a terminal";
  const CliRun json = runCli("info --json --bins 4 --threshold 0 " + path, dir);
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_NE(json.out.find("\"dims\": [48, 62, 42]"), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("\"format\": \"metaimage\""), std::string::npos);
  EXPECT_NE(json.out.find("\"bytes\": 124992"), std::string::npos);
  const CliRun formats = runCli("info --formats", dir);
  EXPECT_NE(formats.out.find("nrrd"), std::string::npos);
}

TEST(IoCli, ConvertWritesNrrdThatReloadsIdentically) {
  VOLCAST_REQUIRE_DATASET(path, "vtk-data/ironProt.vtk");
  TempDir dir;
  for (const char* enc : {"raw", "gzip"}) {
    const std::string out = dir.file(std::string("iron-") + enc + ".nrrd");
    const CliRun r = runCli("convert " + path + " " + out + " --encoding " + enc, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const Volume a = iotest::load(path), b = iotest::load(out);
    ASSERT_EQ(a.dims(), b.dims());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0);
  }
  const CliRun bad = runCli("convert " + path + " " + dir.file("x.png"), dir);
  EXPECT_EQ(bad.code, 1) << "an output that is not NRRD is a usage error";
}

TEST(IoCli, RenderWrites16BitPngAndExr) {
  TempDir dir;
  const CliRun png =
      runCli("render --demo-size 32 --size 24 --bits 16 -o " + dir.file("a.png"), dir);
  ASSERT_EQ(png.code, 0) << png.err;
  const std::string bytes = iotest::readBytes(dir.file("a.png"));
  ASSERT_GT(bytes.size(), 26u);
  EXPECT_EQ(bytes[24], 16) << "IHDR bit depth";
  if (!exrAvailable()) GTEST_SKIP() << "built without OpenEXR";
  const CliRun exr = runCli("render --demo-size 32 --size 24 -o " + dir.file("a.exr"), dir);
  ASSERT_EQ(exr.code, 0) << exr.err;
  const Image img = readExr(dir.file("a.exr"));
  ASSERT_EQ(img.width(), 24);
  double alpha = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      alpha += img.at(x, y)[3];
  EXPECT_GT(alpha, 1.0) << "the EXR holds the rendered phantom";
}

TEST(IoCli, BadInputExitsTwoNamingFileAndField) {
  TempDir dir;
  iotest::writeBytes(dir.file("bad.nrrd"),
                     "NRRD0004\ndimension: 3\ntype: uchar\nsizes: 2 -1 2\n"
                     "encoding: raw\n\nxxxx");
  const CliRun r = runCli("info " + dir.file("bad.nrrd"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.nrrd: sizes: expected positive sizes, found 2 -1 2"), std::string::npos)
      << r.err;
  const CliRun missing = runCli("info " + dir.file("nothere.nii"), dir);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nothere.nii"), std::string::npos);
}

TEST(ImageWriters, ExrRoundTripsFloatAndHalf) {
  if (!exrAvailable()) GTEST_SKIP() << "built without OpenEXR";
  TempDir dir;
  Image img(5, 3);
  for (std::size_t i = 0; i < img.floatCount(); ++i)
    img.data()[i] = float(i) * 0.173f - 1.0f;  // negatives and > 1 survive in float
  writeImage(dir.file("f.exr"), img, 8);
  const Image f = readExr(dir.file("f.exr"));
  for (std::size_t i = 0; i < img.floatCount(); ++i)
    EXPECT_EQ(f.data()[i], img.data()[i]) << i;
  writeImage(dir.file("h.exr"), img, 16);
  const Image h = readExr(dir.file("h.exr"));
  for (std::size_t i = 0; i < img.floatCount(); ++i)
    EXPECT_NEAR(h.data()[i], img.data()[i], 2e-3f * std::fabs(img.data()[i]) + 1e-3f) << i;
  EXPECT_LT(iotest::readBytes(dir.file("h.exr")).size(),
            iotest::readBytes(dir.file("f.exr")).size());
  // Anything else is PNG.
  writeImage(dir.file("p.png"), img, 8);
  EXPECT_EQ(iotest::readBytes(dir.file("p.png")).substr(1, 3), "PNG");
}

}  // namespace
}  // namespace volcast
