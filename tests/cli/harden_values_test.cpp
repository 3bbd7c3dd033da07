// Issue 18, item 7: values beyond range. Spacing that is zero, negative, infinite or too large
// for the renderer's float geometry (1e39) is exit 2 naming the file and the field, in every
// reader; NaN or Inf in any numeric option, or a negative count, is a usage error (exit 1).
#include "harden_support.h"

namespace volcast::harden {
namespace {

void expectSpacingRefused(const harden::Run& r, const std::string& file, const std::string& field) {
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, file + ": " + field + ": expected finite positive spacing")) << r.err;
}

const char* kBadSpacings[] = {"1e39", "0", "-2", "inf", "3e20"};

TEST(HardenValues, NrrdSpacingsAndSpaceDirectionsOutOfRange) {
  TempDir dir;
  for (const char* s : kBadSpacings) {
    SCOPED_TRACE(s);
    const std::string voxels(8, '\x01');
    iotest::writeBytes(dir.file("a.nrrd"), std::string("NRRD0004\ntype: uchar\ndimension: 3\n") +
                                               "sizes: 2 2 2\nencoding: raw\nspacings: 1 " + s +
                                               " 1\n\n" + voxels);
    expectSpacingRefused(harden::volcast({"info", dir.file("a.nrrd")}, dir), dir.file("a.nrrd"),
                         "spacings");
    expectSpacingRefused(
        harden::volcast(
            {"render", dir.file("a.nrrd"), "--mmap", "--size", "8", "-o", dir.file("x.png")}, dir),
        dir.file("a.nrrd"), "spacings");
  }
  iotest::writeBytes(dir.file("d.nrrd"),
                     "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                     "space: left-posterior-superior\n"
                     "space directions: (1e39,0,0) (0,1,0) (0,0,1)\n\n" +
                         std::string(8, '\x01'));
  expectSpacingRefused(harden::volcast({"info", dir.file("d.nrrd")}, dir), dir.file("d.nrrd"),
                       "space directions");
}

TEST(HardenValues, MetaImageVtkAndRawSpacingOutOfRange) {
  TempDir dir;
  for (const char* s : kBadSpacings) {
    SCOPED_TRACE(s);
    iotest::writeBytes(dir.file("a.mha"), std::string("ObjectType = Image\nNDims = 3\n") +
                                              "DimSize = 2 2 2\nElementSpacing = " + s +
                                              " 1 1\nElementType = MET_UCHAR\n"
                                              "ElementDataFile = LOCAL\n" +
                                              std::string(8, '\x01'));
    expectSpacingRefused(harden::volcast({"info", dir.file("a.mha")}, dir), dir.file("a.mha"),
                         "ElementSpacing");
    iotest::writeBytes(dir.file("a.vtk"), std::string("# vtk DataFile Version 3.0\nt\nBINARY\n") +
                                              "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
                                              "SPACING 1 1 " +
                                              s +
                                              "\nORIGIN 0 0 0\nPOINT_DATA 8\n"
                                              "SCALARS v unsigned_char 1\nLOOKUP_TABLE default\n" +
                                              std::string(8, '\x01'));
    expectSpacingRefused(harden::volcast({"info", dir.file("a.vtk")}, dir), dir.file("a.vtk"),
                         "SPACING");
    iotest::writeBytes(dir.file("r.raw"), std::string(8, '\x01'));
    iotest::writeBytes(dir.file("r.raw.json"),
                       std::string("{\"dims\": [2, 2, 2], \"type\": \"uint8\", \"spacing\": [1, ") +
                           (std::string(s) == "inf" ? "1e999" : s) + ", 1]}");
    const auto sidecar = harden::volcast({"info", dir.file("r.raw")}, dir);
    if (std::string(s) == "inf") {
      EXPECT_EQ(sidecar.code, 2) << describe(sidecar);  // not JSON: refused as such
    } else {
      expectSpacingRefused(sidecar, dir.file("r.raw"), dir.file("r.raw.json") + " spacing");
    }
  }
}

// A NIfTI-1 header without qform or sform (spacing from pixdim alone) and 8 voxels.
std::string niftiWithPixdim(float pixdim) {
  std::string h(352, '\0');
  const auto put = [&](std::size_t at, auto v) { std::memcpy(&h[at], &v, sizeof v); };
  put(0, int32_t(348));
  const int16_t dims[8] = {3, 2, 2, 2, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i)
    put(40 + 2 * i, dims[i]);
  put(70, int16_t(2));  // uint8
  put(72, int16_t(8));
  const float pix[4] = {1, pixdim, 1, 1};
  for (int i = 0; i < 4; ++i)
    put(76 + 4 * i, pix[i]);
  put(108, float(352));
  std::memcpy(&h[344], "n+1\0", 4);
  return h + std::string(8, '\x01');
}

TEST(HardenValues, NiftiPixdimOutOfRange) {
  VOLCAST_REQUIRE_FORMAT("nifti");
  TempDir dir;
  for (const float p : {3e38f, 0.0f, -2.0f, std::numeric_limits<float>::infinity()}) {
    SCOPED_TRACE(p);
    iotest::writeBytes(dir.file("a.nii"), niftiWithPixdim(p));
    expectSpacingRefused(harden::volcast({"info", dir.file("a.nii")}, dir), dir.file("a.nii"),
                         "pixdim");
  }
}

TEST(HardenValues, NanInfAndNegativeNumbersAreUsageErrors) {
  TempDir dir;
  const std::vector<std::vector<std::string>> cases = {
      {"render", "--iso", "nan"},
      {"render", "--fov", "nan"},
      {"render", "--step", "inf"},
      {"render", "--termination", "-nan"},
      {"render", "--camera", "nan,0"},
      {"render", "--background", "0,0,inf"},
      {"info", "--threshold", "nan"},
      {"info", "x.raw", "--header-bytes", "-5", "--dims", "1,1,1", "--type", "u8"},
      {"bench", "--time-limit", "nan"},
  };
  for (auto args : cases) {
    SCOPED_TRACE(args[0] + " " + args[1] + " " + args[2]);
    args.insert(args.end(), {"-o", dir.file("x.png")});
    if (args[0] != "render") args.resize(args.size() - 2);
    const auto r = harden::volcast(args, dir);
    EXPECT_EQ(r.code, 1) << describe(r);
    EXPECT_TRUE(contains(r.err, "volcast: error: ")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
  }
}

}  // namespace
}  // namespace volcast::harden
