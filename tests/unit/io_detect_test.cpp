// Format detection: by extension, by magic bytes when the name says nothing, and --format
// overriding both.
#include "io_test_util.h"
#include "test_support.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using iotest::TempDir;

TEST(FormatDetection, MagicBytesIdentifyFilesWithoutTellingNames) {
  TempDir dir;
  const Volume v = testing::randomVolume({4, 3, 2}, VoxelType::U8, 1);
  writeNrrd(dir.file("a.nrrd"), v, NrrdEncoding::Gzip);
  std::filesystem::copy_file(dir.file("a.nrrd"), dir.file("volume.dat"));
  std::filesystem::copy_file(dir.file("a.nrrd"), dir.file("noext"));
  std::filesystem::copy_file(dir.file("a.nrrd"),
                             dir.file("lying.bin"));  // .bin: raw, unless magic says otherwise
  EXPECT_EQ(detectVolumeFormat(dir.file("volume.dat")), "nrrd");
  EXPECT_EQ(detectVolumeFormat(dir.file("noext")), "nrrd");
  EXPECT_EQ(detectVolumeFormat(dir.file("lying.bin")), "nrrd");
  EXPECT_EQ(iotest::load(dir.file("noext")).dims(), v.dims());
  iotest::writeBytes(dir.file("m"),
                     "ObjectType = Image\nNDims = 3\nDimSize = 1 1 1\n"
                     "ElementType = MET_UCHAR\nElementDataFile = LOCAL\nx");
  EXPECT_EQ(detectVolumeFormat(dir.file("m")), "metaimage");
  iotest::writeBytes(dir.file("v"), "# vtk DataFile Version 3.0\n");
  EXPECT_EQ(detectVolumeFormat(dir.file("v")), "vtk");
  iotest::writeBytes(dir.file("x"), "<?xml version=\"1.0\"?><VTKFile type=\"ImageData\">");
  EXPECT_EQ(detectVolumeFormat(dir.file("x")), "vti");
  iotest::writeBytes(dir.file("s"), "11111\n1 1 1 8\n");
  EXPECT_EQ(detectVolumeFormat(dir.file("s")), "slc");
  iotest::writeBytes(dir.file("t"), std::string("II*\0", 4));
  EXPECT_EQ(detectVolumeFormat(dir.file("t")), "tiff");
  iotest::writeBytes(dir.file("z"), std::string("PK\x03\x04", 4));
  EXPECT_EQ(detectVolumeFormat(dir.file("z")), "dicom");
  iotest::writeBytes(dir.file("junk"), "nothing recognisable");
  EXPECT_EQ(detectVolumeFormat(dir.file("junk")), "");
  iotest::expectBadInput([&] { iotest::load(dir.file("junk")); }, {"junk", "format"});
  EXPECT_EQ(detectVolumeFormat(dir.path().string()), "dicom");  // a folder without index.json
}

TEST(FormatDetection, RealGzipPayloadsAndFormatOverride) {
  VOLCAST_REQUIRE_DATASET(mgz, "niivue/norm.mgz");
  VOLCAST_REQUIRE_DATASET(nii, "VolumeRenderingData/OpenSciVis/fuel.nii.gz");
  TempDir dir;
  std::filesystem::copy_file(mgz, dir.file("brain"));
  std::filesystem::copy_file(nii, dir.file("fuel"));
  EXPECT_EQ(detectVolumeFormat(dir.file("brain")), "mgh");  // gzip holding an MGH header
  EXPECT_EQ(detectVolumeFormat(dir.file("fuel")), "nifti");
  // --format wins over a misleading extension.
  const Volume v = testing::randomVolume({4, 3, 2}, VoxelType::U8, 2);
  writeNrrd(dir.file("x.vtk"), v, NrrdEncoding::Raw);
  LoadOptions o;
  o.format = "nrrd";
  EXPECT_EQ(iotest::load(dir.file("x.vtk"), nullptr, o).dims(), v.dims());
  iotest::expectBadInput([&] { iotest::load(dir.file("x.vtk")); }, {"x.vtk", "magic"});
  o.format = "nonsense";
  try {
    iotest::load(dir.file("x.vtk"), nullptr, o);
    ADD_FAILURE() << "expected a usage error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("--format"), std::string::npos);
  }
}

}  // namespace
}  // namespace volcast
