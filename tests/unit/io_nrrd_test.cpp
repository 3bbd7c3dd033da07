// NRRD: voxel-identical round trips (raw, gzip, detached) for every voxel type with oblique
// geometry; the header variants real files use; and malformed input, each a clear error.
#include <random>

#include "io_test_util.h"
#include "test_support.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;

Volume randomOblique(VoxelType t, uint32_t seed) {
  Volume v = testing::randomVolume({13, 7, 5}, t, seed, t == VoxelType::I16 ? -30000 : 0,
                                   t == VoxelType::F32 ? 1e6 : (t == VoxelType::U8 ? 255 : 30000));
  v.spacing = {0.75f, 1.5f, 2.25f};
  v.origin = {-12.5f, 40.25f, 3.0f};
  // A small rotation about z: oblique but already nearest the identity permutation.
  const float c = std::cos(0.2f), s = std::sin(0.2f);
  v.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
  return v;
}

void expectSameVoxelsAndGeometry(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims(), b.dims());
  ASSERT_EQ(a.type(), b.type());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0) << "voxels differ";
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.spacing[i], b.spacing[i], 1e-6f * a.spacing[i]);
    EXPECT_NEAR(a.origin[i], b.origin[i], 1e-5f);
  }
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(a.direction[i], b.direction[i], 1e-6f);
}

// A fresh name per round trip: a process never writes over a file it has read
// (volcast/output_file.h).
TEST(NrrdRoundTrip, EveryTypeAndEncodingIsVoxelIdentical) {
  TempDir dir;
  uint32_t seed = 1;
  int round = 0;
  for (VoxelType t : {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32}) {
    const Volume v = randomOblique(t, seed++);
    for (NrrdEncoding e : {NrrdEncoding::Raw, NrrdEncoding::Gzip}) {
      for (const char* ext : {".nrrd", ".nhdr"}) {
        std::string name = "v";  // appended: GCC 12's -Wrestrict false positive on "v" + ...
        name += std::to_string(round++) + ext;
        const std::string path = dir.file(name);
        writeNrrd(path, v, e);
        SCOPED_TRACE(std::string(toString(t)) + " " + name +
                     (e == NrrdEncoding::Gzip ? " gzip" : " raw"));
        expectSameVoxelsAndGeometry(v, iotest::load(path));
      }
    }
  }
}

TEST(NrrdRoundTrip, RealDatasetsConvertAndReloadIdentically) {
  VOLCAST_REQUIRE_DATASET(flair, "niivue/FLAIR.nrrd");
  VOLCAST_REQUIRE_DATASET(headsq, "vtk-data/headsq/quarter.nhdr");
  TempDir dir;
  for (const std::string& path : {flair, headsq}) {
    const Volume v = iotest::load(path);
    const std::string out = dir.file(std::filesystem::path(path).stem().string() + ".nrrd");
    writeNrrd(out, v, NrrdEncoding::Gzip);
    std::vector<std::string> notes;
    const Volume back = iotest::load(out, &notes);
    expectSameVoxelsAndGeometry(v, back);
    EXPECT_TRUE(notes.empty()) << "a normalised file needs no reorientation: " << notes[0];
  }
}

// A header ending in the blank line that separates it from attached data.
std::string header(const std::string& fields) {
  return "NRRD0004\n" + fields + "\n\n";
}

TEST(NrrdHeaders, MultiFileDetachedSlicesWithPatternAndList) {
  TempDir dir;
  const Volume v = testing::randomVolume({6, 5, 4}, VoxelType::I16, 9, -1000, 1000);
  const std::size_t slice = 6 * 5 * 2;
  for (int z = 0; z < 4; ++z) {
    iotest::writeBytes(dir.file("s." + std::to_string(z + 1)),
                       std::string(reinterpret_cast<const char*>(v.data()) + z * slice, slice));
  }
  iotest::writeBytes(dir.file("p.nhdr"),
                     header("dimension: 3\nsizes: 6 5 4\ntype: short\nendian: little\n"
                            "encoding: raw\nspacings: 2 3 4\ndata file: s.%d 1 4 1"));
  Volume a = iotest::load(dir.file("p.nhdr"));
  EXPECT_EQ(std::memcmp(a.data(), v.data(), v.byteSize()), 0);
  EXPECT_FLOAT_EQ(a.spacing[2], 4.0f);
  iotest::writeBytes(dir.file("l.nhdr"),
                     header("dimension: 3\nsizes: 6 5 4\ntype: int16\nendian: little\n"
                            "encoding: raw\ndata file: LIST\ns.1\ns.2\ns.3\ns.4"));
  Volume b = iotest::load(dir.file("l.nhdr"));
  EXPECT_EQ(std::memcmp(b.data(), v.data(), v.byteSize()), 0);
  // The same slices gzip'd one by one.
  for (int z = 0; z < 4; ++z) {
    iotest::writeBytes(
        dir.file("g." + std::to_string(z + 1)),
        iotest::compress(std::string(reinterpret_cast<const char*>(v.data()) + z * slice, slice)));
  }
  iotest::writeBytes(dir.file("g.nhdr"),
                     header("dimension: 3\nsizes: 6 5 4\ntype: short\nendian: little\n"
                            "encoding: gzip\ndata file: g.%d 1 4"));
  Volume c = iotest::load(dir.file("g.nhdr"));
  EXPECT_EQ(std::memcmp(c.data(), v.data(), v.byteSize()), 0);
}

TEST(NrrdHeaders, EncodingsEndianSkipsAndWideTypes) {
  TempDir dir;
  // Big-endian uint16 after two text lines and 3 bytes (line skip + byte skip).
  std::string be;
  for (uint16_t x : {1, 2, 300, 65535, 7, 8, 9, 10})
    be += char(x >> 8), be += char(x & 0xff);
  iotest::writeBytes(dir.file("be.raw"), "junk line\nmore\nXYZ" + be);
  iotest::writeBytes(dir.file("be.nhdr"), header("dimension: 3\nsizes: 2 2 2\ntype: ushort\n"
                                                 "endian: big\nencoding: raw\nline skip: 2\n"
                                                 "byte skip: 3\ndata file: be.raw"));
  Volume a = iotest::load(dir.file("be.nhdr"));
  EXPECT_EQ(a.valueAt(0, 1, 0), 300);
  EXPECT_EQ(a.valueAt(1, 1, 0), 65535);
  // byte skip -1: the data are the file's last bytes.
  iotest::writeBytes(dir.file("tail.nhdr"), header("dimension: 3\nsizes: 2 2 2\ntype: ushort\n"
                                                   "endian: big\nencoding: raw\nbyte skip: -1\n"
                                                   "data file: be.raw"));
  EXPECT_EQ(iotest::load(dir.file("tail.nhdr")).valueAt(1, 1, 1), 10);
  // ASCII and hex attached; int32 converted to f32 with a note; 2D padded to one slice.
  iotest::writeBytes(dir.file("a.nrrd"), header("dimension: 2\nsizes: 3 2\ntype: int\n"
                                                "encoding: ascii") +
                                             "1 -2 3\n4 5 100000\n");
  std::vector<std::string> notes;
  Volume b = iotest::load(dir.file("a.nrrd"), &notes);
  EXPECT_EQ(b.dims(), (Dims{3, 2, 1}));
  EXPECT_EQ(b.type(), VoxelType::F32);
  EXPECT_EQ(b.valueAt(2, 1, 0), 100000);
  EXPECT_EQ(b.valueAt(1, 0, 0), -2);
  EXPECT_TRUE(iotest::anyContains(notes, "int32 voxels converted to f32"));
  iotest::writeBytes(dir.file("h.nrrd"), header("dimension: 3\nsizes: 2 1 2\ntype: uchar\n"
                                                "encoding: hex") +
                                             "00ff\n7F 10\n");
  Volume h = iotest::load(dir.file("h.nrrd"));
  EXPECT_EQ(h.valueAt(1, 0, 0), 255);
  EXPECT_EQ(h.valueAt(0, 0, 1), 127);
  // A 4D file with a size-1 leading axis (no space directions on it) is a scalar volume.
  std::vector<double> d64{1.5, -2.5, 3.25, 4e10};
  iotest::writeBytes(dir.file("d.nrrd"),
                     header("dimension: 4\nsizes: 1 2 2 1\ntype: double\nendian: little\n"
                            "encoding: raw\nspace: RAS\nspace directions: none (1,0,0) "
                            "(0,1,0) (0,0,1)\nspace origin: (10,20,30)") +
                         iotest::bytesOf(d64));
  Volume d = iotest::load(dir.file("d.nrrd"), &notes);
  EXPECT_EQ(d.dims(), (Dims{2, 2, 1}));
  // RAS: x and y both reversed; output (x, y) is file (1 - x, 1 - y).
  EXPECT_FLOAT_EQ(float(d.valueAt(1, 1, 0)), 1.5f);
  EXPECT_FLOAT_EQ(float(d.valueAt(1, 0, 0)), 3.25f);
  EXPECT_FLOAT_EQ(float(d.valueAt(0, 0, 0)), 4e10f);
  EXPECT_FLOAT_EQ(d.origin[0], -11.0f);
  EXPECT_FLOAT_EQ(d.origin[1], -21.0f);
  EXPECT_FLOAT_EQ(d.origin[2], 30.0f);
}

TEST(NrrdHeaders, OrientationOfAPermutedRasFileIsNotMirrored) {
  TempDir dir;
  // File axes: i -> anterior (RAS +y), j -> right (-x... here +x is R), k -> superior.
  std::vector<uint8_t> vox(3 * 4 * 2);
  for (std::size_t i = 0; i < vox.size(); ++i)
    vox[i] = uint8_t(i);
  iotest::writeBytes(dir.file("p.nrrd"),
                     header("dimension: 3\nsizes: 3 4 2\ntype: uchar\nencoding: raw\n"
                            "space: right-anterior-superior\n"
                            "space directions: (0,2,0) (1,0,0) (0,0,3)\n"
                            "space origin: (5,6,7)") +
                         iotest::bytesOf(vox));
  const Volume v = iotest::load(dir.file("p.nrrd"));
  // In LPS the file's i axis points to -y (posterior is +y) and j to -x: both are swapped
  // into place and reversed. Output x (left) = file j reversed, output y = file i reversed.
  EXPECT_EQ(v.dims(), (Dims{4, 3, 2}));
  EXPECT_FLOAT_EQ(v.spacing[0], 1.0f);
  EXPECT_FLOAT_EQ(v.spacing[1], 2.0f);
  for (int64_t z = 0; z < 2; ++z)
    for (int64_t y = 0; y < 3; ++y)
      for (int64_t x = 0; x < 4; ++x) {
        const int64_t i = 2 - y, j = 3 - x;
        EXPECT_EQ(v.valueAt(x, y, z), double(i + 3 * j + 12 * z));
      }
  // Voxel (0,0,0) is file (2,3,0): RAS (5 + 3, 6 + 4, 7) -> LPS (-8, -10, 7).
  EXPECT_FLOAT_EQ(v.origin[0], -8.0f);
  EXPECT_FLOAT_EQ(v.origin[1], -10.0f);
  EXPECT_FLOAT_EQ(v.origin[2], 7.0f);
}

TEST(NrrdMalformed, EveryDefectIsABadInputNamingFileAndField) {
  TempDir dir;
  const std::string base = "dimension: 3\ntype: uchar\nencoding: raw\n";
  auto attached = [&](const std::string& name, const std::string& fields, const std::string& data) {
    iotest::writeBytes(dir.file(name), header(fields) + data);
    return dir.file(name);
  };
  const std::string eight(8, 'x');
  // Truncated data: 2x2x2 expected, 5 bytes present.
  std::string f = attached("trunc.nrrd", base + "sizes: 2 2 2", "abcde");
  expectBadInput([&] { iotest::load(f); }, {"trunc.nrrd", "data", "8 bytes", "5 bytes"});
  // A header that lies about size: 1000^3 in 8 bytes; gzip: 10^9 from a 30-byte stream.
  f = attached("lie.nrrd", base + "sizes: 1000 1000 1000", eight);
  expectBadInput([&] { iotest::load(f); }, {"lie.nrrd", "data", "1000000000 bytes"});
  f = attached("liegz.nrrd", "dimension: 3\ntype: uchar\nencoding: gzip\nsizes: 1000 1000 1000",
               iotest::compress(eight));
  expectBadInput([&] { iotest::load(f); }, {"liegz.nrrd", "sizes", "can hold"});
  // Negative, zero and huge dims.
  f = attached("neg.nrrd", base + "sizes: 2 -2 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"neg.nrrd", "sizes", "positive"});
  f = attached("zero.nrrd", base + "sizes: 2 0 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"zero.nrrd", "sizes", "positive"});
  f = attached("huge.nrrd", base + "sizes: 4294967296 2 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"huge.nrrd", "sizes", "2^31"});
  f = attached("overflow.nrrd", base + "sizes: 2000000000 2000000000 2000000000", eight);
  expectBadInput([&] { iotest::load(f); }, {"overflow.nrrd"});
  f = attached("nonint.nrrd", base + "sizes: 2 two 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"nonint.nrrd", "sizes", "'2 two 2'"});
  // Unknown type, missing fields, wrong counts.
  f = attached("type.nrrd", "dimension: 3\ntype: quaternion\nencoding: raw\nsizes: 2 2 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"type.nrrd", "type", "'quaternion'"});
  f = attached("count.nrrd", base + "sizes: 2 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"count.nrrd", "sizes", "3 sizes"});
  f = attached("endian.nrrd", "dimension: 3\ntype: short\nencoding: raw\nsizes: 2 2 1", eight);
  expectBadInput([&] { iotest::load(f); }, {"endian.nrrd", "endian"});
  f = attached("enc.nrrd", "dimension: 3\ntype: uchar\nencoding: bzip2\nsizes: 2 2 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"enc.nrrd", "encoding", "'bzip2'"});
  f = attached("vec.nrrd",
               "dimension: 4\ntype: uchar\nencoding: raw\nsizes: 3 2 2 2\n"
               "kinds: RGB-color domain domain domain",
               std::string(24, 'x'));
  expectBadInput([&] { iotest::load(f); }, {"vec.nrrd", "sizes", "scalar volume"});
  f = attached("dirs.nrrd",
               base + "sizes: 2 2 2\nspace: LPS\nspace directions: (1,0,0) (0,0,0) (0,0,1)", eight);
  expectBadInput([&] { iotest::load(f); }, {"dirs.nrrd", "space directions"});
  f = attached("dirs2.nrrd", base + "sizes: 2 2 2\nspace: LPS\nspace directions: (1,0,0) (0,1",
               eight);
  expectBadInput([&] { iotest::load(f); }, {"dirs2.nrrd", "space directions"});
  f = attached("space.nrrd", base + "sizes: 2 2 2\nspace: martian", eight);
  expectBadInput([&] { iotest::load(f); }, {"space.nrrd", "space", "'martian'"});
  f = attached("line.nrrd", base + "sizes 2 2 2", eight);
  expectBadInput([&] { iotest::load(f); }, {"line.nrrd", "header line"});
  iotest::writeBytes(dir.file("magic.nrrd"), "NRRX0004\n");
  expectBadInput([&] { iotest::load(dir.file("magic.nrrd")); }, {"magic.nrrd", "magic"});
  // Broken and truncated gzip.
  std::string gz = iotest::compress(std::string(4096, 'a') + std::string(4096, 'b'));
  const std::string broken = iotest::brokenDeflate(gz);
  f = attached("broken.nrrd", "dimension: 3\ntype: uchar\nencoding: gzip\nsizes: 16 16 32", broken);
  expectBadInput([&] { iotest::load(f); }, {"broken.nrrd", "gzip data"});
  f = attached("cut.nrrd", "dimension: 3\ntype: uchar\nencoding: gzip\nsizes: 16 16 32",
               gz.substr(0, gz.size() / 2));
  expectBadInput([&] { iotest::load(f); }, {"cut.nrrd", "gzip data"});
  f = attached("short.nrrd", "dimension: 3\ntype: uchar\nencoding: gzip\nsizes: 16 16 33", gz);
  expectBadInput([&] { iotest::load(f); }, {"short.nrrd", "gzip data", "8448 bytes"});
  // Missing detached file; a pattern naming more files than exist.
  iotest::writeBytes(dir.file("missing.nhdr"),
                     header(base + "sizes: 2 2 2\ndata file: nothere.raw"));
  expectBadInput([&] { iotest::load(dir.file("missing.nhdr")); },
                 {"missing.nhdr", "data file", "nothere.raw"});
  iotest::writeBytes(dir.file("s.1"), "abcd");
  iotest::writeBytes(dir.file("pat.nhdr"), header(base + "sizes: 2 2 2\ndata file: s.%d 1 2 1"));
  expectBadInput([&] { iotest::load(dir.file("pat.nhdr")); }, {"pat.nhdr", "data file", "s.2"});
  iotest::writeBytes(dir.file("pat2.nhdr"), header(base + "sizes: 2 2 2\ndata file: s.%s 1 2 1"));
  expectBadInput([&] { iotest::load(dir.file("pat2.nhdr")); }, {"pat2.nhdr", "data file", "%d"});
  // No blank line before attached data: the header never ends.
  iotest::writeBytes(dir.file("noblank.nrrd"), "NRRD0004\n" + base + "sizes: 2 2 2");
  expectBadInput([&] { iotest::load(dir.file("noblank.nrrd")); }, {"noblank.nrrd", "header"});
}

}  // namespace
}  // namespace volcast
