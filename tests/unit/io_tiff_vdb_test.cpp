// Multi-page TIFF stacks (files written byte by byte here: baseline strips, both byte orders,
// ImageJ spacing) and OpenVDB (the real smoke.vdb); malformed input for both.
#include "io_test_util.h"
#include "test_support.h"

namespace volcast {
namespace {

using iotest::expectBadInput;
using iotest::TempDir;

class TiffWriter {
 public:
  explicit TiffWriter(bool big) : big_(big) {
    out_ = big ? "MM" : "II";
    put16(42);
    put32(0);  // first IFD offset, patched
  }
  struct Page {
    uint32_t w, h;
    uint16_t bits, format, samples = 1;
    std::string data;  // w*h*samples*bits/8 bytes, already in the file's byte order
    std::string description;
  };
  void add(const Page& p) {
    const uint32_t dataAt = uint32_t(out_.size());
    out_ += p.data;
    const uint32_t descAt = uint32_t(out_.size());
    out_ += p.description + '\0';
    const uint32_t resAt = uint32_t(out_.size());
    put32(4), put32(1);  // 4 pixels per unit
    if (out_.size() % 2) out_ += '\0';
    const uint32_t ifdAt = uint32_t(out_.size());
    patch32(linkAt_, ifdAt);
    struct E {
      uint16_t tag, type;
      uint32_t count, value;
    };
    std::vector<E> e{{256, 4, 1, p.w},    {257, 4, 1, p.h},
                     {258, 3, 1, p.bits}, {259, 3, 1, 1},
                     {262, 3, 1, 1},      {270, 2, uint32_t(p.description.size() + 1), descAt},
                     {273, 4, 1, dataAt}, {277, 3, 1, p.samples},
                     {278, 4, 1, p.h},    {279, 4, 1, uint32_t(p.data.size())},
                     {282, 5, 1, resAt},  {283, 5, 1, resAt},
                     {296, 3, 1, 1},      {339, 3, 1, p.format}};
    put16(uint16_t(e.size()));
    for (const E& x : e) {
      put16(x.tag), put16(x.type), put32(x.count);
      if (x.type == 3 && x.count == 1) {
        put16(uint16_t(x.value)), put16(0);  // SHORT values are left-justified
      } else {
        put32(x.value);
      }
    }
    linkAt_ = out_.size();
    put32(0);
  }
  const std::string& bytes() const { return out_; }

 private:
  void put16(uint16_t v) {
    if (big_)
      out_ += char(v >> 8), out_ += char(v & 0xff);
    else
      out_ += char(v & 0xff), out_ += char(v >> 8);
  }
  void put32(uint32_t v) {
    for (int i = 0; i < 4; ++i)
      out_ += char(big_ ? (v >> (24 - 8 * i)) & 0xff : (v >> (8 * i)) & 0xff);
  }
  void patch32(std::size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i)
      out_[at + std::size_t(i)] = char(big_ ? (v >> (24 - 8 * i)) & 0xff : (v >> (8 * i)) & 0xff);
  }
  bool big_;
  std::string out_;
  std::size_t linkAt_ = 4;
};

std::string u16s(const std::vector<uint16_t>& v, bool big) {
  std::string s;
  for (uint16_t x : v)
    big ? (s += char(x >> 8), s += char(x & 0xff)) : (s += char(x & 0xff), s += char(x >> 8));
  return s;
}

TEST(Tiff, MultiPageStacksInBothByteOrdersWithImageJSpacing) {
  VOLCAST_REQUIRE_FORMAT("tiff");
  TempDir dir;
  for (bool big : {false, true}) {
    TiffWriter t(big);
    for (uint16_t z = 0; z < 3; ++z) {
      t.add({3, 2, 16, 1, 1, u16s({uint16_t(z), 1, 2, 3, 4, uint16_t(60000 + z)}, big),
             z == 0 ? "ImageJ=1.53\nimages=3\nslices=3\nunit=mm\nspacing=2.5\n" : ""});
    }
    const std::string path = dir.file(big ? "be.tif" : "le.tif");
    iotest::writeBytes(path, t.bytes());
    const Volume v = iotest::load(path);
    ASSERT_EQ(v.dims(), (Dims{3, 2, 3}));
    EXPECT_EQ(v.type(), VoxelType::U16);
    EXPECT_EQ(v.valueAt(0, 0, 2), 2);
    EXPECT_EQ(v.valueAt(2, 1, 1), 60001);
    EXPECT_FLOAT_EQ(v.spacing[0], 0.25f);  // 4 pixels per mm
    EXPECT_FLOAT_EQ(v.spacing[2], 2.5f);
  }
}

TEST(Tiff, MalformedStacks) {
  VOLCAST_REQUIRE_FORMAT("tiff");
  TempDir dir;
  TiffWriter mixed(false);
  mixed.add({3, 2, 8, 1, 1, std::string(6, 'a'), ""});
  mixed.add({4, 2, 8, 1, 1, std::string(8, 'b'), ""});
  iotest::writeBytes(dir.file("mixed.tif"), mixed.bytes());
  expectBadInput([&] { iotest::load(dir.file("mixed.tif")); }, {"mixed.tif", "page 1", "3x2"});
  TiffWriter rgb(false);
  rgb.add({2, 2, 8, 1, 3, std::string(12, 'c'), ""});
  iotest::writeBytes(dir.file("rgb.tif"), rgb.bytes());
  expectBadInput([&] { iotest::load(dir.file("rgb.tif")); }, {"rgb.tif", "SamplesPerPixel"});
  TiffWriter cut(false);
  cut.add({64, 64, 8, 1, 1, std::string(64 * 64, 'd'), ""});
  std::string bytes = cut.bytes();
  // Strip data cut out: the strip offsets now point past the end of a shortened file.
  iotest::writeBytes(dir.file("cut.tif"), bytes.substr(0, 8) + bytes.substr(8 + 4096));
  expectBadInput([&] { iotest::load(dir.file("cut.tif")); }, {"cut.tif"});
  iotest::writeBytes(dir.file("junk.tif"), "II*\0garbage");
  expectBadInput([&] { iotest::load(dir.file("junk.tif")); }, {"junk.tif", "TIFF"});
}

TEST(Vdb, MalformedAndMissingGrids) {
  VOLCAST_REQUIRE_DATASET(path, "openvdb-js/smoke.vdb");
  VOLCAST_REQUIRE_FORMAT("vdb");
  TempDir dir;
  const std::string bytes = iotest::readBytes(path);
  iotest::writeBytes(dir.file("cut.vdb"), bytes.substr(0, bytes.size() / 3));
  expectBadInput([&] { iotest::load(dir.file("cut.vdb")); }, {"cut.vdb"});
  iotest::writeBytes(dir.file("head.vdb"), bytes.substr(0, 40));
  expectBadInput([&] { iotest::load(dir.file("head.vdb")); }, {"head.vdb"});
  LoadOptions o;
  o.gridName = "temperature";
  expectBadInput([&] { iotest::load(path, nullptr, o); },
                 {"smoke.vdb", "grid", "temperature", "density"});
}

}  // namespace
}  // namespace volcast
