// MIP and isosurface images against closed forms, through the public Renderer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/frame.h"
#include "model/frame_setup.h"
#include "test_seed.h"
#include "volcast/renderer.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

// Identity TF: colour = window position, opaque.
TransferFunction identityTf(float lo, float hi) {
  return TransferFunction({{0, 0, 0, 0, 1}, {1, 1, 1, 1, 1}}, std::pair{lo, hi});
}

// An orthographic camera looking along +y whose pixel centres sit on the voxel columns
// (x = column, z = ny - 1 - row) and whose sample lattice (step 0.5) hits every voxel centre.
Camera columnCamera(const Volume& v) {
  const Dims d = v.dims();
  const float cx = 0.5f * float(d.x - 1), cz = 0.5f * float(d.z - 1);
  Camera cam = Camera::lookAt({cx, -10, cz}, {cx, 0, cz}, {0, 0, 1});
  cam.projection = Projection::Orthographic;
  cam.orthoHeight = float(d.z);
  return cam;
}

TEST(RenderModes, MipIsTheColumnMaximumOfARandomVolume) {
  std::mt19937 rng(volcast::testing::testSeed());
  const Dims d{13, 17, 11};
  auto vol = std::make_shared<Volume>(testing::randomVolume(d, VoxelType::U16, rng(), 0, 65535));
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(vol);
  RenderOptions o;
  o.width = int(d.x);
  o.height = int(d.z);
  o.mode = RenderMode::Mip;
  o.stepVoxels = 0.5f;
  o.background = {0, 0, 1, 1};
  const Image img = r->render(columnCamera(*vol), identityTf(0, 65535), o, nullptr);
  for (int row = 0; row < o.height; ++row) {
    for (int x = 0; x < o.width; ++x) {
      const int z = int(d.z) - 1 - row;
      double mx = 0;
      for (int y = 0; y < d.y; ++y)
        mx = std::max(mx, vol->valueAt(x, y, z));
      const auto px = img.at(x, row);
      ASSERT_NEAR(px[0], mx / 65535.0, 2e-5) << "column " << x << "," << z;
      ASSERT_NEAR(px[3], 1.0f, 1e-6f);
    }
  }
}

TEST(RenderModes, ShadedIsosurfaceOfALinearFieldMatchesTheClosedForm) {
  // f = c0 + c . index; with anisotropic spacing the world gradient is c / spacing.
  const float c0 = 0.2f, cx = 0.05f, cy = -0.03f, cz = 0.04f;
  auto vol = std::make_shared<Volume>(testing::linearField({40, 30, 24}, c0, cx, cy, cz));
  vol->spacing = {0.8f, 1.2f, 1.5f};
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(vol);
  const Camera cam = Camera::orbit(*vol, 25, 30, 0.8f);
  RenderOptions o;
  o.width = 48;
  o.height = 40;
  o.mode = RenderMode::Iso;
  o.isoValue = 1.0f;
  o.background = {0, 0, 0, 0};
  const float window = 2.5f;
  const TransferFunction tf = identityTf(0, window);
  const Image img = r->render(cam, tf, o, nullptr);

  const core::FrameParams f = makeFrameParams(*vol, cam, tf, o);
  const core::Vec3 grad =
      core::make3(cx / vol->spacing[0], cy / vol->spacing[1], cz / vol->spacing[2]);
  const core::Vec3 n = core::normalize(grad);
  const float grey = o.isoValue / window;  // the TF colour at the iso value
  int checked = 0, empty = 0;
  for (int y = 0; y < o.height; ++y) {
    for (int x = 0; x < o.width; ++x) {
      const auto px = img.at(x, y);
      const core::PixelRay pr = core::setupPixelRay(f, x, y);
      if (core::isEmpty(pr.box)) {
        EXPECT_EQ(px[3], 0.0f);
        ++empty;
        continue;
      }
      const core::Vec3 o0 = pr.index.origin, dd = pr.index.dir;
      const float tStar = (o.isoValue - c0 - (cx * o0.x + cy * o0.y + cz * o0.z)) /
                          (cx * dd.x + cy * dd.y + cz * dd.z);
      const core::Vec3 hit = core::pointAt(pr.index, tStar);
      // Away from the faces (where clamped central differences bend the gradient) and well
      // inside the sampled interval, the surface is found and shaded as the closed form says.
      const bool interior = hit.x > 1.5f && hit.y > 1.5f && hit.z > 1.5f && hit.x < 37.5f &&
                            hit.y < 27.5f && hit.z < 21.5f;
      if (!interior || tStar < pr.box.t0 + f.march.dt || tStar > pr.box.t1 - f.march.dt) continue;
      ASSERT_EQ(px[3], 1.0f) << "pixel " << x << "," << y;
      const float nv = std::fabs(core::dot(n, pr.world.dir));  // two-sided headlight
      const float expect =
          grey * (o.ambient + o.diffuse * nv) + o.specular * std::pow(nv, o.shininess);
      EXPECT_NEAR(px[0], expect, 2e-4f) << "pixel " << x << "," << y;
      EXPECT_NEAR(px[2], expect, 2e-4f);
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
  EXPECT_GT(empty, 10);
}

TEST(RenderModes, UnshadedDvrOfAnEmptyTfShowsTheBackground) {
  auto vol = std::make_shared<Volume>(testing::sheppLogan(32));
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(vol);
  RenderOptions o;
  o.width = o.height = 24;
  o.background = {0.25f, 0.5f, 0.75f, 1.0f};
  const TransferFunction none({{0, 1, 1, 1, 0}, {1, 1, 1, 1, 0}});
  RenderStats stats;
  const Image img = r->render(Camera::orbit(*vol, 0, 0), none, o, &stats);
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 24; ++x) {
      ASSERT_FLOAT_EQ(img.at(x, y)[0], 0.25f);
      ASSERT_FLOAT_EQ(img.at(x, y)[2], 0.75f);
    }
  }
  EXPECT_EQ(stats.rays, 24u * 24u);
  EXPECT_GT(stats.samples, 0u);
  EXPECT_EQ(stats.backend, "cpu");
}

}  // namespace
}  // namespace volcast
