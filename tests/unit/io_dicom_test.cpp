// DICOM series from the real TotalSegmentator CT (JPEG 2000) and the zip'd MR stack: order by
// position regardless of file names, one file selects its series, and broken series (a missing,
// duplicate or mismatched slice, a truncated file, a broken zip) are errors naming the file.
#include <algorithm>

#include "io_test_util.h"
#include "test_support.h"

// OpenJPEG (under GDCM) leaks 112 bytes when a JPEG 2000 stream is cut short (the truncated-
// slice test); the leak is in the library, so the sanitizer run is told to ignore it there.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libopenjp2.so\n";
}

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;
namespace fs = std::filesystem;

std::vector<fs::path> seriesFiles(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class DicomSeries : public ::testing::Test {
 protected:
  void SetUp() override {
    VOLCAST_REQUIRE_DATASET(dir, "TotalSegmentator/example_ct_dicom");
    VOLCAST_REQUIRE_FORMAT("dicom");
    files_ = seriesFiles(dir);
    ASSERT_EQ(files_.size(), 20u);
  }

  // Copies some slices of the series into a temp folder under new names.
  void copy(const std::vector<std::size_t>& which, const TempDir& into, bool rename = true) {
    for (std::size_t i : which)
      fs::copy_file(files_[i], into.file(rename ? "slice" + std::to_string(100 - i)
                                                : files_[i].filename().string()));
  }
  void copy(const std::vector<std::size_t>& which) { copy(which, tmp_); }

  std::vector<fs::path> files_;
  TempDir tmp_;
};

TEST_F(DicomSeries, OrderComesFromPositionsNotFileNames) {
  // Five slices under their own names, and the same five renamed so that names sort in the
  // opposite order: the same volume, the lowest slice first.
  TempDir original;
  copy({3, 4, 5, 6, 7}, original, /*rename=*/false);
  copy({3, 4, 5, 6, 7});
  iotest::writeBytes(tmp_.file("README.txt"), "not a DICOM file");
  const Volume a = iotest::load(original.path().string());
  const Volume b = iotest::load(tmp_.path().string());
  ASSERT_EQ(a.dims(), (Dims{512, 512, 5}));
  ASSERT_EQ(b.dims(), a.dims());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0);
  EXPECT_FLOAT_EQ(a.spacing[2], 2.0f);
  // IPP z falls by 2 mm per file number (-766.5 for the first): slice 7 (-780.5) is lowest.
  EXPECT_NEAR(a.origin[2], -780.5f, 1e-3);
  // One file of the series names the whole series.
  EXPECT_EQ(iotest::load(tmp_.file("slice95")).dims(), a.dims());
}

TEST_F(DicomSeries, AMissingSliceIsAnErrorNamingTheGap) {
  std::vector<std::size_t> gap;
  for (std::size_t i = 0; i < 20; ++i)
    if (i != 9) gap.push_back(i);
  copy(gap);
  expectBadInput([&] { iotest::load(tmp_.path().string()); },
                 {tmp_.path().string(), "slice spacing", "4 mm", "missing slice"});
}

TEST_F(DicomSeries, ADuplicateSliceIsAnError) {
  copy({0, 1, 2, 3});
  fs::copy_file(files_[2], tmp_.file("again"));
  expectBadInput([&] { iotest::load(tmp_.path().string()); },
                 {"ImagePositionPatient", "duplicate"});
}

TEST_F(DicomSeries, AMismatchedSliceIsAnErrorNamingTheFile) {
  copy({0, 1, 2, 3});
  // Rows (0028,0010) US 512 patched to 256 in one slice (explicit VR little endian).
  std::string bytes = iotest::readBytes(files_[4].string());
  const std::string rowsTag("\x28\x00\x10\x00US\x02\x00\x00\x02", 10);
  const auto at = bytes.find(rowsTag);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 9] = '\x01';
  iotest::writeBytes(tmp_.file("odd"), bytes);
  expectBadInput([&] { iotest::load(tmp_.path().string()); },
                 {"odd", "Rows/Columns", "mismatched"});
}

TEST_F(DicomSeries, ATruncatedSliceIsAnErrorNamingTheFile) {
  copy({0, 1, 2});
  const std::string bytes = iotest::readBytes(files_[3].string());
  iotest::writeBytes(tmp_.file("cut"), bytes.substr(0, bytes.size() * 2 / 3));
  expectBadInput([&] { iotest::load(tmp_.path().string()); }, {"cut"});
}

TEST(DicomFolder, EmptyOrNonDicomFolderIsAnError) {
  VOLCAST_REQUIRE_FORMAT("dicom");
  TempDir dir;
  iotest::writeBytes(dir.file("notes"), "hello");
  expectBadInput([&] { iotest::load(dir.path().string()); }, {"DICOM series", "none"});
}

TEST(DicomZip, StackAndBrokenArchives) {
  VOLCAST_REQUIRE_DATASET(zip, "vtk-data/DICOM_Stack/data.zip");
  VOLCAST_REQUIRE_FORMAT("dicom");
  TempDir dir;
  // The folder as shipped (the zip next to its licence and metadata) reads as the series.
  std::filesystem::create_directories(dir.path() / "stack");
  std::filesystem::copy_file(zip, dir.path() / "stack" / "data.zip");
  iotest::writeBytes((dir.path() / "stack" / "LICENSE.txt").string(), "CC BY 3.0");
  EXPECT_EQ(iotest::load((dir.path() / "stack").string()).dims(), (Dims{512, 512, 3}));
  const std::string bytes = iotest::readBytes(zip);
  iotest::writeBytes(dir.file("cut.zip"), bytes.substr(0, bytes.size() / 2));
  expectBadInput([&] { iotest::load(dir.file("cut.zip")); }, {"cut.zip", "zip"});
  // Central directory offset pointing past the archive.
  std::string lying = bytes;
  const auto eocd = lying.rfind(std::string("PK\x05\x06", 4));
  ASSERT_NE(eocd, std::string::npos);
  lying[eocd + 19] = '\x7f';
  iotest::writeBytes(dir.file("lying.zip"), lying);
  expectBadInput([&] { iotest::load(dir.file("lying.zip")); }, {"lying.zip", "zip"});
}

}  // namespace
}  // namespace volcast
