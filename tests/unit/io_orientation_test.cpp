// Reorientation into the axis-aligned frame preserves every voxel's world position (closed
// form: world = origin + D * (index * spacing)), for all 48 signed axis permutations and oblique
// directions; the VoxelWriter converts, swaps and scales correctly whatever the chunking.
#include <cmath>
#include <random>

#include "io/placement.h"
#include "io/voxel_writer.h"
#include "io_test_util.h"

namespace volcast::io {
namespace {

using iotest::worldOf;

std::array<double, 3> worldOf(const FileGeometry& g, int64_t i, int64_t j, int64_t k) {
  const double idx[3] = {double(i), double(j), double(k)};
  std::array<double, 3> w = g.origin;
  for (int r = 0; r < 3; ++r)
    for (int a = 0; a < 3; ++a)
      w[r] += g.direction[r * 3 + a] * g.spacing[a] * idx[a];
  return w;
}

// Rotation about an arbitrary axis (Rodrigues), for oblique files.
Mat3 rotation(std::array<double, 3> axis, double angle) {
  const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  for (auto& a : axis)
    a /= n;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  return {t * x * x + c,     t * x * y - s * z, t * x * z + s * y, t * x * y + s * z, t * y * y + c,
          t * y * z - s * x, t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        r[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return r;
}

// Builds a volume from file-order values through the writer, as a reader would.
Volume place(const FileGeometry& g, const std::vector<uint16_t>& fileValues, std::size_t chunk) {
  const Placement p = placeAxisAligned(g, "test");
  Volume v = Volume::allocate(p.dims, VoxelType::U16, "test");
  v.spacing = p.spacing;
  v.origin = p.origin;
  v.direction = p.direction;
  VoxelWriter w(v, g.dims, p.map, StoredType::U16, false, {});
  const auto* bytes = reinterpret_cast<const std::byte*>(fileValues.data());
  const std::size_t total = fileValues.size() * 2;
  for (std::size_t at = 0; at < total; at += chunk)
    w.push({bytes + at, std::min(chunk, total - at)});
  EXPECT_TRUE(w.full());
  return v;
}

void expectWorldPreserved(const FileGeometry& g, std::size_t chunk) {
  std::vector<uint16_t> values(std::size_t(g.dims.count()));
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = uint16_t(i);  // each voxel's file index, so we can find it again
  const Volume v = place(g, values, chunk);
  ASSERT_EQ(v.voxelCount(), values.size());
  // The output axes point along +x, +y, +z within 55 degrees (the best signed permutation).
  for (int a = 0; a < 3; ++a)
    EXPECT_GT(v.direction[a * 3 + a], 0.57f);
  for (int64_t z = 0; z < v.dims().z; ++z) {
    for (int64_t y = 0; y < v.dims().y; ++y) {
      for (int64_t x = 0; x < v.dims().x; ++x) {
        const auto fileIndex = int64_t(v.valueAt(x, y, z));
        const int64_t i = fileIndex % g.dims.x, j = fileIndex / g.dims.x % g.dims.y,
                      k = fileIndex / (g.dims.x * g.dims.y);
        const auto a = worldOf(g, i, j, k), b = worldOf(v, x, y, z);
        for (int r = 0; r < 3; ++r)
          ASSERT_NEAR(a[r], b[r], 1e-3) << "voxel " << x << "," << y << "," << z;
      }
    }
  }
}

TEST(Placement, AllSignedPermutationsPreserveWorldPositions) {
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  int cases = 0;
  for (const auto& perm : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      FileGeometry g;
      g.dims = {4, 3, 5};
      g.spacing = {0.5, 1.25, 2.0};
      g.origin = {10, -20, 30};
      g.direction = Mat3{};
      for (int a = 0; a < 3; ++a)
        g.direction[perm[a] * 3 + a] = (signs >> a) & 1 ? -1.0 : 1.0;
      expectWorldPreserved(g, 6);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 48);
}

TEST(Placement, ObliqueDirectionsKeepTheResidualRotation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    FileGeometry g;
    g.dims = {5, 4, 3};
    g.spacing = {0.7, 1.1, 2.3};
    g.origin = {u(rng) * 50, u(rng) * 50, u(rng) * 50};
    // A signed permutation composed with a rotation of up to 40 degrees.
    Mat3 perm{0, -1, 0, 0, 0, 1, -1, 0, 0};
    g.direction = multiply(rotation({u(rng), u(rng), u(rng)}, u(rng) * 0.7), perm);
    expectWorldPreserved(g, 1 + std::size_t(trial) % 7);  // odd chunks split voxels
  }
}

// Issue 18: a negative spacing is refused like zero (a reversed axis is a direction's job).
TEST(Placement, NegativeSpacingIsRefused) {
  FileGeometry g;
  g.dims = {3, 2, 2};
  g.spacing = {-2.0, 1.0, 1.0};
  g.spacingField = "spacings";
  iotest::expectBadInput([&] { placeAxisAligned(g, "f.nrrd"); }, {"f.nrrd: spacings", "-2"});
}

TEST(Placement, RefusesDegenerateGeometryNamingTheField) {
  FileGeometry g;
  g.dims = {2, 2, 2};
  g.spacing = {1, 0, 1};
  iotest::expectBadInput([&] { placeAxisAligned(g, "f.nrrd"); }, {"f.nrrd", "spacing"});
  g.spacing = {1, 1, 1};
  g.direction[4] = std::nan("");
  iotest::expectBadInput([&] { placeAxisAligned(g, "f.nrrd", "space directions"); },
                         {"f.nrrd", "space directions"});
  g.direction = Mat3{1, 0, 0, 0, 0, 0, 0, 0, 1};
  iotest::expectBadInput([&] { placeAxisAligned(g, "f.nrrd", "space directions"); },
                         {"space directions", "non-zero"});
  g.direction = kIdentity3;
  g.origin = {0, INFINITY, 0};
  iotest::expectBadInput([&] { placeAxisAligned(g, "f.nrrd"); }, {"origin"});
}

template <class In, class Out>
void checkConversion(StoredType st, VoxelType vt, bool swap, Scaling s, double lo, double hi) {
  std::mt19937 rng(unsigned(int(st) * 31 + int(vt)));
  std::uniform_real_distribution<double> u(lo, hi);
  const Dims d{7, 3, 2};
  std::vector<In> in(std::size_t(d.count()));
  for (auto& x : in)
    x = In(u(rng));
  std::string bytes = iotest::bytesOf(in);
  if (swap) {
    for (std::size_t i = 0; i < in.size(); ++i)
      std::reverse(bytes.begin() + long(i * sizeof(In)),
                   bytes.begin() + long((i + 1) * sizeof(In)));
  }
  Volume v = Volume::allocate(d, vt, "t");
  VoxelWriter w(v, d, AxisMap{}, st, swap, s);
  // Chunks of 3 bytes split every multi-byte voxel somewhere.
  for (std::size_t at = 0; at < bytes.size(); at += 3)
    w.push({reinterpret_cast<const std::byte*>(bytes.data()) + at,
            std::min<std::size_t>(3, bytes.size() - at)});
  ASSERT_TRUE(w.full());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double want = double(in[i]) * s.slope + s.intercept;
    const double got = double(v.as<Out>()[i]);
    if constexpr (std::is_floating_point_v<Out>) {
      EXPECT_NEAR(got, want, std::fabs(want) * 1e-6 + 1e-6) << i;
    } else {
      EXPECT_EQ(got, std::nearbyint(want)) << i;
    }
  }
}

TEST(VoxelWriter, ConvertsEveryStoredTypeWithSwapAndScaling) {
  checkConversion<uint8_t, uint8_t>(StoredType::U8, VoxelType::U8, false, {}, 0, 255);
  checkConversion<int8_t, int16_t>(StoredType::I8, VoxelType::I16, false, {}, -128, 127);
  checkConversion<uint16_t, uint16_t>(StoredType::U16, VoxelType::U16, true, {}, 0, 65535);
  checkConversion<int16_t, int16_t>(StoredType::I16, VoxelType::I16, true, {}, -32768, 32767);
  checkConversion<uint16_t, int16_t>(StoredType::U16, VoxelType::I16, false, {1, -1024}, 0, 4095);
  checkConversion<int32_t, float>(StoredType::I32, VoxelType::F32, true, {}, -1e6, 1e6);
  checkConversion<uint32_t, float>(StoredType::U32, VoxelType::F32, false, {}, 0, 4e9);
  checkConversion<int64_t, float>(StoredType::I64, VoxelType::F32, true, {}, -1e12, 1e12);
  checkConversion<uint64_t, float>(StoredType::U64, VoxelType::F32, false, {}, 0, 1e15);
  checkConversion<float, float>(StoredType::F32, VoxelType::F32, true, {2.5, 1}, -100, 100);
  checkConversion<double, float>(StoredType::F64, VoxelType::F32, true, {}, -1e30, 1e30);
  checkConversion<uint8_t, float>(StoredType::U8, VoxelType::F32, false, {2.208627, 0}, 0, 255);
}

TEST(VoxelWriter, StopsWhenFullAndReportsWhatItUsed) {
  const Dims d{2, 2, 1};
  Volume v = Volume::allocate(d, VoxelType::U8, "t");
  VoxelWriter w(v, d, AxisMap{}, StoredType::U8, false, {});
  const std::string bytes = "abcdef";
  EXPECT_EQ(w.push({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}), 4u);
  EXPECT_TRUE(w.full());
  EXPECT_EQ(v.valueAt(1, 1, 0), double('d'));
}

TEST(TypeChoice, NearestSupportedTypesAndNotes) {
  EXPECT_EQ(chooseVoxelType(StoredType::U8, {}).type, VoxelType::U8);
  EXPECT_EQ(chooseVoxelType(StoredType::I8, {}).type, VoxelType::I16);
  EXPECT_EQ(chooseVoxelType(StoredType::I32, {}).type, VoxelType::F32);
  EXPECT_FALSE(chooseVoxelType(StoredType::I32, {}).note.empty());
  EXPECT_EQ(chooseVoxelType(StoredType::F64, {}).type, VoxelType::F32);
  EXPECT_EQ(chooseVoxelType(StoredType::U16, {1, -1024}, std::pair{0.0, 4095.0}).type,
            VoxelType::I16);                                                     // CT in HU
  EXPECT_EQ(chooseVoxelType(StoredType::U16, {1, -1024}).type, VoxelType::F32);  // full range
  EXPECT_EQ(chooseVoxelType(StoredType::U8, {0.5, 0}).type, VoxelType::F32);
  EXPECT_EQ(chooseVoxelType(StoredType::I32, {}, std::pair{0.0, 1000.0}).type, VoxelType::U16);
}

}  // namespace
}  // namespace volcast::io
