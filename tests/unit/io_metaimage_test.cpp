// MetaImage: .mhd + raw (from the real HeadMRVolume), .mha LOCAL with zlib, orientation from
// TransformMatrix, byte order, wide types; malformed headers and data.
#include "io_test_util.h"
#include "test_support.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;

TEST(MetaImage, DetachedCopyOfHeadMrMatchesAndDefectsAreCaught) {
  VOLCAST_REQUIRE_DATASET(mhd, "vtk-data/HeadMRVolume.mhd");
  TempDir dir;
  const std::string raw = iotest::readBytes(mhd.substr(0, mhd.size() - 4) + ".raw");
  ASSERT_EQ(raw.size(), 48u * 62 * 42);
  const Volume real = iotest::load(mhd);
  const std::string hdr = iotest::readBytes(mhd);
  // A copy with the data renamed: identical voxels.
  std::string h2 = hdr;
  h2.replace(h2.find("HeadMRVolume.raw"), 16, "copy.raw");
  iotest::writeBytes(dir.file("copy.mhd"), h2);
  iotest::writeBytes(dir.file("copy.raw"), raw);
  const Volume copy = iotest::load(dir.file("copy.mhd"));
  ASSERT_EQ(copy.dims(), real.dims());
  EXPECT_EQ(std::memcmp(copy.data(), real.data(), real.byteSize()), 0);
  // Truncated data.
  iotest::writeBytes(dir.file("copy.raw"), raw.substr(0, raw.size() - 100));
  expectBadInput([&] { iotest::load(dir.file("copy.mhd")); }, {"copy.raw", "data", "124992 bytes"});
  // A header lying about size.
  std::string lie = h2;
  lie.replace(lie.find("48 62 42"), 8, "480 620 420");
  iotest::writeBytes(dir.file("lie.mhd"), lie);
  iotest::writeBytes(dir.file("copy.raw"), raw);
  expectBadInput([&] { iotest::load(dir.file("lie.mhd")); }, {"copy.raw", "data", "truncated"});
  // Missing detached file.
  std::string missing = hdr;
  missing.replace(missing.find("HeadMRVolume.raw"), 16, "gone.raw");
  iotest::writeBytes(dir.file("missing.mhd"), missing);
  expectBadInput([&] { iotest::load(dir.file("missing.mhd")); },
                 {"missing.mhd", "ElementDataFile", "gone.raw"});
  // Negative, zero dims; unknown type.
  for (const char* dims : {"48 -62 42", "48 0 42"}) {
    std::string bad = h2;
    bad.replace(bad.find("48 62 42"), 8, dims);
    iotest::writeBytes(dir.file("dims.mhd"), bad);
    expectBadInput([&] { iotest::load(dir.file("dims.mhd")); },
                   {"dims.mhd", "DimSize", "positive"});
  }
  std::string type = h2;
  type.replace(type.find("MET_UCHAR"), 9, "MET_QUAD");
  iotest::writeBytes(dir.file("type.mhd"), type);
  expectBadInput([&] { iotest::load(dir.file("type.mhd")); },
                 {"type.mhd", "ElementType", "'MET_QUAD'"});
}

std::string mha(const std::string& fields, const std::string& data) {
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\n" + fields +
         "ElementDataFile = LOCAL\n" + data;
}

TEST(MetaImage, AttachedZlibIgnoresTheStatedCompressedSize) {
  TempDir dir;
  const Volume v = testing::randomVolume({9, 8, 7}, VoxelType::U16, 3, 0, 65535);
  const std::string raw(reinterpret_cast<const char*>(v.data()), v.byteSize());
  const std::string z = iotest::compress(raw, false);
  iotest::writeBytes(dir.file("z.mha"),
                     mha("DimSize = 9 8 7\nElementType = MET_USHORT\nCompressedData = True\n"
                         "CompressedDataSize = 17\nBinaryDataByteOrderMSB = False\n",
                         z));
  std::vector<std::string> notes;
  const Volume back = iotest::load(dir.file("z.mha"), &notes);
  EXPECT_EQ(std::memcmp(back.data(), v.data(), v.byteSize()), 0);
  EXPECT_TRUE(iotest::anyContains(notes, "CompressedDataSize = 17"));
  // A broken zlib stream.
  const std::string broken = iotest::brokenDeflate(z, false);
  iotest::writeBytes(
      dir.file("broken.mha"),
      mha("DimSize = 9 8 7\nElementType = MET_USHORT\nCompressedData = True\n", broken));
  expectBadInput([&] { iotest::load(dir.file("broken.mha")); }, {"broken.mha", "zlib data"});
  // A stream that ends early.
  iotest::writeBytes(dir.file("cut.mha"),
                     mha("DimSize = 9 8 7\nElementType = MET_USHORT\nCompressedData = True\n",
                         z.substr(0, z.size() / 3)));
  expectBadInput([&] { iotest::load(dir.file("cut.mha")); }, {"cut.mha", "zlib data"});
}

TEST(MetaImage, TransformMatrixByteOrderAndWideTypes) {
  TempDir dir;
  // Axis 0 points along world -y, axis 1 along +x (ITK: one axis per group of three).
  std::vector<uint8_t> vox(2 * 3 * 1);
  for (std::size_t i = 0; i < vox.size(); ++i)
    vox[i] = uint8_t(10 + i);
  iotest::writeBytes(dir.file("t.mha"),
                     mha("DimSize = 2 3 1\nElementType = MET_UCHAR\nElementSpacing = 0.5 2 1\n"
                         "Offset = 1 2 3\nTransformMatrix = 0 -1 0 1 0 0 0 0 1\n",
                         iotest::bytesOf(vox)));
  const Volume v = iotest::load(dir.file("t.mha"));
  ASSERT_EQ(v.dims(), (Dims{3, 2, 1}));
  EXPECT_FLOAT_EQ(v.spacing[0], 2.0f);
  EXPECT_FLOAT_EQ(v.spacing[1], 0.5f);
  // Output x = file j; output y = file i reversed.
  for (int64_t y = 0; y < 2; ++y)
    for (int64_t x = 0; x < 3; ++x)
      EXPECT_EQ(v.valueAt(x, y, 0), double(10 + (1 - y) + 2 * x));
  EXPECT_FLOAT_EQ(v.origin[1], 2.0f - 0.5f);  // file i = 1 is the new first row
  // Big-endian double: converted to f32 with a note.
  std::string be;
  for (double d : {1.5, -2.0, 1e-3, 12345.25}) {
    char b[8];
    std::memcpy(b, &d, 8);
    std::reverse(b, b + 8);
    be.append(b, 8);
  }
  iotest::writeBytes(dir.file("d.mha"), mha("DimSize = 2 2 1\nElementType = MET_DOUBLE\n"
                                            "BinaryDataByteOrderMSB = True\n",
                                            be));
  std::vector<std::string> notes;
  const Volume d = iotest::load(dir.file("d.mha"), &notes);
  EXPECT_EQ(d.type(), VoxelType::F32);
  EXPECT_FLOAT_EQ(float(d.valueAt(1, 1, 0)), 12345.25f);
  EXPECT_FLOAT_EQ(float(d.valueAt(1, 0, 0)), -2.0f);
  EXPECT_TRUE(iotest::anyContains(notes, "float64"));
  // Header defects.
  iotest::writeBytes(dir.file("nodata.mha"), "ObjectType = Image\nNDims = 3\nDimSize = 1 1 1\n");
  expectBadInput([&] { iotest::load(dir.file("nodata.mha")); }, {"nodata.mha", "ElementDataFile"});
  iotest::writeBytes(dir.file("ndims.mha"),
                     mha("NDims = 0\nDimSize = 1\nElementType = MET_UCHAR\n", "x"));
  expectBadInput([&] { iotest::load(dir.file("ndims.mha")); }, {"ndims.mha", "NDims"});
  iotest::writeBytes(
      dir.file("chan.mha"),
      mha("DimSize = 1 1 1\nElementType = MET_UCHAR\nElementNumberOfChannels = 3\n", "xyz"));
  expectBadInput([&] { iotest::load(dir.file("chan.mha")); },
                 {"chan.mha", "ElementNumberOfChannels"});
  iotest::writeBytes(dir.file("huge.mha"),
                     mha("DimSize = 100000 100000 100000\nElementType = MET_UCHAR\n", "x"));
  expectBadInput([&] { iotest::load(dir.file("huge.mha")); }, {"huge.mha"});
}

}  // namespace
}  // namespace volcast
