// NIfTI-1/2 (headers written byte by byte here, independent of nifticlib) and FreeSurfer
// MGH/MGZ: orientation from sform/qform/Mdc preserved per voxel, scl_slope applied, byte order,
// .hdr/.img pairs; malformed headers and data.
#include <cmath>

#include "dist/part_box.h"
#include "io_test_util.h"
#include "test_seed.h"
#include "test_support.h"
#include "volcast/mapped_volume.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;
using iotest::worldOf;

// Little- or big-endian field writer into a fixed-size header.
class Bytes {
 public:
  Bytes(std::size_t n, bool big) : b_(n, '\0'), big_(big) {}
  template <class T>
  void put(std::size_t off, T v) {
    char tmp[sizeof(T)];
    std::memcpy(tmp, &v, sizeof(T));
    if (big_) std::reverse(tmp, tmp + sizeof(T));
    std::memcpy(&b_[off], tmp, sizeof(T));
  }
  void text(std::size_t off, const char* s, std::size_t n) { std::memcpy(&b_[off], s, n); }
  std::string& str() { return b_; }

 private:
  std::string b_;
  bool big_;
};

struct Nifti1 {
  int16_t dims[8] = {3, 1, 1, 1, 1, 1, 1, 1};
  int16_t datatype = 2, bitpix = 8;
  float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  float slope = 0, inter = 0;
  int16_t qform = 0, sform = 0;
  float srow[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  bool big = false;
  float voxOffset = 352;

  std::string header() const {
    Bytes h(352, big);
    h.put<int32_t>(0, 348);
    for (int i = 0; i < 8; ++i)
      h.put<int16_t>(40 + 2 * i, dims[i]);
    h.put<int16_t>(70, datatype);
    h.put<int16_t>(72, bitpix);
    for (int i = 0; i < 8; ++i)
      h.put<float>(76 + 4 * i, pixdim[i]);
    h.put<float>(108, voxOffset);
    h.put<float>(112, slope);
    h.put<float>(116, inter);
    h.put<int16_t>(252, qform);
    h.put<int16_t>(254, sform);
    for (int i = 0; i < 12; ++i)
      h.put<float>(280 + 4 * i, srow[i]);
    h.text(344, "n+1\0", 4);
    return h.str();
  }
};

TEST(Nifti, SformPermutationIsPreservedVoxelByVoxel) {
  VOLCAST_REQUIRE_FORMAT("nifti");
  TempDir dir;
  Nifti1 n;
  n.dims[1] = 4, n.dims[2] = 3, n.dims[3] = 2;
  n.datatype = 4, n.bitpix = 16;  // int16: each voxel holds its file index
  n.sform = 1;
  // i -> -S (3 mm), j -> +R (0.5 mm), k -> -A (2 mm): a permuted, partly flipped RAS file.
  const float srow[12] = {0, 0.5f, 0, 10, 0, 0, -2, 20, -3, 0, 0, 30};
  std::memcpy(n.srow, srow, sizeof srow);
  std::vector<int16_t> vox(24);
  for (int i = 0; i < 24; ++i)
    vox[std::size_t(i)] = int16_t(i);
  iotest::writeBytes(dir.file("p.nii"), n.header() + iotest::bytesOf(vox));
  std::vector<std::string> notes;
  const Volume v = iotest::load(dir.file("p.nii"), &notes);
  ASSERT_EQ(v.dims(), (Dims{3, 2, 4}));
  EXPECT_TRUE(iotest::anyContains(notes, "reoriented"));
  for (int64_t z = 0; z < 4; ++z)
    for (int64_t y = 0; y < 2; ++y)
      for (int64_t x = 0; x < 3; ++x) {
        const int idx = int(v.valueAt(x, y, z));
        const int i = idx % 4, j = idx / 4 % 3, k = idx / 12;
        // RAS world of the file voxel, then LPS.
        const double ras[3] = {0.5 * j + 10, -2.0 * k + 20, -3.0 * i + 30};
        const auto w = worldOf(v, x, y, z);
        EXPECT_NEAR(w[0], -ras[0], 1e-4);
        EXPECT_NEAR(w[1], -ras[1], 1e-4);
        EXPECT_NEAR(w[2], ras[2], 1e-4);
      }
}

// Ranged reads (mapVolumeFile: --mmap, and the distributed parts of python/tests/
// test_distributed.py): a .nii whose voxels the loader uses as stored maps in place with the
// loader's voxels and geometry; anything the loader would convert, swap or reorient is refused,
// naming the field.
TEST(Nifti, UncompressedLpsFilesMapInPlaceAsTheyLoad) {
  VOLCAST_REQUIRE_FORMAT("nifti");
  TempDir dir;
  const uint32_t seed = testing::testSeed();
  Nifti1 n;
  n.dims[1] = 7, n.dims[2] = 5, n.dims[3] = 3;
  n.datatype = 512, n.bitpix = 16;  // uint16
  n.sform = 1;
  // i -> L (-R, 0.8 mm), j -> P (-A, 1.5 mm), k -> S (2 mm): the renderer's own axes.
  const float lps[12] = {-0.8f, 0, 0, 10, 0, -1.5f, 0, 20, 0, 0, 2, 30};
  std::memcpy(n.srow, lps, sizeof lps);
  const Volume v = testing::randomVolume({7, 5, 3}, VoxelType::U16, seed, 0, 65535);
  const std::string data(reinterpret_cast<const char*>(v.data()), v.byteSize());
  const std::string path = dir.file("lps.nii");
  iotest::writeBytes(path, n.header() + data);
  const Volume loaded = iotest::load(path);
  for (const Volume& m : {mapNiftiVolume(path), mapVolumeFile(path, std::nullopt)}) {
    ASSERT_EQ(m.dims(), loaded.dims());
    ASSERT_EQ(m.type(), VoxelType::U16);
    EXPECT_EQ(std::memcmp(m.data(), loaded.data(), loaded.byteSize()), 0) << "seed " << seed;
    EXPECT_EQ(m.spacing, loaded.spacing);
    EXPECT_EQ(m.origin, loaded.origin);
    EXPECT_EQ(m.direction, loaded.direction);
  }
  // Analyze-style (no qform or sform): axes as they are, also in place.
  Nifti1 bare = n;
  bare.sform = 0;
  iotest::writeBytes(dir.file("bare.nii"), bare.header() + data);
  EXPECT_EQ(std::memcmp(mapNiftiVolume(dir.file("bare.nii")).data(), v.data(), v.byteSize()), 0);

  // A RAS file (the usual) and a sagittal one: the loader flips x and y, or permutes the axes, so
  // they do not map as a Volume, but as an OrientedView whose reoriented copy (the distributed
  // parts') is the loaded volume.
  const float rasRows[12] = {0.8f, 0, 0, 10, 0, 1.5f, 0, 20, 0, 0, 2, 30};
  // i -> A, j -> S, k -> L: the loader's x is the file's k, reversed (RAS x is R).
  const float sagittalRows[12] = {0, 0, -2, 10, 0.8f, 0, 0, 20, 0, 1.5f, 0, 30};
  for (const auto* rows : {rasRows, sagittalRows}) {
    Nifti1 reoriented = n;
    std::memcpy(reoriented.srow, rows, sizeof rasRows);
    iotest::writeBytes(dir.file("reoriented.nii"), reoriented.header() + data);
    const Volume want = iotest::load(dir.file("reoriented.nii"));
    const OrientedView view = mapNiftiOriented(dir.file("reoriented.nii"));
    EXPECT_FALSE(view.identity());
    ASSERT_EQ(view.loadedDims(), want.dims());
    EXPECT_EQ(view.voxels.spacing, want.spacing);
    EXPECT_EQ(view.voxels.origin, want.origin);
    EXPECT_EQ(view.voxels.direction, want.direction);
    const Volume copied = dist::copyPart(view, {{0, 0, 0}, want.dims()});
    EXPECT_EQ(std::memcmp(copied.data(), want.data(), want.byteSize()), 0) << "seed " << seed;
  }
  EXPECT_EQ(mapNiftiOriented(dir.file("reoriented.nii")).loadedAxis, (std::array<int, 3>{1, 2, 0}));

  const auto refused = [&](Nifti1 h, const std::string& payload, const std::string& field) {
    iotest::writeBytes(dir.file("r.nii"), h.header() + payload);
    expectBadInput([&] { mapNiftiVolume(dir.file("r.nii")); }, {"r.nii", field});
  };
  Nifti1 ras = n;  // the usual RAS file: the loader flips x and y
  const float rasRow[12] = {0.8f, 0, 0, 10, 0, 1.5f, 0, 20, 0, 0, 2, 30};
  std::memcpy(ras.srow, rasRow, sizeof rasRow);
  refused(ras, data, "orientation");
  Nifti1 scaled = n;
  scaled.slope = 2;
  refused(scaled, data, "scl_slope");
  Nifti1 big = n;
  big.big = true;
  refused(big, data, "byte order");
  Nifti1 wide = n;
  wide.datatype = 8, wide.bitpix = 32;  // int32: the loader converts it
  refused(wide, data + data, "datatype");
  Nifti1 series = n;
  series.dims[0] = 4, series.dims[4] = 2;
  refused(series, data + data, "dim");
  refused(n, data.substr(0, 10), "file size");
  iotest::writeBytes(dir.file("z.nii"), iotest::compress(n.header() + data));
  expectBadInput([&] { mapNiftiVolume(dir.file("z.nii")); }, {"z.nii", "encoding"});
}

TEST(Nifti, ScaleSlopeBigEndianGzipAndPairs) {
  VOLCAST_REQUIRE_FORMAT("nifti");
  TempDir dir;
  Nifti1 n;
  n.dims[1] = 3, n.dims[2] = 2;
  n.dims[0] = 2;
  n.datatype = 512, n.bitpix = 16;  // uint16
  n.slope = 0.5f, n.inter = -10;
  n.big = true;
  n.pixdim[1] = 0.8f, n.pixdim[2] = 1.2f;
  std::string data;
  for (uint16_t x : {0, 1, 2, 300, 4000, 65535})
    data += char(x >> 8), data += char(x & 0xff);
  iotest::writeBytes(dir.file("s.nii.gz"), iotest::compress(n.header() + data));
  std::vector<std::string> notes;
  const Volume v = iotest::load(dir.file("s.nii.gz"), &notes);
  ASSERT_EQ(v.type(), VoxelType::F32);
  EXPECT_FLOAT_EQ(float(v.valueAt(0, 1, 0)), 300 * 0.5f - 10);
  EXPECT_FLOAT_EQ(float(v.valueAt(2, 1, 0)), 65535 * 0.5f - 10);
  EXPECT_FLOAT_EQ(v.spacing[0], 0.8f);
  EXPECT_TRUE(iotest::anyContains(notes, "no qform or sform"));
  // Integer slope/intercept keeping an exact type: i16.
  n.slope = 1, n.inter = -1024, n.big = false, n.datatype = 2, n.bitpix = 8;
  iotest::writeBytes(dir.file("hu.nii"), n.header() + std::string("\x00\x01\x02\x03\x04\xff", 6));
  const Volume hu = iotest::load(dir.file("hu.nii"));
  EXPECT_EQ(hu.type(), VoxelType::I16);
  EXPECT_EQ(hu.valueAt(2, 1, 0), 255 - 1024);
  // .hdr + .img pair (NIfTI-1 "ni1"): data at vox_offset 0 of the .img.
  Nifti1 pair = n;
  pair.slope = 0;
  pair.voxOffset = 0;
  std::string h = pair.header().substr(0, 348);
  std::memcpy(&h[344], "ni1\0", 4);
  iotest::writeBytes(dir.file("a.hdr"), h);
  iotest::writeBytes(dir.file("a.img"), std::string("\x05\x06\x07\x08\x09\x0a", 6));
  EXPECT_EQ(iotest::load(dir.file("a.hdr")).valueAt(2, 1, 0), 10);
  std::remove(dir.file("a.img").c_str());
  expectBadInput([&] { iotest::load(dir.file("a.hdr")); }, {"a.hdr", "image file"});
}

TEST(Nifti, Nifti2AndWideTypes) {
  VOLCAST_REQUIRE_FORMAT("nifti");
  TempDir dir;
  Bytes h(544, false);
  h.put<int32_t>(0, 540);
  h.text(4, "n+2\0\r\n\032\n", 8);
  h.put<int16_t>(12, 64);  // float64
  h.put<int16_t>(14, 64);
  const int64_t dims[8] = {3, 2, 2, 1, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i)
    h.put<int64_t>(16 + 8 * i, dims[i]);
  for (int i = 0; i < 8; ++i)
    h.put<double>(104 + 8 * i, 1.0);
  h.put<int64_t>(168, 544);
  h.put<int32_t>(348, 1);                                         // sform_code
  const double srow[12] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  // i -> left (x reversed)
  for (int i = 0; i < 12; ++i)
    h.put<double>(400 + 8 * i, srow[i]);
  const std::vector<double> vox{1.25, 2.5, -3.75, 1e100};
  iotest::writeBytes(dir.file("n2.nii"), h.str() + iotest::bytesOf(vox));
  std::vector<std::string> notes;
  const Volume v = iotest::load(dir.file("n2.nii"), &notes);
  EXPECT_EQ(v.type(), VoxelType::F32);
  // RAS i -> -R = +L: in LPS already along +x, so no flip of x; y (RAS +A) is reversed.
  // Output (x, y) is file (x, 1 - y).
  EXPECT_FLOAT_EQ(float(v.valueAt(0, 1, 0)), 1.25f);
  EXPECT_FLOAT_EQ(float(v.valueAt(1, 1, 0)), 2.5f);
  EXPECT_FLOAT_EQ(float(v.valueAt(0, 0, 0)), -3.75f);
  EXPECT_TRUE(std::isinf(v.valueAt(1, 0, 0)));  // 1e100 is beyond float
  EXPECT_TRUE(iotest::anyContains(notes, "float64"));
}

TEST(Nifti, MalformedHeadersAndData) {
  VOLCAST_REQUIRE_FORMAT("nifti");
  TempDir dir;
  auto write = [&](const std::string& name, const Nifti1& n, const std::string& data) {
    iotest::writeBytes(dir.file(name), n.header() + data);
    return dir.file(name);
  };
  Nifti1 n;
  n.dims[1] = 4, n.dims[2] = 4, n.dims[3] = 4;
  const std::string d64(64, 'x');
  expectBadInput([&] { iotest::load(write("trunc.nii", n, d64.substr(0, 40))); },
                 {"trunc.nii", "data", "64 bytes", "40 bytes"});
  Nifti1 lie = n;
  lie.dims[1] = 30000, lie.dims[2] = 30000, lie.dims[3] = 30000;
  expectBadInput([&] { iotest::load(write("lie.nii", lie, d64)); }, {"lie.nii", "data"});
  Nifti1 neg = n;
  neg.dims[2] = -4;
  expectBadInput([&] { iotest::load(write("neg.nii", neg, d64)); }, {"neg.nii", "dim", "positive"});
  Nifti1 zero = n;
  zero.dims[3] = 0;
  expectBadInput([&] { iotest::load(write("zero.nii", zero, d64)); }, {"zero.nii", "dim"});
  Nifti1 rank = n;
  rank.dims[0] = 9;
  expectBadInput([&] { iotest::load(write("rank.nii", rank, d64)); }, {"rank.nii", "dim[0]"});
  Nifti1 rgb = n;
  rgb.datatype = 128, rgb.bitpix = 24;
  expectBadInput([&] { iotest::load(write("rgb.nii", rgb, d64)); }, {"rgb.nii", "datatype", "RGB"});
  Nifti1 off = n;
  off.voxOffset = 10;
  expectBadInput([&] { iotest::load(write("off.nii", off, d64)); }, {"off.nii", "vox_offset"});
  std::string bad = n.header() + d64;
  bad[0] = 0x11;
  iotest::writeBytes(dir.file("size.nii"), bad);
  expectBadInput([&] { iotest::load(dir.file("size.nii")); }, {"size.nii", "sizeof_hdr"});
  // Broken and truncated gzip.
  Nifti1 big = n;
  big.dims[1] = 64, big.dims[2] = 64, big.dims[3] = 1;
  iotest::writeBytes(dir.file("c.nii.gz"), iotest::compress(big.header()).substr(0, 30));
  expectBadInput([&] { iotest::load(dir.file("c.nii.gz")); }, {"c.nii.gz"});
  std::string gz = iotest::compress(big.header() + std::string(64 * 64, 'q'));
  iotest::writeBytes(dir.file("broken.nii.gz"), iotest::brokenDeflate(gz));
  expectBadInput(
      [&] {
        iotest::load(dir.file("broken.nii.gz"), nullptr, [] {
          LoadOptions o;
          o.format = "nifti";
          return o;
        }());
      },
      {"broken.nii.gz", "gzip data"});
  iotest::writeBytes(dir.file("cut.nii.gz"), gz.substr(0, gz.size() - 20));
  expectBadInput([&] { iotest::load(dir.file("cut.nii.gz")); }, {"cut.nii.gz", "gzip data"});
}

// MGH: big-endian header of 284 bytes then voxels.
std::string mghHeader(int32_t w, int32_t h, int32_t d, int32_t type, int32_t frames, bool goodRas,
                      const float spacing[3], const float mdc[9], const float c[3]) {
  Bytes b(284, true);
  b.put<int32_t>(0, 1);
  b.put<int32_t>(4, w);
  b.put<int32_t>(8, h);
  b.put<int32_t>(12, d);
  b.put<int32_t>(16, frames);
  b.put<int32_t>(20, type);
  b.put<int16_t>(28, goodRas ? 1 : 0);
  for (int i = 0; i < 3; ++i)
    b.put<float>(30 + 4 * i, spacing[i]);
  for (int i = 0; i < 9; ++i)
    b.put<float>(42 + 4 * i, mdc[i]);
  for (int i = 0; i < 3; ++i)
    b.put<float>(78 + 4 * i, c[i]);
  return b.str();
}

TEST(Mgh, LiaConformedGeometryAndCentre) {
  TempDir dir;
  const float sp[3] = {1, 2, 3};
  const float lia[9] = {-1, 0, 0, 0, 0, -1, 0, 1, 0};  // x_ras, y_ras, z_ras (LIA)
  const float c[3] = {5, -7, 11};
  std::string data;
  for (int i = 0; i < 4 * 4 * 4; ++i)
    data += char(0), data += char(i);  // int16 big-endian = file index
  const std::string file = mghHeader(4, 4, 4, 4, 1, true, sp, lia, c) + data;
  iotest::writeBytes(dir.file("a.mgh"), file);
  iotest::writeBytes(dir.file("a.mgz"), iotest::compress(file));
  for (const char* name : {"a.mgh", "a.mgz"}) {
    const Volume v = iotest::load(dir.file(name));
    ASSERT_EQ(v.type(), VoxelType::I16);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(v.direction[a * 3 + a], 1.0f, 1e-6);
    // FreeSurfer: RAS = Mdc * diag(spacing) * (ijk - dims/2) + c_ras.
    for (int64_t z = 0; z < v.dims().z; ++z)
      for (int64_t y = 0; y < v.dims().y; ++y)
        for (int64_t x = 0; x < v.dims().x; ++x) {
          const int idx = int(v.valueAt(x, y, z));
          const double ijk[3] = {double(idx % 4) - 2, double(idx / 4 % 4) - 2,
                                 double(idx / 16) - 2};
          double ras[3];
          for (int r = 0; r < 3; ++r)
            ras[r] = c[r] + lia[0 * 3 + r] * sp[0] * ijk[0] + lia[1 * 3 + r] * sp[1] * ijk[1] +
                     lia[2 * 3 + r] * sp[2] * ijk[2];
          const auto w = worldOf(v, x, y, z);
          ASSERT_NEAR(w[0], -ras[0], 1e-4) << name;
          ASSERT_NEAR(w[1], -ras[1], 1e-4);
          ASSERT_NEAR(w[2], ras[2], 1e-4);
        }
  }
}

TEST(Mgh, MalformedHeadersAndData) {
  TempDir dir;
  const float sp[3] = {1, 1, 1}, mdc[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, c[3] = {0, 0, 0};
  const std::string data(8, 'x');
  auto write = [&](const std::string& name, const std::string& bytes) {
    iotest::writeBytes(dir.file(name), bytes);
    return dir.file(name);
  };
  expectBadInput(
      [&] { iotest::load(write("t.mgh", mghHeader(2, 2, 2, 0, 1, true, sp, mdc, c) + "abc")); },
      {"t.mgh", "data", "8 bytes"});
  expectBadInput(
      [&] { iotest::load(write("ty.mgh", mghHeader(2, 2, 2, 6, 1, true, sp, mdc, c) + data)); },
      {"ty.mgh", "type", "6"});
  expectBadInput(
      [&] { iotest::load(write("z.mgh", mghHeader(2, 0, 2, 0, 1, true, sp, mdc, c) + data)); },
      {"z.mgh", "dimensions", "positive"});
  expectBadInput(
      [&] { iotest::load(write("n.mgh", mghHeader(2, -5, 2, 0, 1, true, sp, mdc, c) + data)); },
      {"n.mgh", "dimensions"});
  expectBadInput(
      [&] {
        iotest::load(
            write("h.mgz",
                  iotest::compress(mghHeader(40000, 40000, 40000, 0, 1, true, sp, mdc, c) + data)));
      },
      {"h.mgz", "dimensions", "can hold"});
  expectBadInput(
      [&] {
        iotest::load(write("s.mgh", mghHeader(2, 2, 2, 0, 1, true, sp, mdc, c).substr(0, 100)));
      },
      {"s.mgh", "header"});
  const std::string gz = iotest::compress(mghHeader(2, 2, 2, 0, 1, true, sp, mdc, c) + data);
  expectBadInput([&] { iotest::load(write("b.mgz", iotest::brokenDeflate(gz))); },
                 {"b.mgz", "gzip data"});
  // Frames beyond the first are noted and skipped.
  std::vector<std::string> notes;
  write("f.mgh", mghHeader(2, 2, 2, 0, 3, true, sp, mdc, c) + data + data + data);
  EXPECT_EQ(iotest::load(dir.file("f.mgh"), &notes).dims(), (Dims{2, 2, 2}));
  EXPECT_TRUE(iotest::anyContains(notes, "3 frames"));
}

}  // namespace
}  // namespace volcast
