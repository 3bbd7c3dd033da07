// Raw volumes (flags, a JSON sidecar, dims in the name; copy-on-write mapping) and vtk.js
// HttpDataSetReader folders; malformed input for both.
#include "io_test_util.h"
#include "test_support.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;

TEST(Raw, FlagsSidecarAndFileName) {
  TempDir dir;
  const Volume v = testing::randomVolume({5, 4, 3}, VoxelType::U16, 11, 0, 65535);
  const std::string data(reinterpret_cast<const char*>(v.data()), v.byteSize());
  iotest::writeBytes(dir.file("a.raw"), "HDR" + data);
  RawParams p;
  p.dims = {5, 4, 3};
  p.type = VoxelType::U16;
  p.headerBytes = 3;  // odd: cannot be mapped in place for u16, read instead
  p.spacing = {1, 2, 3};
  const Volume a = loadRaw(dir.file("a.raw"), p);
  EXPECT_EQ(std::memcmp(a.data(), v.data(), v.byteSize()), 0);
  EXPECT_FLOAT_EQ(a.spacing[2], 3.0f);
  // Sidecar with a big-endian int32 file: converted to f32.
  std::string be;
  for (int32_t x : {-7, 1 << 20, 3, 4}) {
    const auto u = uint32_t(x);
    for (int s = 24; s >= 0; s -= 8)
      be += char((u >> s) & 0xff);
  }
  iotest::writeBytes(dir.file("b.bin"), be);
  iotest::writeBytes(
      dir.file("b.bin.json"),
      R"({"dims": [2, 2, 1], "type": "int32", "endian": "big", "spacing": [0.5, 0.5, 1], "origin": [1, 2, 3]})");
  std::vector<std::string> notes;
  const Volume b = iotest::load(dir.file("b.bin"), &notes);
  EXPECT_EQ(b.type(), VoxelType::F32);
  EXPECT_EQ(b.valueAt(0, 0, 0), -7);
  EXPECT_EQ(b.valueAt(1, 0, 0), 1 << 20);
  EXPECT_FLOAT_EQ(b.origin[1], 2.0f);
  EXPECT_TRUE(iotest::anyContains(notes, "int32"));
  // Dims and type from the name (the kan_inr convention).
  iotest::writeBytes(dir.file("thing_5x4x3_uint16.raw"), data);
  const Volume c = iotest::load(dir.file("thing_5x4x3_uint16.raw"), &notes);
  EXPECT_EQ(std::memcmp(c.data(), v.data(), v.byteSize()), 0);
}

TEST(Raw, MappedVoxelsAreCopyOnWrite) {
  TempDir dir;
  const std::string data(64, '\x05');
  iotest::writeBytes(dir.file("m_4x4x4_uint8.raw"), data);
  Volume v = iotest::load(dir.file("m_4x4x4_uint8.raw"));
  v.mutableAs<uint8_t>()[0] = 99;  // must not reach the file
  EXPECT_EQ(iotest::readBytes(dir.file("m_4x4x4_uint8.raw")), data);
  EXPECT_EQ(iotest::load(dir.file("m_4x4x4_uint8.raw")).valueAt(0, 0, 0), 5);
}

TEST(Raw, MalformedDescriptions) {
  TempDir dir;
  iotest::writeBytes(dir.file("x.raw"), std::string(60, 'a'));
  RawParams p;
  p.dims = {4, 4, 4};
  expectBadInput([&] { loadRaw(dir.file("x.raw"), p); }, {"x.raw", "file size", "60 bytes"});
  p.dims = {4, 0, 4};
  expectBadInput([&] { loadRaw(dir.file("x.raw"), p); }, {"x.raw", "positive"});
  p.dims = {-4, 4, 4};
  expectBadInput([&] { loadRaw(dir.file("x.raw"), p); }, {"x.raw", "positive"});
  p.dims = {1 << 30, 1 << 30, 1 << 30};
  expectBadInput([&] { loadRaw(dir.file("x.raw"), p); }, {"x.raw"});
  iotest::writeBytes(dir.file("y.raw"), std::string(8, 'a'));
  iotest::writeBytes(dir.file("y.raw.json"), R"({"dims": [2, 2, 2], "type": "complex64"})");
  expectBadInput([&] { iotest::load(dir.file("y.raw")); }, {"y.raw.json", "type", "'complex64'"});
  iotest::writeBytes(dir.file("y.raw.json"), R"({"dims": [2, 2], "type": "uint8"})");
  expectBadInput([&] { iotest::load(dir.file("y.raw")); }, {"y.raw.json", "dims"});
  iotest::writeBytes(dir.file("y.raw.json"), R"({"dims": "2x2x2"})");
  expectBadInput([&] { iotest::load(dir.file("y.raw")); }, {"y.raw.json", "JSON"});
  iotest::writeBytes(dir.file("y.raw.json"), "{broken");
  expectBadInput([&] { iotest::load(dir.file("y.raw")); }, {"y.raw.json", "JSON"});
  // No description at all: a usage error saying what to give.
  iotest::writeBytes(dir.file("plain.raw"), std::string(8, 'a'));
  try {
    iotest::load(dir.file("plain.raw"));
    ADD_FAILURE() << "expected a usage error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("--dims"), std::string::npos);
  }
}

// A vtk.js folder: index.json + data/<id>[.gz].
void writeVtkJs(const TempDir& dir, const std::string& json, const std::string& id,
                const std::string& data) {
  std::filesystem::create_directories(dir.path() / "ds.vti" / "data");
  iotest::writeBytes((dir.path() / "ds.vti" / "index.json").string(), json);
  iotest::writeBytes((dir.path() / "ds.vti" / "data" / id).string(), data);
}

std::string vtkJsIndex(const std::string& type, const std::string& extent, int64_t size,
                       const std::string& extra = "") {
  return R"({"vtkClass": "vtkImageData", "spacing": [0.5, 1, 2], "origin": [3, 4, 5], )"
         R"("extent": [)" +
         extent + R"(], )" + extra +
         R"("pointData": {"vtkClass": "vtkDataSetAttributes", "arrays": [{"data": {)"
         R"("numberOfComponents": 1, "name": "s", "vtkClass": "vtkDataArray", "dataType": ")" +
         type + R"(", "size": )" + std::to_string(size) +
         R"(, "ref": {"registration": "setScalars", "encode": "LittleEndian", "basepath": "data", "id": "abc"}}}]}})";
}

TEST(VtkJs, RawAndGzipArraysWithExtentOffsets) {
  TempDir dir;
  const std::vector<int16_t> vals{-1, 2, -3, 4, -5, 6};
  writeVtkJs(dir, vtkJsIndex("Int16Array", "1, 3, 0, 1, 2, 2", 6), "abc", iotest::bytesOf(vals));
  const std::string folder = (dir.path() / "ds.vti").string();
  const Volume v = iotest::load(folder);
  ASSERT_EQ(v.dims(), (Dims{3, 2, 1}));
  EXPECT_EQ(v.valueAt(2, 1, 0), 6);
  EXPECT_FLOAT_EQ(v.origin[0], 3.0f + 1 * 0.5f);
  EXPECT_FLOAT_EQ(v.origin[2], 5.0f + 2 * 2.0f);
  std::filesystem::remove(dir.path() / "ds.vti" / "data" / "abc");
  iotest::writeBytes((dir.path() / "ds.vti" / "data" / "abc.gz").string(),
                     iotest::compress(iotest::bytesOf(vals)));
  EXPECT_EQ(iotest::load(folder).valueAt(0, 0, 0), -1);
}

TEST(VtkJs, MalformedFolders) {
  TempDir dir;
  const std::string folder = (dir.path() / "ds.vti").string();
  const std::string index = folder + "/index.json";
  writeVtkJs(dir, vtkJsIndex("Uint8Array", "0, 1, 0, 1, 0, 1", 8), "other", "12345678");
  expectBadInput([&] { iotest::load(folder); }, {"index.json", "ref.id", "abc"});
  writeVtkJs(dir, vtkJsIndex("Uint8Array", "0, 1, 0, 1, 0, 1", 8), "abc.gz",
             iotest::compress("1234"));
  expectBadInput([&] { iotest::load(folder); }, {"abc.gz", "gzip data", "8 bytes"});
  writeVtkJs(dir, vtkJsIndex("Uint8Array", "0, 1, 0, 1, 0, 1", 8), "abc.gz",
             iotest::brokenDeflate(iotest::compress("12345678")));
  expectBadInput([&] { iotest::load(folder); }, {"abc.gz", "gzip data"});
  writeVtkJs(dir, vtkJsIndex("Complex64Array", "0, 1, 0, 1, 0, 1", 8), "abc.gz", "");
  expectBadInput([&] { iotest::load(folder); }, {"index.json", "dataType", "'Complex64Array'"});
  writeVtkJs(dir, vtkJsIndex("Uint8Array", "0, 1, 0, 1, 0, 1", 9), "abc.gz", "");
  expectBadInput([&] { iotest::load(folder); }, {"index.json", "size", "8"});
  writeVtkJs(dir, vtkJsIndex("Uint8Array", "0, 1, 5, 1, 0, 1", 8), "abc.gz", "");
  expectBadInput([&] { iotest::load(folder); }, {"index.json", "extent"});
  writeVtkJs(dir, vtkJsIndex("Uint8Array", "0, 1, 0, 1, 0, 1", 8, R"("spacing": "wide", )"),
             "abc.gz", "");
  expectBadInput([&] { iotest::load(folder); }, {"index.json"});
  writeVtkJs(dir, "{\"vtkClass\": \"vtkPolyData\"}", "abc.gz", "");
  expectBadInput([&] { iotest::load(folder); }, {"index.json", "vtkClass", "vtkImageData"});
  writeVtkJs(dir, "[1, 2", "abc.gz", "");
  expectBadInput([&] { iotest::load(folder); }, {"index.json", "JSON"});
}

}  // namespace
}  // namespace volcast
