// The clipping box of RenderOptions against closed forms: clipping a constant-density box along
// the view shortens every ray's path (Beer-Lambert with the clipped length), clipping across the
// view removes exactly the pixels whose rays miss the clipped box.
#include <gtest/gtest.h>

#include <cmath>

#include "volcast/error.h"
#include "volcast/renderer.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

struct ClipScene {
  std::shared_ptr<Volume> volume =
      std::make_shared<Volume>(testing::constantBox({9, 41, 9}, VoxelType::U8, 200));
  // Orthographic, looking along +y: every central ray crosses y = 0 .. 40 (L = 40 voxels).
  Camera camera = Camera::orbit(*volume, 0, 0, 1.0f, Projection::Orthographic);
  float alpha = 0.03f;
  TransferFunction tf{{{0, 1, 1, 1, alpha}, {1, 1, 1, 1, alpha}}, std::pair{0.f, 255.f}};
};

RenderOptions exactOptions(int size) {
  RenderOptions o;
  o.width = o.height = size;
  o.shading = false;
  o.stepVoxels = 0.25f;
  o.terminationAlpha = 1.0f;
  o.background = {0, 0, 0, 0};
  return o;
}

TEST(RenderClip, ClippingAlongTheViewShortensThePathAsBeerLambertSays) {
  ClipScene s;
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(s.volume);
  const double sigma = -std::log(1.0 - s.alpha);
  for (auto [lo, hi] : {std::pair{0.0f, 1.0f}, std::pair{0.25f, 0.75f}, std::pair{0.5f, 0.6f}}) {
    RenderOptions o = exactOptions(9);
    o.clipMin[1] = lo;
    o.clipMax[1] = hi;
    const Image img = r->render(s.camera, s.tf, o, nullptr);
    const double length = 40.0 * (hi - lo);
    const double exact = 1.0 - std::exp(-sigma * length);
    EXPECT_NEAR(img.at(4, 4)[3], exact, sigma * o.stepVoxels * (1 - exact) + 1e-4)
        << "clip y " << lo << ".." << hi;
  }
}

TEST(RenderClip, ClippingAcrossTheViewRemovesOneSideOfTheImage) {
  ClipScene s;
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(s.volume);
  const int n = 48;
  const Image full = r->render(s.camera, s.tf, exactOptions(n), nullptr);
  RenderOptions o = exactOptions(n);
  o.clipMax[0] = 0.5f;  // keep x <= 4 of 0..8; +x is to the right in this view
  const Image half = r->render(s.camera, s.tf, o, nullptr);
  int litFull = 0, litHalf = 0, rightmostFull = -1, rightmostHalf = -1;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const bool f = full.at(x, y)[3] > 0.01f, h = half.at(x, y)[3] > 0.01f;
      ASSERT_FALSE(h && !f) << "a clipped image lit a pixel the full image did not: " << x << ","
                            << y;
      if (h) {
        // Where the clipped box is hit, the ray crosses the same depth as before.
        ASSERT_NEAR(half.at(x, y)[3], full.at(x, y)[3], 1e-5f) << x << "," << y;
      }
      litFull += f;
      litHalf += h;
      if (f) rightmostFull = std::max(rightmostFull, x);
      if (h) rightmostHalf = std::max(rightmostHalf, x);
    }
  }
  ASSERT_GT(litFull, 0);
  // Half of the box's width (4 of 8 voxels) survives: about half of the lit pixels.
  EXPECT_NEAR(double(litHalf) / litFull, 0.5, 0.1);
  const int leftmostFull = [&] {
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        if (full.at(x, y)[3] > 0.01f) return x;
    return n;
  }();
  const int middle = (leftmostFull + rightmostFull) / 2;
  EXPECT_LE(rightmostHalf, middle + 1);
  EXPECT_LT(rightmostHalf, rightmostFull);
}

TEST(RenderClip, ValidateRefusesBadBoxesNamingTheAxis) {
  RenderOptions o;
  o.clipMin[2] = 0.7f;
  o.clipMax[2] = 0.7f;
  try {
    o.validate();
    FAIL() << "an empty clip box was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("clip z max"), std::string::npos) << e.what();
  }
  RenderOptions o2;
  o2.clipMin[0] = -0.1f;
  EXPECT_THROW(o2.validate(), Error);
  RenderOptions o3;
  o3.clipMax[1] = std::nanf("");
  EXPECT_THROW(o3.validate(), Error);
}

}  // namespace
}  // namespace volcast
