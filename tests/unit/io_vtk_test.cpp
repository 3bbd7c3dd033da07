// VTK legacy STRUCTURED_POINTS (ASCII, big-endian binary, other attributes skipped), VTK XML
// .vti (ascii, inline base64, zlib blocks, appended raw/base64, UInt64 headers, big-endian)
// and VolVis SLC (run-length slices); malformed input for each.
#include <random>

#include "io_test_util.h"
#include "test_support.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const uint32_t b0 = uint8_t(in[i]), b1 = i + 1 < in.size() ? uint8_t(in[i + 1]) : 0,
                   b2 = i + 2 < in.size() ? uint8_t(in[i + 2]) : 0;
    const uint32_t q = (b0 << 16) | (b1 << 8) | b2;
    out += k[(q >> 18) & 63];
    out += k[(q >> 12) & 63];
    out += i + 1 < in.size() ? k[(q >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[q & 63] : '=';
  }
  return out;
}

std::string be16(const std::vector<int16_t>& v) {
  std::string s;
  for (int16_t x : v)
    s += char(uint16_t(x) >> 8), s += char(uint16_t(x) & 0xff);
  return s;
}

TEST(VtkLegacy, AsciiAndBinaryWithOtherAttributesSkipped) {
  TempDir dir;
  const std::string head = "# vtk DataFile Version 3.0\ntest\n";
  iotest::writeBytes(dir.file("a.vtk"),
                     head +
                         "ASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 1\nSPACING 2 3 4\n"
                         "ORIGIN 1 2 3\nCELL_DATA 2\nSCALARS c float\nLOOKUP_TABLE default\n"
                         "9 9\nPOINT_DATA 6\nVECTORS v float\n1 2 3 4 5 6 7 8 9 1 2 3 4 5 6 "
                         "7 8 9\nFIELD fd 1\narr 2 6 int\n1 2 3 4 5 6 7 8 9 10 11 12\n"
                         "SCALARS s short 1\nLOOKUP_TABLE default\n-5 0 5\n10 20 30000\n");
  const Volume a = iotest::load(dir.file("a.vtk"));
  ASSERT_EQ(a.dims(), (Dims{3, 2, 1}));
  EXPECT_EQ(a.type(), VoxelType::I16);
  EXPECT_EQ(a.valueAt(0, 0, 0), -5);
  EXPECT_EQ(a.valueAt(2, 1, 0), 30000);
  EXPECT_FLOAT_EQ(a.spacing[1], 3.0f);
  EXPECT_FLOAT_EQ(a.origin[2], 3.0f);
  // Binary (big-endian) with VECTORS before the scalars.
  const std::vector<int16_t> s{1, -2, 300, -400, 5, 6};
  iotest::writeBytes(dir.file("b.vtk"),
                     head +
                         "BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2 1\n"
                         "ASPECT_RATIO 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 6\nVECTORS v "
                         "unsigned_char\n" +
                         std::string(18, '\x07') + "\nSCALARS s short\nLOOKUP_TABLE default\n" +
                         be16(s) + "\n");
  const Volume b = iotest::load(dir.file("b.vtk"));
  EXPECT_EQ(b.valueAt(1, 0, 0), -2);
  EXPECT_EQ(b.valueAt(0, 1, 0), -400);
}

TEST(VtkLegacy, MalformedFiles) {
  TempDir dir;
  const std::string head = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\n";
  auto write = [&](const std::string& name, const std::string& body) {
    iotest::writeBytes(dir.file(name), body);
    return dir.file(name);
  };
  expectBadInput(
      [&] {
        iotest::load(write("t.vtk", head +
                                        "DIMENSIONS 4 4 4\nPOINT_DATA 64\n"
                                        "SCALARS s float\nLOOKUP_TABLE default\n" +
                                        std::string(100, 'x')));
      },
      {"t.vtk", "SCALARS data", "256 bytes", "truncated"});
  expectBadInput(
      [&] {
        iotest::load(write("p.vtk", head + "DIMENSIONS 4 4 4\nPOINT_DATA 63\n"
                                           "SCALARS s float\n"));
      },
      {"p.vtk", "POINT_DATA", "64"});
  expectBadInput([&] { iotest::load(write("z.vtk", head + "DIMENSIONS 4 0 4\n")); },
                 {"z.vtk", "DIMENSIONS", "positive"});
  expectBadInput([&] { iotest::load(write("n.vtk", head + "DIMENSIONS 4 -1 4\n")); },
                 {"n.vtk", "DIMENSIONS"});
  expectBadInput(
      [&] {
        iotest::load(write("h.vtk", head + "DIMENSIONS 100000 100000 100000\n"
                                           "POINT_DATA 1000000000000000\n"
                                           "SCALARS s char\nLOOKUP_TABLE default\nabc"));
      },
      {"h.vtk", "SCALARS data"});
  expectBadInput(
      [&] {
        iotest::load(write("ty.vtk", head + "DIMENSIONS 1 1 1\nPOINT_DATA 1\n"
                                            "SCALARS s complex\n"));
      },
      {"ty.vtk", "SCALARS type", "'complex'"});
  expectBadInput(
      [&] {
        iotest::load(write("c.vtk", head +
                                        "DIMENSIONS 1 1 1\nPOINT_DATA 1\n"
                                        "SCALARS s float 3\nLOOKUP_TABLE default\n" +
                                        std::string(12, 'x')));
      },
      {"c.vtk", "components", "scalar volume"});
  expectBadInput(
      [&] {
        iotest::load(write("d.vtk",
                           "# vtk DataFile Version 3.0\nt\nASCII\n"
                           "DATASET POLYDATA\nPOINTS 0 float\n"));
      },
      {"d.vtk", "DATASET", "STRUCTURED_POINTS"});
  expectBadInput([&] { iotest::load(write("f.vtk", "# vtk DataFile Version 3.0\nt\nXML\n")); },
                 {"f.vtk", "format", "ASCII or BINARY"});
  expectBadInput([&] { iotest::load(write("m.vtk", head + "DIMENSIONS 2 1 1\nPOINT_DATA 2\n")); },
                 {"m.vtk", "SCALARS", "none"});
  expectBadInput(
      [&] {
        iotest::load(write("a.vtk",
                           "# vtk DataFile Version 3.0\nt\nASCII\n"
                           "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n"
                           "POINT_DATA 2\nSCALARS s float\n"
                           "LOOKUP_TABLE default\n1.5 oops\n"));
      },
      {"a.vtk", "SCALARS data", "'oops'"});
}

struct VtiPiece {
  std::string type = "UInt8";
  std::string dataArray;  // the <DataArray ...>...</DataArray> element
  std::string appended;   // raw bytes after '_'
  std::string rootAttrs = "byte_order=\"LittleEndian\"";
  std::string appendedEncoding = "raw";
};

std::string vti(const VtiPiece& p, const std::string& extent = "0 2 0 1 0 0") {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" " +
                  p.rootAttrs + ">\n<ImageData WholeExtent=\"" + extent +
                  "\" Origin=\"1 2 3\" Spacing=\"0.5 0.25 2\">\n<Piece Extent=\"" + extent +
                  "\">\n<PointData Scalars=\"s\">\n" + p.dataArray +
                  "\n</PointData>\n</Piece>\n</ImageData>\n";
  if (!p.appended.empty()) {
    s += "<AppendedData encoding=\"" + p.appendedEncoding + "\">\n_" + p.appended +
         "\n</AppendedData>\n";
  }
  return s + "</VTKFile>\n";
}

std::string u32(uint32_t v) {
  return std::string(reinterpret_cast<const char*>(&v), 4);
}
std::string u64(uint64_t v) {
  return std::string(reinterpret_cast<const char*>(&v), 8);
}

// VTK's zlib block layout: [n][blockSize][lastSize][csize...] then the compressed blocks.
std::string vtkCompressed(const std::string& raw, std::size_t blockSize, bool wide) {
  std::vector<std::string> blocks;
  for (std::size_t at = 0; at < raw.size(); at += blockSize)
    blocks.push_back(iotest::compress(raw.substr(at, blockSize), false));
  const std::size_t last = raw.size() % blockSize;
  auto word = [&](uint64_t v) { return wide ? u64(v) : u32(uint32_t(v)); };
  std::string h = word(blocks.size()) + word(blockSize) + word(last);
  std::string data;
  for (const auto& b : blocks) {
    h += word(b.size());
    data += b;
  }
  return h + data;
}

TEST(Vti, EveryEncodingDecodesTheSameVoxels) {
  TempDir dir;
  std::mt19937 rng(5);
  std::vector<float> vals(3 * 2);
  for (auto& x : vals)
    x = float(rng() % 1000) / 8.0f;
  const std::string raw = iotest::bytesOf(vals);
  const std::string arr = "<DataArray type=\"Float32\" Name=\"s\" NumberOfComponents=\"1\" ";
  std::vector<std::pair<std::string, VtiPiece>> cases;
  {
    VtiPiece p;
    std::string text;
    for (float x : vals)
      text += std::to_string(x) + " ";
    p.dataArray = arr + "format=\"ascii\">" + text + "</DataArray>";
    cases.emplace_back("ascii", p);
  }
  {
    VtiPiece p;  // inline base64, header and data encoded as two padded runs (as VTK does)
    p.dataArray = arr + "format=\"binary\">" + base64(u32(uint32_t(raw.size()))) + base64(raw) +
                  "</DataArray>";
    cases.emplace_back("base64", p);
  }
  {
    VtiPiece p;  // inline base64, zlib, 7-byte blocks, UInt64 headers
    p.rootAttrs += " header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"";
    const std::string c = vtkCompressed(raw, 7, true);
    p.dataArray = arr + "format=\"binary\">" + base64(c) + "</DataArray>";
    cases.emplace_back("base64-zlib-uint64", p);
  }
  {
    VtiPiece p;  // appended raw
    p.dataArray = arr + "format=\"appended\" offset=\"0\"/>";
    p.appended = u32(uint32_t(raw.size())) + raw;
    cases.emplace_back("appended-raw", p);
  }
  {
    VtiPiece p;  // appended raw, zlib
    p.rootAttrs += " compressor=\"vtkZLibDataCompressor\"";
    p.dataArray = arr + "format=\"appended\" offset=\"0\"/>";
    p.appended = vtkCompressed(raw, 16, false);
    cases.emplace_back("appended-zlib", p);
  }
  {
    VtiPiece p;  // appended base64
    p.dataArray = arr + "format=\"appended\" offset=\"0\"/>";
    p.appended = base64(u32(uint32_t(raw.size())) + raw);
    p.appendedEncoding = "base64";
    cases.emplace_back("appended-base64", p);
  }
  for (const auto& [name, piece] : cases) {
    SCOPED_TRACE(name);
    iotest::writeBytes(dir.file(name + ".vti"), vti(piece));
    const Volume v = iotest::load(dir.file(name + ".vti"));
    ASSERT_EQ(v.dims(), (Dims{3, 2, 1}));
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(v.as<float>()[i], vals[std::size_t(i)], 1e-3f);
    EXPECT_FLOAT_EQ(v.spacing[1], 0.25f);
    EXPECT_FLOAT_EQ(v.origin[2], 3.0f);
  }
  // Big-endian Int16 with an extent not starting at 0 (origin shifts by min * spacing).
  VtiPiece be;
  be.rootAttrs = "byte_order=\"BigEndian\"";
  be.dataArray = "<DataArray type=\"Int16\" Name=\"s\" format=\"binary\">" +
                 base64(std::string("\0\0\0\x04", 4) + be16({-3, 7})) + "</DataArray>";
  iotest::writeBytes(dir.file("be.vti"), vti(be, "2 3 0 0 5 5"));
  const Volume b = iotest::load(dir.file("be.vti"));
  EXPECT_EQ(b.valueAt(0, 0, 0), -3);
  EXPECT_EQ(b.valueAt(1, 0, 0), 7);
  EXPECT_FLOAT_EQ(b.origin[0], 1.0f + 2 * 0.5f);
  EXPECT_FLOAT_EQ(b.origin[2], 3.0f + 5 * 2.0f);
}

TEST(Vti, MalformedFiles) {
  TempDir dir;
  const std::string raw(6 * 4, '\x01');
  const std::string arr = "<DataArray type=\"Float32\" Name=\"s\" ";
  auto check = [&](const std::string& name, const VtiPiece& p,
                   const std::vector<std::string>& parts,
                   const std::string& extent = "0 2 0 1 0 0") {
    iotest::writeBytes(dir.file(name), vti(p, extent));
    std::vector<std::string> want{name};
    want.insert(want.end(), parts.begin(), parts.end());
    expectBadInput([&] { iotest::load(dir.file(name)); }, want);
  };
  VtiPiece p;
  p.dataArray = arr + "format=\"binary\">AAAA$AAA</DataArray>";
  check("b64.vti", p, {"base64"});
  p.rootAttrs += " compressor=\"vtkLZ4DataCompressor\"";
  p.dataArray = arr + "format=\"binary\">" + base64(u32(24) + raw) + "</DataArray>";
  check("lz4.vti", p, {"compressor", "vtkLZ4DataCompressor"});
  p = VtiPiece{};
  p.rootAttrs += " compressor=\"vtkZLibDataCompressor\"";
  std::string c = vtkCompressed(raw, 8, false);
  std::string lying = c;
  std::memcpy(&lying[4], "\x00\x00\x00\x10", 4);  // block size 2^28: more than the data holds
  p.dataArray = arr + "format=\"binary\">" + base64(lying) + "</DataArray>";
  check("blocks.vti", p, {"compression header"});
  std::string corrupt = c;
  for (std::size_t i = 24; i < corrupt.size(); ++i)
    corrupt[i] = '\xff';
  p.dataArray = arr + "format=\"binary\">" + base64(corrupt) + "</DataArray>";
  check("zlib.vti", p, {"zlib block"});
  p = VtiPiece{};
  p.dataArray = arr + "format=\"appended\" offset=\"0\"/>";
  p.appended = u32(24) + raw.substr(0, 10);
  {
    // The file ends inside the appended data.
    const std::string whole = vti(p);
    iotest::writeBytes(dir.file("trunc.vti"), whole.substr(0, whole.find("\n_") + 2 + 4 + 10));
    expectBadInput([&] { iotest::load(dir.file("trunc.vti")); }, {"trunc.vti", "DataArray"});
  }
  p.appended = u32(24) + raw;
  p.dataArray = arr + "format=\"appended\" offset=\"99999\"/>";
  check("offset.vti", p, {"offset"});
  p = VtiPiece{};
  p.dataArray = arr + "NumberOfComponents=\"3\" format=\"ascii\">1 2 3</DataArray>";
  check("comp.vti", p, {"scalar"});
  p.dataArray = "<DataArray type=\"Complex\" Name=\"s\" format=\"ascii\">1</DataArray>";
  check("type.vti", p, {"DataArray type", "'Complex'"});
  p.dataArray = arr + "format=\"ascii\">1 2 3</DataArray>";
  check("short.vti", p, {"ascii data", "6 ASCII values"});
  check("extent.vti", p, {"WholeExtent"}, "0 2 1 0 0 0");
  iotest::writeBytes(dir.file("xml.vti"), "<VTKFile type=\"ImageData\"><ImageData WholeExtent=");
  expectBadInput([&] { iotest::load(dir.file("xml.vti")); }, {"xml.vti", "XML"});
}

// SLC with run-length slices: [count|0x80][literals...] or [count][value], 0 ends.
std::string slc(int nx, int ny, int nz, bool rle, const std::vector<std::string>& slices,
                int iconW = 2, int iconH = 2) {
  std::string s = "11111\n" + std::to_string(nx) + " " + std::to_string(ny) + " " +
                  std::to_string(nz) + " 8\n0.5 1.5 2.5\n1 6 0 " + (rle ? "1" : "0") + "\n" +
                  std::to_string(iconW) + " " + std::to_string(iconH) + " X" +
                  std::string(std::size_t(iconW * iconH * 3), '\x11');
  for (const auto& sl : slices)
    s += std::to_string(sl.size()) + " X" + sl;
  return s;
}

TEST(Slc, RunLengthAndRawSlicesWithShortSlicesZeroFilled) {
  TempDir dir;
  // 4x2 slices: "\x83abc" = 3 literals, "\x05z" = 5 times 'z'; the second slice ends short.
  iotest::writeBytes(dir.file("r.slc"), slc(4, 2, 2, true,
                                            {std::string("\x83"
                                                         "abc\x05z\0",
                                                         7),
                                             std::string("\x02q\0", 3)}));
  std::vector<std::string> notes;
  const Volume v = iotest::load(dir.file("r.slc"), &notes);
  ASSERT_EQ(v.dims(), (Dims{4, 2, 2}));
  EXPECT_EQ(v.valueAt(0, 0, 0), 'a');
  EXPECT_EQ(v.valueAt(3, 0, 0), 'z');
  EXPECT_EQ(v.valueAt(3, 1, 0), 'z');
  EXPECT_EQ(v.valueAt(1, 0, 1), 'q');
  EXPECT_EQ(v.valueAt(2, 0, 1), 0);  // zero-filled
  EXPECT_EQ(v.valueAt(3, 1, 1), 0);
  EXPECT_TRUE(iotest::anyContains(notes, "1 of 2 slices decode short"));
  EXPECT_FLOAT_EQ(v.spacing[2], 2.5f);
  iotest::writeBytes(dir.file("u.slc"), slc(2, 2, 1, false, {"wxyz"}));
  EXPECT_EQ(iotest::load(dir.file("u.slc")).valueAt(1, 1, 0), 'z');
}

TEST(Slc, MalformedFiles) {
  TempDir dir;
  auto check = [&](const std::string& name, const std::string& bytes,
                   const std::vector<std::string>& parts) {
    iotest::writeBytes(dir.file(name), bytes);
    std::vector<std::string> want{name};
    want.insert(want.end(), parts.begin(), parts.end());
    expectBadInput([&] { iotest::load(dir.file(name)); }, want);
  };
  std::string good = slc(2, 2, 1, false, {"wxyz"});
  std::string magic = good;
  magic[0] = '2';
  check("m.slc", magic, {"magic"});
  std::string bits = good;
  bits.replace(bits.find(" 8\n"), 3, " 16\n");
  check("b.slc", bits, {"bits per voxel", "16"});
  check("z.slc", slc(2, 0, 1, false, {"wxyz"}), {"dimensions", "positive"});
  check("n.slc", slc(2, -3, 1, false, {"wxyz"}), {"dimensions"});
  check("size.slc", slc(2, 2, 1, false, {}) + "999999 Xab", {"slice 0 size"});
  check("trunc.slc", slc(2, 2, 3, false, {"wxyz"}), {"slice 1 size"});
  check("icon.slc", slc(2, 2, 1, false, {"wxyz"}, 4000, 4000).substr(0, 100), {"icon"});
  check("huge.slc", slc(100000, 100000, 100000, true, {}), {"dimensions", "can hold"});
}

}  // namespace
}  // namespace volcast
