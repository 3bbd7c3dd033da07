// DICOM series from the real TotalSegmentator CT (JPEG 2000) and the zip'd MR stack: order by
// position regardless of file names, one file selects its series, and broken series (a missing,
// duplicate or mismatched slice, a truncated file, a broken zip) are errors naming the file.
#include <algorithm>

#include "io_test_util.h"
#include "test_support.h"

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
    if (!reference_) reference_ = std::make_unique<Volume>(iotest::load(dir));
  }
  static void TearDownTestSuite() { reference_.reset(); }

  // Copies the series (or some of it) into the temp folder under new names.
  void copy(const std::vector<std::size_t>& which, const std::string& prefix = "slice") {
    for (std::size_t i : which)
      fs::copy_file(files_[i], tmp_.file(prefix + std::to_string(100 - i)));
  }

  std::vector<fs::path> files_;
  TempDir tmp_;
  static std::unique_ptr<Volume> reference_;
};
std::unique_ptr<Volume> DicomSeries::reference_;

TEST_F(DicomSeries, OrderComesFromPositionsNotFileNames) {
  std::vector<std::size_t> all(20);
  for (std::size_t i = 0; i < 20; ++i)
    all[i] = i;
  copy(all);  // names now sort in the reverse order of the originals
  iotest::writeBytes(tmp_.file("README.txt"), "not a DICOM file");
  const Volume v = iotest::load(tmp_.path().string());
  ASSERT_EQ(v.dims(), reference_->dims());
  EXPECT_EQ(std::memcmp(v.data(), reference_->data(), v.byteSize()), 0);
  // One file of the series names the whole series.
  const Volume one = iotest::load(tmp_.file("slice90"));
  EXPECT_EQ(one.dims(), reference_->dims());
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
  const Volume v = iotest::load(zip);
  EXPECT_EQ(v.dims(), (Dims{512, 512, 3}));
  EXPECT_FLOAT_EQ(v.spacing[2], 12.0f);  // from the positions
  TempDir dir;
  const std::string bytes = iotest::readBytes(zip);
  iotest::writeBytes(dir.file("cut.zip"), bytes.substr(0, bytes.size() / 2));
  expectBadInput([&] { iotest::load(dir.file("cut.zip")); }, {"cut.zip", "zip"});
  // Central directory offset pointing past the archive.
  std::string lying = bytes;
  const auto eocd = lying.rfind(std::string("PK\x05\x06", 4));
  ASSERT_NE(eocd, std::string::npos);
  lying[eocd + 19] = '\x7f';
  iotest::writeBytes(dir.file("lying.zip"), lying);
  expectBadInput([&] { iotest::load(dir.file("lying.zip")); }, {"lying.zip", "central directory"});
}

}  // namespace
}  // namespace volcast
