// Every dataset in ../shared/data opens with the dims, voxel type and spacing its README states,
// matches the README's "empty" fraction, and renders (a 64x64 CPU image that is not blank).
// Each dataset is loaded once; per-dataset checks (the README's defects, orientation) run on
// that same volume.
#include <cmath>

#include "io_test_util.h"
#include "test_support.h"

namespace volcast {
namespace {

// Extra checks for one dataset, on the volume already loaded (each dataset is loaded once).
using ExtraCheck = void (*)(const Volume& v, const std::vector<std::string>& notes,
                            const std::string& path);

struct DatasetCase {
  const char* path;
  const char* format;  // optional library the format needs ("" when built in)
  Dims dims;
  VoxelType type;  // after loading (README type, or what scaling makes of it)
  std::array<float, 3> spacing;
  double empty;               // README: fraction of voxels <= min + 1% of the range
  double minValue, maxValue;  // NaN: not checked
  ExtraCheck extra = nullptr;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Defects the README lists, repaired and reported.
void embryoShortSlicesAreZeroFilled(const Volume& v, const std::vector<std::string>& notes,
                                    const std::string&) {
  EXPECT_TRUE(iotest::anyContains(notes, "256 of 256 slices decode short")) << notes.size();
  // The last voxel of every slice is the missing one: zero, never uninitialised.
  for (int64_t z = 0; z < 256; ++z)
    EXPECT_EQ(v.valueAt(255, 255, z), 0.0) << "slice " << z;
  EXPECT_EQ(v.valueRange().max, 197.0);
}

void frogtissueIgnoresTheLyingCompressedDataSize(const Volume& v,
                                                 const std::vector<std::string>& notes,
                                                 const std::string& path) {
  EXPECT_TRUE(iotest::anyContains(notes, "CompressedDataSize = 260020"));
  // Inflating only the stated 260020 bytes (what VTK 9.1 does) loses 2670 label voxels; the
  // whole stream keeps them.
  const std::string z = iotest::readBytes(path.substr(0, path.size() - 4) + ".zraw");
  ASSERT_GT(z.size(), 260020u);
  z_stream zs{};
  inflateInit(&zs);
  std::string out(v.byteSize(), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(z.data()));
  zs.avail_in = 260020;
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  inflate(&zs, Z_SYNC_FLUSH);
  inflateEnd(&zs);
  uint64_t truncatedLabels = 0, fullLabels = 0;
  for (uint64_t i = 0; i < zs.total_out; ++i)
    truncatedLabels += out[i] != 0;
  for (uint64_t i = 0; i < v.voxelCount(); ++i)
    fullLabels += v.as<uint8_t>()[i] != 0;
  EXPECT_LT(zs.total_out, v.byteSize());
  EXPECT_EQ(fullLabels - truncatedLabels, 2670u);
}

void dicomSpacingFromPositionsAndHu(const Volume& v, const std::vector<std::string>&,
                                    const std::string&) {
  EXPECT_FLOAT_EQ(v.spacing[2], 2.0f);  // SliceThickness says 3
  // Sorted by position: the first slice is the lowest (IPP z -804.5 of -766.5 ... -804.5).
  EXPECT_NEAR(v.origin[2], -804.5f, 1e-3);
  EXPECT_NEAR(v.origin[0], -249.512f, 1e-2);
  EXPECT_EQ(v.valueRange().min, -1024.0);  // HU: air outside the body
}

void normMgzLiaIsReorientedAroundItsCentre(const Volume& v, const std::vector<std::string>& notes,
                                           const std::string& path) {
  EXPECT_TRUE(iotest::anyContains(notes, "file axes LIA")) << (notes.empty() ? "" : notes[0]);
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(v.direction[a * 3 + a], 1.0f, 1e-6);
  // FreeSurfer puts file voxel (128,128,128) at c_ras. LIA -> LPS: output (x,y,z) is file
  // (x, 255 - z, 255 - y), so that voxel is output (128,127,127). c_ras read independently:
  const std::string gz = iotest::readBytes(path);
  z_stream zs{};
  inflateInit2(&zs, 31);
  unsigned char h[284];
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(gz.data()));
  zs.avail_in = uInt(gz.size());
  zs.next_out = h;
  zs.avail_out = sizeof h;
  inflate(&zs, Z_SYNC_FLUSH);
  inflateEnd(&zs);
  ASSERT_EQ(zs.total_out, sizeof h);
  float c[3];
  for (int i = 0; i < 3; ++i) {
    const unsigned char* p = h + 78 + 4 * i;
    const uint32_t u =
        (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
    std::memcpy(&c[i], &u, 4);
  }
  const float w[3] = {v.origin[0] + 128 * v.spacing[0], v.origin[1] + 127 * v.spacing[1],
                      v.origin[2] + 127 * v.spacing[2]};
  EXPECT_NEAR(w[0], -c[0], 1e-3);
  EXPECT_NEAR(w[1], -c[1], 1e-3);
  EXPECT_NEAR(w[2], c[2], 1e-3);
}

void flairObliqueDirectionsAreKeptAfterFlips(const Volume& v, const std::vector<std::string>&,
                                             const std::string&) {
  // space directions: x ~ (-0.994, 0.050, -0.102), y ~ (-0.016, -0.951, -0.309) in LPS: both
  // reversed into the axis-aligned frame; the oblique rest stays in the direction matrix.
  EXPECT_NEAR(v.direction[0], 0.993592f, 1e-5);
  EXPECT_NEAR(v.direction[3], -0.0497049f, 1e-5);
  EXPECT_NEAR(v.direction[6], 0.10151f, 1e-5);
  EXPECT_NEAR(v.direction[4], 0.950937f, 1e-5);
  EXPECT_NEAR(v.direction[8], 0.945639f, 1e-5);
  // The new voxel 0 is the file's (123, 159, 0): origin + 123*dx + 159*dy.
  const double ox = 64.898239135742202 + 123 * -0.99359200921208746 + 159 * -0.016005020190061219;
  const double oy = 110.4311447143555 + 123 * 0.04970492721885441 + 159 * -0.95093665139041228;
  const double oz = -27.92553901672364 + 123 * -0.10151029228632795 + 159 * -0.30897139733494045;
  EXPECT_NEAR(v.origin[0], ox, 1e-3);
  EXPECT_NEAR(v.origin[1], oy, 1e-3);
  EXPECT_NEAR(v.origin[2], oz, 1e-3);
}

void carotidBigEndianOrigin(const Volume& v, const std::vector<std::string>&, const std::string&) {
  EXPECT_FLOAT_EQ(v.origin[0], 100.0f);
  EXPECT_FLOAT_EQ(v.origin[1], 80.0f);
  EXPECT_FLOAT_EQ(v.origin[2], 1.0f);
}

void smokeDensifiesTheActiveBox(const Volume& v, const std::vector<std::string>&,
                                const std::string&) {
  uint64_t nonzero = 0;
  for (uint64_t i = 0; i < v.voxelCount(); ++i)
    nonzero += v.as<float>()[i] != 0.0f;
  // 1.05 M active voxels (README); a few active voxels may hold the background value 0.
  EXPECT_GT(nonzero, 900000u);
  EXPECT_LE(nonzero, 1060000u);
}

void stackSpacingFromPositions(const Volume& v, const std::vector<std::string>&,
                               const std::string&) {
  EXPECT_FLOAT_EQ(v.spacing[2], 12.0f);  // from ImagePositionPatient
}

// clang-format off
const DatasetCase kDatasets[] = {
    {"kan_inr/nucleon_41x41x41_uint8.raw", "", {41, 41, 41}, VoxelType::U8, {1, 1, 1}, 0.31, kNaN, kNaN},
    {"vtk-data/neghip.slc", "", {66, 66, 66}, VoxelType::U8, {1, 1, 1}, 0.64, kNaN, kNaN},
    {"vtk-data/ironProt.vtk", "", {68, 68, 68}, VoxelType::U8, {1, 1, 1}, 0.74, kNaN, kNaN},
    {"vtk-data/hydrogen/hydrogen.vti", "", {64, 64, 64}, VoxelType::F32, {1, 1, 1}, 0.79, 0, 1},
    {"vtk-data/carotid.vtk", "", {76, 49, 45}, VoxelType::F32, {1, 1, 1}, 0.00, 0, 580, carotidBigEndianOrigin},
    {"vtk-data/headsq/quarter.nhdr", "", {64, 64, 93}, VoxelType::I16, {3.2f, 3.2f, 1.5f}, 0.17, 0, 3926},
    {"vtk-data/HeadMRVolume.mhd", "", {48, 62, 42}, VoxelType::U8, {4, 4, 4}, 0.46, kNaN, kNaN},
    {"vtk-data/froggy/frogtissue.mhd", "", {500, 470, 136}, VoxelType::U8, {1, 1, 1.5f}, 0.964, 0, 29,
     frogtissueIgnoresTheLyingCompressedDataSize},
    {"vtk-data/embryo.slc", "", {256, 256, 256}, VoxelType::U8, {1, 1, 1}, 0.89, 0, 197,
     embryoShortSlicesAreZeroFilled},
    {"vtk-data/avg152T1_RL_nifti.nii.gz", "nifti", {91, 109, 91}, VoxelType::U8, {2, 2, 2}, 0.01, kNaN, kNaN},
    {"vtk-data/DICOM_Stack/data.zip", "dicom", {512, 512, 3}, VoxelType::U16, {0.9765625f, 0.9765625f, 12},
     0.96, kNaN, kNaN, stackSpacingFromPositions},
    {"VolumeRenderingData/OpenSciVis/fuel.nii.gz", "nifti", {64, 33, 32}, VoxelType::U8, {1, 1, 1}, 0.83, kNaN, kNaN},
    {"VolumeRenderingData/OpenSciVis/engine.nii.gz", "nifti", {256, 256, 128}, VoxelType::U8, {1, 1, 1}, 0.81, kNaN, kNaN},
    {"VolumeRenderingData/OpenSciVis/bonsai.nii.gz", "nifti", {256, 256, 256}, VoxelType::U8, {1, 1, 1}, 0.81, kNaN, kNaN},
    {"VolumeRenderingData/OpenSciVis/heptane.nii.gz", "nifti", {302, 302, 302}, VoxelType::U8, {1, 1, 1}, 0.80, kNaN, kNaN},
    // Stored uint8 with scl_slope 2.2086: the slope is applied, so the voxels become f32.
    {"VolumeRenderingData/Prism/AVM.nii.gz", "nifti", {337, 319, 154}, VoxelType::F32, {0.5469f, 0.5469f, 1}, 0.976, kNaN, kNaN},
    {"MRIcroGL10_OLD/carp.nii.gz", "nifti", {256, 512, 256}, VoxelType::U8, {1, 1, 1}, 0.84, 0, 254},
    {"vtk-js/LIDC2.vti", "", {256, 256, 133}, VoxelType::U8, {1.40625f, 1.40625f, 2.5f}, 0.84, kNaN, kNaN},
    {"niivue/MNI152_2009_template.nii.gz", "nifti", {193, 229, 193}, VoxelType::I16, {1, 1, 1}, 0.79, 0, 1570},
    {"niivue/FLAIR.nrrd", "", {124, 160, 140}, VoxelType::U8, {1, 1, 1}, 0.62, kNaN, kNaN,
     flairObliqueDirectionsAreKeptAfterFlips},
    // LIA on disk: reoriented, so y and z swap places (256^3 either way).
    {"niivue/norm.mgz", "", {256, 256, 256}, VoxelType::U8, {1, 1, 1}, 0.91, 0, 125,
     normMgzLiaIsReorientedAroundItsCentre},
    // uint16 stored, 12 bits, Rescale -1024: Hounsfield units fit i16.
    {"TotalSegmentator/example_ct_dicom", "dicom", {512, 512, 20}, VoxelType::I16, {0.9765625f, 0.9765625f, 2},
     0.40, -1024, kNaN, dicomSpacingFromPositionsAndHu},
    {"openvdb-js/smoke.vdb", "vdb", {111, 222, 112}, VoxelType::F32, {0.47619f, 0.47619f, 0.47619f}, 0.88, 0,
     5.71484, smokeDensifiesTheActiveBox},
};
// clang-format on

void PrintTo(const DatasetCase& c, std::ostream* os) {
  *os << c.path;
}

class Datasets : public ::testing::TestWithParam<DatasetCase> {};

TEST_P(Datasets, OpensWithReadmeGeometryAndRenders) {
  const DatasetCase& c = GetParam();
  VOLCAST_REQUIRE_DATASET(path, c.path);
  if (*c.format) {
    VOLCAST_REQUIRE_FORMAT(c.format);
  }
  std::vector<std::string> notes;
  const Volume v = iotest::load(path, &notes);
  EXPECT_EQ(v.dims(), c.dims);
  EXPECT_EQ(v.type(), c.type) << toString(v.type());
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(v.spacing[a], c.spacing[a], 1e-4 * c.spacing[a]) << "axis " << a;
  // The renderer's frame: every index axis within 45 degrees of +x, +y, +z.
  for (int a = 0; a < 3; ++a)
    EXPECT_GT(v.direction[a * 3 + a], 0.7f) << "axis " << a;
  const VolumeSummary s = summarizeVolume(v);
  EXPECT_NEAR(s.fractionBelow, c.empty, 0.006) << "README empty fraction";
  if (!std::isnan(c.minValue)) {
    EXPECT_NEAR(s.range.min, c.minValue, 1e-3);
  }
  if (!std::isnan(c.maxValue)) {
    EXPECT_NEAR(s.range.max, c.maxValue, 1e-3);
  }
  EXPECT_GT(s.range.max, s.range.min);
  if (c.extra) c.extra(v, notes, path);
  const double coverage = iotest::renderCoverage(v);
  // > 12 of 4096 pixels: DICOM_Stack is a 3-slice scout (24 mm thick, 500 mm wide).
  EXPECT_GT(coverage, 0.003) << "the 64x64 render is (nearly) blank";
  EXPECT_LT(coverage, 1.0) << "the 64x64 render is covered all over (no background seen)";
}

INSTANTIATE_TEST_SUITE_P(SharedData, Datasets, ::testing::ValuesIn(kDatasets), [](const auto& p) {
  std::string n = p.param.path;
  n = n.substr(n.find_last_of('/') + 1);
  for (char& ch : n)
    if (!std::isalnum((unsigned char)ch)) ch = '_';
  return n;
});

}  // namespace
}  // namespace volcast
