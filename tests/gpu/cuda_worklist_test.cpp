// The kernel's work-list path with hand-built lists in the core/worklist.h layout (the stage-1
// builder lands separately): lists that cover every sample reproduce the no-skip image exactly;
// lists with gaps and empty regions give the CPU's image; tiles whose lists overflow shared memory
// read them from global memory with the same result.
#include <cstdio>
#include <cstring>

#include "gpu_test_support.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using gputest::Scene;

Scene sceneOf(std::shared_ptr<Volume> v, RenderMode mode, bool shading, const Camera& cam) {
  Scene s;
  s.volume = std::move(v);
  s.camera = cam;
  s.tf = TransferFunction::preset("ct-soft-bone");
  s.options.width = 83;
  s.options.height = 57;
  s.options.mode = mode;
  s.options.shading = shading;
  if (mode == RenderMode::Iso) {
    const auto [lo, hi] = s.tf.resolveWindow(*s.volume);
    s.options.isoValue = 0.5f * (lo + hi);
  }
  return s;
}

core::FrameParams frameOf(const Scene& s) {
  return makeFrameParams(*s.volume, s.camera, s.tf, s.options);
}

bool sameBits(const Image& a, const Image& b) {
  return std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)) == 0;
}

const RenderMode kModes[] = {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso};

TEST(CudaWorklist, CoveringListsReproduceTheNoSkipImageExactly) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(48));
  const uint32_t seed = volcast::testing::testSeed();
  cuda::KernelOptions strict;
  strict.sampler = cuda::SamplerPath::Strict;
  for (RenderMode mode : kModes) {
    for (const auto& [camName, cam] : gputest::testCameras(*v)) {
      const Scene s = sceneOf(v, mode, true, cam);
      const gputest::HandWorklist w = gputest::buildHandWorklist(frameOf(s), 5, 0.0f, seed);
      const cuda::WorklistInput in = w.input();
      for (const cuda::KernelOptions& k : {cuda::KernelOptions{}, strict}) {
        const Image noSkip = gputest::Gpu::instance().render(s, k);
        const Image listed = gputest::Gpu::instance().render(s, k, &in);
        EXPECT_TRUE(sameBits(noSkip, listed))
            << camName << " mode " << int(mode) << " strict " << int(k.sampler) << " seed " << seed;
      }
    }
  }
}

TEST(CudaWorklist, ListsWithGapsAndEmptyRegionsMatchTheCpu) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sparseBlobs(40, 12, volcast::testing::testSeed()));
  const uint32_t seed = volcast::testing::testSeed();
  cuda::KernelOptions strict;
  strict.sampler = cuda::SamplerPath::Strict;
  for (RenderMode mode : kModes) {
    for (const auto& [camName, cam] : gputest::testCameras(*v)) {
      Scene s = sceneOf(v, mode, mode != RenderMode::Mip, cam);
      s.tf = TransferFunction::preset("cool-warm");
      const core::FrameParams f = frameOf(s);
      const gputest::HandWorklist w = gputest::buildHandWorklist(f, 7, 0.6f, seed, 0.2f);
      const core::WorklistView view = w.view();
      const cuda::WorklistInput in = w.input();
      const Image cpu = gputest::renderCpu(s, &view);
      const Image gpuStrict = gputest::Gpu::instance().render(s, strict, &in);
      const gputest::Diff8 ds = gputest::compare8(cpu, gpuStrict);
      EXPECT_LE(ds.maxLinear, 2e-5) << camName << " mode " << int(mode) << " seed " << seed;
      const Image gpuTex = gputest::Gpu::instance().render(s, cuda::KernelOptions{}, &in);
      const gputest::Diff8 dt = gputest::compare8(cpu, gpuTex);
      std::printf("WORKLIST %-12s mode %d strict maxLin %.2e texture psnr %.1f over2 %.4f\n",
                  camName.c_str(), int(mode), ds.maxLinear, dt.psnr, dt.fractionOver);
      EXPECT_GE(dt.psnr, mode == RenderMode::Iso ? 30.0 : 50.0) << camName;
      EXPECT_LE(dt.fractionOver, mode == RenderMode::Iso ? 0.03 : 0.005) << camName;
      // The gaps really skip samples: fewer than without the lists.
      cuda::FrameResult withList, without;
      gputest::Gpu::instance().render(s, strict, &in, &withList);
      gputest::Gpu::instance().render(s, strict, nullptr, &without);
      if (mode == RenderMode::Mip) {
        EXPECT_LT(withList.samples, without.samples);
      }
    }
  }
}

TEST(CudaWorklist, TilesOverflowingSharedMemoryReadTheirListsInPlace) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(40));
  const Scene s = sceneOf(v, RenderMode::Dvr, true, Camera::orbit(*v, 20, 35));
  const gputest::HandWorklist w =
      gputest::buildHandWorklist(frameOf(s), 40, 0.3f, volcast::testing::testSeed());
  const cuda::WorklistInput in = w.input();
  cuda::FrameResult big, small;
  const Image a = gputest::Gpu::instance().render(s, cuda::KernelOptions{}, &in, &big);
  cuda::KernelOptions k;
  k.sharedSegmentCapacity = 50;  // most tiles have 8 regions x 40 segments: global memory
  const Image b = gputest::Gpu::instance().render(s, k, &in, &small);
  EXPECT_EQ(big.tilesFromGlobal, 0);
  EXPECT_GT(small.tilesFromGlobal, 0);
  EXPECT_TRUE(sameBits(a, b));
}

TEST(CudaWorklist, MalformedListsAreRefusedBeforeTheLaunch) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(24));
  const Scene s = sceneOf(v, RenderMode::Dvr, false, Camera::orbit(*v, 0, 0));
  gputest::HandWorklist w = gputest::buildHandWorklist(frameOf(s), 3, 0.0f, 7);
  cuda::WorklistInput in = w.input();
  in.segmentCount -= 1;  // regionBegin points past the end
  EXPECT_THROW(gputest::Gpu::instance().render(s, cuda::KernelOptions{}, &in), Error);
  in = w.input();
  in.regionCount -= 1;  // not the frame's region count
  EXPECT_THROW(gputest::Gpu::instance().render(s, cuda::KernelOptions{}, &in), Error);
  std::swap(w.regionBegin[5], w.regionBegin[6]);
  if (w.regionBegin[5] != w.regionBegin[6]) {
    in = w.input();
    EXPECT_THROW(gputest::Gpu::instance().render(s, cuda::KernelOptions{}, &in), Error);
  }
}

}  // namespace
}  // namespace volcast
