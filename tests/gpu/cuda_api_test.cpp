// The CUDA backend through the public API and its failure modes: which backend runs, stats,
// clear errors for volumes that do not fit, determinism, every pixel written, a closed form.
#include <cmath>
#include <cstring>

#include "closed_form_options.h"
#include "gpu_test_support.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

TEST(CudaMemoryCheck, RefusesWhatDoesNotFitAndNamesBothSizes) {
  // Pure arithmetic: runs without a device too.
  EXPECT_NO_THROW(cuda::requireDeviceMemory(1ull << 30, 4ull << 30, 8ull << 30, "v", "GPU"));
  gputest::expectErrorNamingAll(
      [] {
        cuda::requireDeviceMemory(6ull << 30, 4ull << 30, 8ull << 30, "big.raw (2048^3 u8)",
                                  "GPU X");
      },
      ErrorKind::Runtime, {"big.raw", "6144.0 MiB", "4096.0 MiB free", "GPU X"});
  // The reserve counts: exactly the free size does not fit.
  EXPECT_THROW(cuda::requireDeviceMemory(4ull << 30, 4ull << 30, 8ull << 30, "v", "GPU"), Error);
}

TEST(CudaBackend, CreateReportsCudaAndTheCard) {
  VOLCAST_REQUIRE_GPU();
  auto r = Renderer::create(Backend::Cuda);
  EXPECT_EQ(r->backendName(), "cuda");
  auto autoR = Renderer::create(Backend::Auto);
  EXPECT_EQ(autoR->backendName(), "cuda") << "auto must pick CUDA when a device is present";
  auto v = std::make_shared<Volume>(testing::sheppLogan(32));
  r->setVolume(v);
  RenderOptions o;
  o.width = 64;
  o.height = 48;
  RenderStats st;
  const Image img =
      r->render(Camera::orbit(*v, 30, 20), TransferFunction::preset("ct-bone"), o, &st);
  EXPECT_EQ(st.backend, "cuda");
  EXPECT_NE(st.device.find("sm_"), std::string::npos) << st.device;
  EXPECT_GT(st.samples, 0u);
  EXPECT_EQ(st.rays, 64u * 48u);
  EXPECT_GT(st.stage2Ms, 0.0);
  std::printf("device: %s\n", st.device.c_str());
}

TEST(CudaBackend, SampleCountMatchesTheCpu) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(40));
  gputest::Scene s = testing::makeScene("", v, Camera::orbit(*v, 45, 30),
                                        TransferFunction::preset("ct-soft-bone"), 50, 40);
  s.options.mode = RenderMode::Mip;  // no termination: the count depends on geometry only
  const core::FrameParams f = makeFrameParams(*v, s.camera, s.tf, s.options);
  const auto table = bakeTransferTable(s.tf, s.options);
  Image cpuImg(50, 40);
  const auto cpuR =
      cpu::renderFrame(*v, f, table.data(), int(table.size()), nullptr, cpuImg.data(), 0);
  cuda::FrameResult r;
  cuda::KernelOptions k;
  k.countFetches = true;
  gputest::Gpu::instance().render(s, k, nullptr, &r);
  EXPECT_EQ(r.samples, cpuR.samples);
  EXPECT_EQ(r.fetches, cpuR.samples) << "MIP fetches once per sample";
}

TEST(CudaBackend, VolumeLargerThanTheCardFailsBeforeCopying) {
  VOLCAST_REQUIRE_GPU();
  // 16384 x 8192 x 2048 u8 = 256 GiB: larger than any card here. The voxels are never read (the
  // check comes first), so a tiny buffer stands behind the claimed size.
  auto bytes = std::shared_ptr<std::byte[]>(new std::byte[64]);
  auto v = std::make_shared<Volume>(
      Volume::wrap({16384, 8192, 2048}, VoxelType::U8, bytes, bytes.get()));
  v->source = "huge.raw";
  auto r = Renderer::create(Backend::Cuda);
  const std::string m = gputest::expectErrorNamingAll([&] { r->setVolume(v); }, ErrorKind::Runtime,
                                                      {"huge.raw", "free"});
  std::printf("message: %s\n", m.c_str());
}

TEST(CudaBackend, DimsOverTheTextureLimitFailClearly) {
  VOLCAST_REQUIRE_GPU();
  auto bytes = std::shared_ptr<std::byte[]>(new std::byte[64]);
  auto v =
      std::make_shared<Volume>(Volume::wrap({1 << 20, 2, 2}, VoxelType::U8, bytes, bytes.get()));
  v->source = "long.raw";
  auto r = Renderer::create(Backend::Cuda);
  gputest::expectErrorNaming([&] { r->setVolume(v); }, ErrorKind::Runtime, "3D texture limit");
}

TEST(CudaBackend, TileNeedingTooManyThreadsIsAUsageError) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(16));
  auto r = Renderer::create(Backend::Cuda);
  r->setVolume(v);
  RenderOptions o;
  o.width = o.height = 64;
  o.tileWidth = 64;
  o.tileHeight = 16;  // 1024 threads
  gputest::expectErrorNaming(
      [&] { r->render(Camera::orbit(*v, 0, 0), TransferFunction::preset("ct-bone"), o, nullptr); },
      ErrorKind::Usage, "64x16");
}

TEST(CudaBackend, EveryPixelIsWrittenAndRendersRepeatBitForBit) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(
      testing::randomVolume({23, 31, 17}, VoxelType::U8, volcast::testing::testSeed()));
  gputest::Scene s = testing::makeScene("", v, Camera::orbit(*v, 10, 70),
                                        TransferFunction::preset("grayscale"), 131, 29);
  s.options.background = {0.1f, 0.2f, 0.3f, 0.5f};
  cuda::KernelOptions k;
  k.poisonImage = true;  // NaN in every channel before the launch
  const Image a = gputest::Gpu::instance().render(s, k);
  const Image b = gputest::Gpu::instance().render(s, k);
  EXPECT_TRUE(gputest::allFinite(a)) << "a pixel was not written";
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)));
  // Pixels whose rays miss the volume show exactly the premultiplied background.
  const auto corner = a.at(0, 0);
  const core::PixelRay ray =
      core::setupPixelRay(makeFrameParams(*v, s.camera, s.tf, s.options), 0, 0);
  if (core::isEmpty(ray.box)) {
    EXPECT_FLOAT_EQ(corner[0], 0.1f * 0.5f);
    EXPECT_FLOAT_EQ(corner[3], 0.5f);
  }
}

TEST(CudaBackend, ConstantBoxMatchesBeerLambert) {
  VOLCAST_REQUIRE_GPU();
  const float alpha = 0.03f;
  const double sigma = -std::log(1.0 - alpha);
  auto v = std::make_shared<Volume>(testing::constantBox({9, 41, 9}, VoxelType::U8, 200));
  const Camera cam = Camera::orbit(*v, 0, 0, 1.0f, Projection::Orthographic);
  const TransferFunction tf({{0, 1, 1, 1, alpha}, {1, 1, 1, 1, alpha}}, std::pair{0.f, 255.f});
  auto r = Renderer::create(Backend::Cuda);
  r->setVolume(v);
  for (float step : {0.25f, 0.5f, 1.0f, 2.0f}) {
    const Image img = r->render(cam, tf, testing::closedFormOptions(step), nullptr);
    const double exact = 1.0 - std::exp(-sigma * 40.0);
    EXPECT_NEAR(img.at(4, 4)[3], exact, sigma * step * (1 - exact) + 1e-4) << "step " << step;
  }
}

TEST(CudaBackend, ReplacingTheVolumeAndTheTableTakesEffect) {
  VOLCAST_REQUIRE_GPU();
  auto a = std::make_shared<Volume>(testing::constantBox({8, 8, 8}, VoxelType::U8, 255));
  auto b = std::make_shared<Volume>(testing::constantBox({12, 8, 8}, VoxelType::U8, 0));
  auto r = Renderer::create(Backend::Cuda);
  RenderOptions o;
  o.width = o.height = 8;
  o.shading = false;
  o.background = {0, 0, 0, 0};
  const TransferFunction opaqueTop({{0, 1, 0, 0, 0}, {1, 1, 0, 0, 1}}, std::pair{0.f, 255.f});
  const TransferFunction clear({{0, 0, 0, 0, 0}, {1, 0, 0, 0, 0}}, std::pair{0.f, 255.f});
  r->setVolume(a);
  EXPECT_GT(r->render(Camera::orbit(*a, 0, 0), opaqueTop, o).at(4, 4)[3], 0.9f);
  EXPECT_EQ(r->render(Camera::orbit(*a, 0, 0), clear, o).at(4, 4)[3], 0.0f);
  r->setVolume(b);
  EXPECT_EQ(r->render(Camera::orbit(*b, 0, 0), opaqueTop, o).at(4, 4)[3], 0.0f);
}

}  // namespace
}  // namespace volcast
