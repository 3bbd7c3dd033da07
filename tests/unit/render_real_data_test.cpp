// A real dataset from ../shared/data: the 41^3 nucleon (headerless raw, u8).
#include <gtest/gtest.h>

#include "test_support.h"
#include "volcast/io.h"
#include "volcast/renderer.h"

namespace volcast {
namespace {

std::shared_ptr<Volume> loadNucleon(const std::string& path) {
  LoadOptions opt;
  opt.raw = RawParams{};
  opt.raw->dims = {41, 41, 41};
  opt.raw->type = VoxelType::U8;
  return std::make_shared<Volume>(loadVolume(path, opt));
}

TEST(RenderRealData, NucleonMipIsTheColumnMaximum) {
  VOLCAST_REQUIRE_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  const auto vol = loadNucleon(path);
  ASSERT_GT(vol->valueRange().max, vol->valueRange().min);
  // Orthographic along +y with pixel centres on the voxel columns, samples on voxel centres.
  Camera cam = Camera::lookAt({20, -10, 20}, {20, 0, 20}, {0, 0, 1});
  cam.projection = Projection::Orthographic;
  cam.orthoHeight = 41;
  RenderOptions o;
  o.width = o.height = 41;
  o.mode = RenderMode::Mip;
  const TransferFunction ramp({{0, 0, 0, 0, 1}, {1, 1, 1, 1, 1}}, std::pair{0.0f, 255.0f});
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(vol);
  const Image img = r->render(cam, ramp, o, nullptr);
  double brightest = 0;
  for (int row = 0; row < 41; ++row) {
    for (int x = 0; x < 41; ++x) {
      double mx = 0;
      for (int y = 0; y < 41; ++y)
        mx = std::max(mx, vol->valueAt(x, y, 40 - row));
      ASSERT_NEAR(img.at(x, row)[0], mx / 255.0, 2e-5) << "column " << x << "," << 40 - row;
      brightest = std::max(brightest, mx);
    }
  }
  EXPECT_EQ(brightest, vol->valueRange().max);
}

TEST(RenderRealData, NucleonDvrShowsAShadedObjectInTheMiddle) {
  VOLCAST_REQUIRE_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  const auto vol = loadNucleon(path);
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(vol);
  RenderOptions o;
  o.width = o.height = 64;
  o.background = {0, 0, 0, 0};
  RenderStats stats;
  const Image img =
      r->render(Camera::orbit(*vol, 45, 30), TransferFunction::preset("cool-warm"), o, &stats);
  EXPECT_GT(img.at(32, 32)[3], 0.5f);  // the centre is covered
  EXPECT_EQ(img.at(0, 0)[3], 0.0f);    // the corner ray misses the volume
  EXPECT_EQ(stats.rays, 64u * 64u);
  EXPECT_GT(stats.samples, 64u * 64u);
}

}  // namespace
}  // namespace volcast
