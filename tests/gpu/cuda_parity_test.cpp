// CPU reference vs CUDA images of the same scenes: procedural and real volumes, every mode,
// shaded and unshaded, several cameras (one inside the volume).
//
// Tolerances, written down:
//  * Strict path (float trilinear from global memory, table from memory, no FMA contraction):
//    the CPU's arithmetic; only powf in the specular term may round differently, so every
//    linear channel agrees to 2e-5.
//  * Texture path: the texture unit's trilinear weights are 8-bit fixed point, so a sample
//    differs from the float one by up to ~1/512 of the local voxel difference (relative L2 of
//    1e-5 to 3e-5 on smooth data), more in gradients. DVR and MIP: PSNR >= 50 dB and at least
//    99.5 % of pixels within 2/255 on the 8-bit output (the few others lie on edges where the
//    termination threshold or a steep TF ramp is crossed one sample apart).
//    Isosurfaces are discontinuous: a silhouette pixel hits on one backend and misses on the
//    other, so PSNR >= 30 dB and at least 97 % of pixels within 2/255.
#include <cstdio>

#include "gpu_test_support.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using gputest::Scene;

// Every mode with every test camera, 100 x 70: not a multiple of the 32 x 4 tile, partial tiles
// at the edges.
std::vector<Scene> scenesOf(const std::string& name, std::shared_ptr<Volume> v,
                            const TransferFunction& tf) {
  return gputest::scenesOf(name, std::move(v), tf, 100, 70, std::size(gputest::kModes));
}

void expectTextureParity(const Scene& s, const Image& cpu, const Image& gpu) {
  gputest::expectTextureParity("PARITY", 44, s, cpu, gpu);
}

void expectStrictParity(const Scene& s, const Image& cpu, const Image& gpu) {
  const gputest::Diff8 d = gputest::compare8(cpu, gpu);
  std::printf("PARITY strict  %-44s maxLin %.2e differing %ld\n", s.name.c_str(), d.maxLinear,
              d.differing);
  EXPECT_LE(d.maxLinear, 2e-5) << s.name;
}

void checkVolume(const std::string& name, std::shared_ptr<Volume> v, const TransferFunction& tf,
                 bool strictToo) {
  cuda::KernelOptions tex;  // defaults: texture sampling, table in shared memory
  cuda::KernelOptions texTf;
  texTf.table = cuda::TablePath::Texture;
  cuda::KernelOptions strict;
  strict.sampler = cuda::SamplerPath::Strict;
  for (const Scene& s : scenesOf(name, v, tf)) {
    const Image cpu = gputest::renderCpu(s);
    expectTextureParity(s, cpu, gputest::Gpu::instance().render(s, tex));
    Scene s2 = s;
    s2.name += "/tf-texture";
    expectTextureParity(s2, cpu, gputest::Gpu::instance().render(s, texTf));
    if (strictToo) expectStrictParity(s, cpu, gputest::Gpu::instance().render(s, strict));
  }
}

TEST(CudaParity, SheppLoganU8) {
  VOLCAST_REQUIRE_GPU();
  checkVolume("shepp64-u8", std::make_shared<Volume>(testing::sheppLogan(64)),
              TransferFunction::preset("ct-soft-bone"), true);
}

TEST(CudaParity, MarschnerLobbF32) {
  VOLCAST_REQUIRE_GPU();
  checkVolume("ml41-f32", std::make_shared<Volume>(testing::marschnerLobb(41)),
              TransferFunction::preset("cool-warm"), true);
}

TEST(CudaParity, SheppLoganU16AnisotropicSpacing) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(40, VoxelType::U16));
  v->spacing = {1.0f, 1.3f, 0.8f};
  v->origin = {-5.0f, 2.0f, 1.0f};
  checkVolume("shepp40-u16-aniso", v, TransferFunction::preset("ct-bone"), true);
}

TEST(CudaParity, SheppLoganI16) {
  VOLCAST_REQUIRE_GPU();
  checkVolume("shepp40-i16", std::make_shared<Volume>(testing::sheppLogan(40, VoxelType::I16)),
              TransferFunction::preset("mri"), true);
}

TEST(CudaParity, NucleonU8) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  RawParams p;
  p.dims = {41, 41, 41};
  p.type = VoxelType::U8;
  checkVolume("nucleon", std::make_shared<Volume>(loadRaw(path, p)),
              TransferFunction::preset("cool-warm"), true);
}

TEST(CudaParity, HeadMrU8Spacing4) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(path, "vtk-data/HeadMRVolume.raw");
  RawParams p;
  p.dims = {48, 62, 42};
  p.type = VoxelType::U8;
  p.spacing = {4, 4, 4};
  checkVolume("headmr", std::make_shared<Volume>(loadRaw(path, p)), TransferFunction::preset("mri"),
              false);
}

TEST(CudaParity, HeadsqI16Anisotropic) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(dir, "vtk-data/headsq");
  checkVolume("headsq", std::make_shared<Volume>(gputest::loadHeadsq(dir)),
              TransferFunction::preset("ct-soft-bone"), true);
}

TEST(CudaParity, CarotidF32BigEndian) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(path, "vtk-data/carotid.vtk");
  auto v = std::make_shared<Volume>(gputest::loadCarotidScalars(path));
  v->origin = {100, 80, 1};
  checkVolume("carotid", v, TransferFunction::preset("cool-warm"), false);
}

// Options that change the march: a jittered lattice, a fixed light, a coloured background,
// no early termination, a coarse step.
TEST(CudaParity, JitterLightBackgroundAndSteps) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(48));
  cuda::KernelOptions strict;
  strict.sampler = cuda::SamplerPath::Strict;
  for (float step : {0.3f, 1.0f, 2.5f}) {
    Scene s;
    s.name = "shepp48/jitter-light-bg/step" + std::to_string(step);
    s.volume = v;
    s.camera = Camera::orbit(*v, 200, -35);
    s.tf = TransferFunction::preset("ct-soft-bone");
    s.options.width = 77;
    s.options.height = 61;
    s.options.stepVoxels = step;
    s.options.jitter = true;
    s.options.jitterSeed = 1234u + unsigned(step * 10);
    s.options.lightDirection = std::array<float, 3>{0.3f, -0.5f, 0.8f};
    s.options.background = {0.2f, 0.3f, 0.6f, 1.0f};
    s.options.terminationAlpha = step > 2 ? 1.0f : 0.95f;
    const Image cpu = gputest::renderCpu(s);
    expectTextureParity(s, cpu, gputest::Gpu::instance().render(s, cuda::KernelOptions{}));
    expectStrictParity(s, cpu, gputest::Gpu::instance().render(s, strict));
  }
}

// Tile shapes and region sizes other than the seed's: the image must not depend on them.
TEST(CudaParity, TileShapesDoNotChangeTheImage) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(48));
  Scene s;
  s.name = "shepp48/tiles";
  s.volume = v;
  s.camera = Camera::orbit(*v, 60, 10);
  s.tf = TransferFunction::preset("ct-soft-bone");
  s.options.width = 90;
  s.options.height = 67;
  cuda::KernelOptions strict;
  strict.sampler = cuda::SamplerPath::Strict;
  const Image ref = gputest::Gpu::instance().render(s, cuda::KernelOptions{});
  const Image refStrict = gputest::Gpu::instance().render(s, strict);
  struct Shape {
    int w, h, k;
  };
  for (const Shape sh : {Shape{16, 8, 4}, Shape{8, 8, 4}, Shape{32, 8, 4}, Shape{16, 16, 8},
                         Shape{32, 4, 2}, Shape{7, 5, 3}, Shape{64, 8, 1}}) {
    Scene t = s;
    t.options.tileWidth = sh.w;
    t.options.tileHeight = sh.h;
    t.options.regionSize = sh.k;
    const Image img = gputest::Gpu::instance().render(t, cuda::KernelOptions{});
    EXPECT_EQ(0, std::memcmp(ref.data(), img.data(), ref.floatCount() * sizeof(float)))
        << "tile " << sh.w << "x" << sh.h << " k " << sh.k;
    const Image imgStrict = gputest::Gpu::instance().render(t, strict);
    EXPECT_EQ(0, std::memcmp(refStrict.data(), imgStrict.data(), ref.floatCount() * sizeof(float)))
        << "strict tile " << sh.w << "x" << sh.h << " k " << sh.k;
  }
}

}  // namespace
}  // namespace volcast
