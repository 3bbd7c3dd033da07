// Memory-mapped volumes: raw and NRRD (attached and detached) files map read-only with the
// voxels, spacing and origin they hold; what cannot be used in place is refused naming the
// field; a mapped volume renders exactly as the loaded one, bricked or not.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "cpu/brick_host_renderer.h"
#include "cpu/cpu_renderer.h"
#include "dist/part_box.h"
#include "model/frame_setup.h"
#include "test_seed.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/mapped_volume.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

void writeBytes(const std::string& path, const std::string& head, const void* data, size_t n) {
  std::ofstream out(path, std::ios::binary);
  out.write(head.data(), std::streamsize(head.size()));
  out.write(static_cast<const char*>(data), std::streamsize(n));
}

bool sameVoxels(const Volume& a, const Volume& b) {
  return a.dims() == b.dims() && a.type() == b.type() &&
         std::memcmp(a.data(), b.data(), a.byteSize()) == 0;
}

TEST(OocMapped, RawFilesMapWithTheirVoxels) {
  const Volume v = testing::randomVolume({13, 7, 5}, VoxelType::U16, 3, 0, 65535);
  const std::string path = testing::testOutputPath("ooc_mapped.raw");
  writeBytes(path, std::string(6, 'h'), v.data(), v.byteSize());
  RawParams p;
  p.dims = v.dims();
  p.type = VoxelType::U16;
  p.headerBytes = 6;
  p.spacing = {0.5f, 1, 2};
  const Volume m = mapRawVolume(path, p);
  EXPECT_TRUE(sameVoxels(v, m));
  EXPECT_EQ(m.spacing, p.spacing);
  EXPECT_EQ(m.source, path);

  p.headerBytes = 5;  // size mismatch
  EXPECT_THROW(mapRawVolume(path, p), Error);
  writeBytes(path, std::string(5, 'h'), v.data(), v.byteSize());
  try {
    mapRawVolume(path, p);  // misaligned for u16
    ADD_FAILURE() << "a misaligned u16 mapping was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("data offset"), std::string::npos) << e.what();
  }
  p.headerBytes = 5;
  p.type = VoxelType::U8;
  p.dims = {13 * 2, 7, 5};
  p.endian = Endian::Big;  // one-byte voxels have no byte order
  EXPECT_NO_THROW(mapRawVolume(path, p));
  p.type = VoxelType::U16;
  p.dims = v.dims();
  p.headerBytes = 5;
  EXPECT_THROW(mapRawVolume(path, p), Error);
  EXPECT_THROW(mapRawVolume(testing::testOutputPath("no_such_file.raw"), p), Error);
}

TEST(OocMapped, NrrdFilesMapAttachedAndDetached) {
  const Volume v = testing::randomVolume({9, 6, 4}, VoxelType::F32, 5, -3, 3);
  // Attached: pad the header so the data starts at a multiple of 4.
  std::string head =
      "NRRD0004\n# a comment\ntype: float\ndimension: 3\nsizes: 9 6 4\nencoding: raw\n"
      "endian: little\nspace directions: (0.5,0,0) (0,1.5,0) (0,0,2)\n"
      "space origin: (1,2,3)\n";
  // A comment line "#xx..x\n" sized so that the data after the blank line starts at a
  // multiple of 4.
  const size_t pad = (4 - (head.size() + 3) % 4) % 4;
  head += "#" + std::string(pad, 'x') + "\n\n";
  ASSERT_EQ(head.size() % 4, 0u);
  const std::string attached = testing::testOutputPath("ooc_mapped.nrrd");
  writeBytes(attached, head, v.data(), v.byteSize());
  const Volume a = mapNrrdVolume(attached);
  EXPECT_TRUE(sameVoxels(v, a));
  EXPECT_EQ(a.spacing, (std::array<float, 3>{0.5f, 1.5f, 2.0f}));
  EXPECT_EQ(a.origin, (std::array<float, 3>{1, 2, 3}));

  // Detached: .nhdr + data file, with a byte skip.
  const std::string data = testing::testOutputPath("ooc_mapped_data.raw");
  writeBytes(data, std::string(8, 'z'), v.data(), v.byteSize());
  const std::string nhdr = testing::testOutputPath("ooc_mapped.nhdr");
  const std::string h2 =
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 9 6 4\nencoding: raw\nendian: little\n"
      "spacings: 1 2 3\nbyte skip: 8\ndata file: ooc_mapped_data.raw\n";
  writeBytes(nhdr, h2, nullptr, 0);
  const Volume d = mapVolumeFile(nhdr, std::nullopt);
  EXPECT_TRUE(sameVoxels(v, d));
  EXPECT_EQ(d.spacing, (std::array<float, 3>{1, 2, 3}));

  const std::pair<std::string, std::string> refusals[] = {
      {"encoding: gzip", "encoding"},
      {"endian: big", "endian"},
      {"type: double", "type"},
      {"dimension: 4", "dimension"},
      {"space directions: (0,1,0) (1,0,0) (0,0,1)", "space directions"},
      {"space directions: (-1,0,0) (0,1,0) (0,0,1)", "space directions"},
      {"sizes: 9 6 400", "file size"},
      {"data file: LIST", "data file"},
      {"line skip: 2", "line skip"},
      {"endian: none", "endian"},  // the loader needs it for multi-byte raw data, so does the map
      {"space: RAS", "space directions"}};  // the loader would flip x and y
  for (const auto& [field, named] : refusals) {
    std::string h = h2;
    const std::string key = field.substr(0, field.find(':') + 1);
    const auto at = h.find(key);
    if (at != std::string::npos) {
      h.replace(at, h.find('\n', at) - at, field);
    } else {
      h += field + "\n";
    }
    writeBytes(nhdr, h, nullptr, 0);
    try {
      mapNrrdVolume(nhdr);
      ADD_FAILURE() << field << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << field;
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
    }
  }
  writeBytes(nhdr, "PNG\n", nullptr, 0);
  EXPECT_THROW(mapNrrdVolume(nhdr), Error);
  EXPECT_THROW(mapVolumeFile(data, std::nullopt), Error);  // raw needs parameters
}

// The mapper reads the header with the loader's own parser: a frame the loader reorients (a RAS
// space, flipped or permuted directions) is refused as a Volume, so --mmap never renders another
// geometry than a load, and maps as an OrientedView whose reoriented copy (the distributed
// parts') is the loaded volume.
TEST(OocMapped, NrrdFramesTheLoaderReorientsMapAsOrientedViews) {
  const uint32_t seed = testing::testSeed();
  const Volume v = testing::randomVolume({9, 6, 4}, VoxelType::I16, seed, -3000, 3000);
  const std::string data = testing::testOutputPath("ooc_oriented_data.raw");
  writeBytes(data, "", v.data(), v.byteSize());
  const std::string nhdr = testing::testOutputPath("ooc_oriented.nhdr");
  const char* frames[] = {
      "space: RAS\nspace directions: (0.5,0,0) (0,1.5,0) (0,0,2)\n",
      "space: left-posterior-superior\nspace directions: (0,-1.5,0) (0,0,2) (0.5,0,0)\n",
      "space: 3D-left-handed\nspace directions: (0,0,2) (0.5,0,0) (0,-1.5,0)\n",
      "space: LAS\nspace directions: (-0.5,0,0) (0,1.5,0) (0,0,-2)\nspace origin: (1,2,3)\n"};
  for (const char* frame : frames) {
    writeBytes(nhdr,
               std::string("NRRD0004\ntype: short\ndimension: 3\nsizes: 9 6 4\nencoding: raw\n"
                           "endian: little\ndata file: ooc_oriented_data.raw\n") +
                   frame,
               nullptr, 0);
    const Volume want = loadVolume(nhdr);
    const OrientedView view = mapNrrdOriented(nhdr);
    EXPECT_FALSE(view.identity()) << frame;
    ASSERT_EQ(view.loadedDims(), want.dims()) << frame;
    EXPECT_EQ(view.voxels.spacing, want.spacing) << frame;
    EXPECT_EQ(view.voxels.origin, want.origin) << frame;
    EXPECT_EQ(view.voxels.direction, want.direction) << frame;
    EXPECT_TRUE(sameVoxels(dist::copyPart(view, {{0, 0, 0}, want.dims()}), want))
        << frame << " seed " << seed;
    try {
      mapNrrdVolume(nhdr);
      ADD_FAILURE() << frame << " mapped as a Volume";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("space directions"), std::string::npos) << e.what();
    }
  }
}

TEST(OocMapped, AMappedVolumeRendersAsTheLoadedOneBrickedOrNot) {
  auto loaded = std::make_shared<Volume>(testing::sheppLogan(40));
  const std::string path = testing::testOutputPath("ooc_shepp.raw");
  writeBytes(path, "", loaded->data(), loaded->byteSize());
  RawParams p;
  p.dims = loaded->dims();
  auto mapped = std::make_shared<Volume>(mapRawVolume(path, p));
  const TransferFunction tf = TransferFunction::preset("phantom");
  RenderOptions o;
  o.width = 40;
  o.height = 36;
  const Camera cam = Camera::orbit(*loaded, 40, 30);
  const core::FrameParams f = makeFrameParams(*mapped, cam, tf, o);
  const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
  Image a(40, 36), b(40, 36);
  cpu::renderFrame(*loaded, f, table.data(), int(table.size()), nullptr, a.data(), 0);
  cpu::HostBrickedRenderer r(mapped, 8, 20);
  r.render(f, table, nullptr, b.data());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)), 0);
}

}  // namespace
}  // namespace volcast
