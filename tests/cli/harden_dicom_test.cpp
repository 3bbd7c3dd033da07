// Issue 18, items 9 and 10 for DICOM: a series whose ImagePositionPatient values are rounded
// (steps varying by a few per cent) loads with the mean step and a note naming the largest
// deviation; a missing slice is refused naming both files; a truncated JPEG 2000 slice gives one
// message, not a dozen library warnings; a zip bomb is refused before it is expanded.
#include <zlib.h>

#include <cmath>

#include "harden_support.h"
#include "io/zip_archive.h"
#include "test_support.h"

namespace volcast::harden {
namespace {

// The first slice of vtk-data's DICOM_Stack (Explicit VR little endian, uncompressed).
std::string stackSlice() {
  const std::string zip = volcast::testing::sharedDataDir() + "/vtk-data/DICOM_Stack/data.zip";
  const std::string bytes = harden::slurp(zip);
  const io::ZipArchive a(std::as_bytes(std::span(bytes.data(), bytes.size())), zip);
  for (const auto& m : a.members())
    if (!m.isDirectory() && m.size > 132) return a.extract(m, uint64_t(1) << 30);
  return "";
}

// The slice with ImagePositionPatient (0020,0032) set to 0\0\z, padded to the old length.
std::string withPosition(std::string slice, double z) {
  const std::size_t at = slice.find(std::string("\x20\x00\x32\x00", 4) + "DS", 132);
  if (at == std::string::npos) return "";
  const std::size_t len = uint8_t(slice[at + 6]) | (std::size_t(uint8_t(slice[at + 7])) << 8);
  char text[32];
  std::snprintf(text, sizeof text, "0\\0\\%.1f", z);
  std::string next = text;
  if (next.size() > len) return "";
  next.resize(len, ' ');
  return slice.replace(at + 8, len, next);
}

// Slices at the given positions along z, as s0.dcm, s1.dcm, ... in dir.
void writeSeries(const TempDir& dir, const std::vector<double>& zs) {
  const std::string slice = stackSlice();
  ASSERT_FALSE(slice.empty());
  for (std::size_t i = 0; i < zs.size(); ++i) {
    const std::string s = withPosition(slice, zs[i]);
    ASSERT_FALSE(s.empty()) << "ImagePositionPatient not found or too short";
    std::string name = "s";  // appended: GCC 12's -Wrestrict false positive on "s" + ...
    name += std::to_string(i) + ".dcm";
    iotest::writeBytes(dir.file(name), s);
  }
}

TEST(HardenDicom, RoundedSlicePositionsLoadWithTheMeanStepAndANote) {
  VOLCAST_REQUIRE_DATASET(zip, "vtk-data/DICOM_Stack/data.zip");
  VOLCAST_REQUIRE_FORMAT("dicom");
  TempDir dir;
  auto rng = harden::seededRng();
  std::vector<double> zs;  // 8 slices 1 .. 2 mm apart, positions rounded to 0.1 mm: uneven steps
  for (double step = 1.0 + double(rng() % 1000) / 1000.0;; step += 0.0137) {
    zs.clear();
    for (int i = 0; i < 8; ++i)
      zs.push_back(std::round(10.0 * (5.0 + step * i)) / 10.0);
    if (std::fabs((zs[1] - zs[0]) - (zs[7] - zs[0]) / 7.0) > 1e-3) break;  // rounding shows
  }
  writeSeries(dir, zs);
  const auto r = harden::volcast({"info", "--json", dir.path().string()}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(contains(r.err, "not evenly spaced")) << r.err;
  EXPECT_TRUE(contains(r.err, "largest deviation")) << r.err;
  const double mean = (zs.back() - zs.front()) / 7.0;
  const std::size_t at = r.out.find("\"spacing\": [");
  ASSERT_NE(at, std::string::npos);
  double sx = 0, sy = 0, sz = 0;
  std::sscanf(r.out.c_str() + at, "\"spacing\": [%lf, %lf, %lf]", &sx, &sy, &sz);
  EXPECT_NEAR(sz, mean, 1e-4) << r.out;
}

TEST(HardenDicom, AMissingSliceIsRefusedNamingBothFiles) {
  VOLCAST_REQUIRE_DATASET(zip, "vtk-data/DICOM_Stack/data.zip");
  VOLCAST_REQUIRE_FORMAT("dicom");
  TempDir dir;
  writeSeries(dir, {0.0, 1.5, 3.0, 6.0, 7.5, 9.0});  // 4.5 is missing
  const auto r = harden::volcast({"info", dir.path().string()}, dir);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "missing slice")) << r.err;
  EXPECT_TRUE(contains(r.err, "s2.dcm") && contains(r.err, "s3.dcm")) << r.err;
}

TEST(HardenDicom, ATruncatedJpeg2000SliceGivesOneMessage) {
  VOLCAST_REQUIRE_DATASET(dir0, "TotalSegmentator/example_ct_dicom");
  VOLCAST_REQUIRE_FORMAT("dicom");
  TempDir dir;
  auto rng = harden::seededRng();
  const auto first = *fs::directory_iterator(dir0);
  const std::string bytes = harden::slurp(first.path().string());
  const std::size_t cut = bytes.size() / 2 + rng() % (bytes.size() / 3);  // inside the pixels
  iotest::writeBytes(dir.file("cut.dcm"), bytes.substr(0, cut));
  const auto r = harden::volcast({"info", dir.file("cut.dcm")}, dir);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "volcast: error: " + dir.file("cut.dcm"))) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line:\n" << r.err;
}

// A zip of one member of n zero bytes, deflated in chunks (little memory either way).
void writeZipOfZeros(const std::string& path, uint64_t n) {
  std::string data;
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, -15, 9, Z_DEFAULT_STRATEGY);
  const std::string chunk(1 << 20, '\0');
  uLong crc = crc32(0, nullptr, 0);
  std::string out(1 << 16, '\0');
  for (uint64_t done = 0; done < n;) {
    const uint64_t take = std::min<uint64_t>(chunk.size(), n - done);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(chunk.data()), uInt(take));
    done += take;
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(chunk.data()));
    z.avail_in = uInt(take);
    const int flush = done == n ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = reinterpret_cast<Bytef*>(out.data());
      z.avail_out = uInt(out.size());
      deflate(&z, flush);
      data.append(out.data(), out.size() - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  const auto le = [](uint64_t v, int bytes) {
    std::string s;
    for (int i = 0; i < bytes; ++i)
      s += char((v >> (8 * i)) & 0xff);
    return s;
  };
  const std::string name = "slice.dcm";
  const std::string common = le(20, 2) + le(0, 2) + le(8, 2) + le(0, 4) + le(crc, 4) +
                             le(data.size(), 4) + le(n, 4) + le(name.size(), 2) + le(0, 2);
  const std::string local = le(0x04034b50, 4) + common + name;
  const std::string central = le(0x02014b50, 4) + le(20, 2) + common + le(0, 2) + le(0, 2) +
                              le(0, 2) + le(0, 4) + le(0, 4) + name;
  const std::string end = le(0x06054b50, 4) + le(0, 4) + le(1, 2) + le(1, 2) +
                          le(central.size(), 4) + le(local.size() + data.size(), 4) + le(0, 2);
  iotest::writeBytes(path, local + data + central + end);
}

TEST(HardenDicom, AZipBombIsRefusedBeforeItIsExpanded) {
  VOLCAST_REQUIRE_FORMAT("dicom");
  TempDir dir;
  writeZipOfZeros(dir.file("bomb.zip"), uint64_t(500) << 20);  // ~500 KB holding 500 MB
  ASSERT_LT(fs::file_size(dir.file("bomb.zip")), 1u << 20);
  const auto r = harden::volcast({"info", dir.file("bomb.zip")}, dir);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "bomb.zip")) << r.err;
  EXPECT_LT(r.maxRssKb, memoryBudgetKb(100 * 1024)) << "expanded only a prefix";
  EXPECT_LT(r.seconds, kSanitized ? 10.0 : 3.0);
}

}  // namespace
}  // namespace volcast::harden
