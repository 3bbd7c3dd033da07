// The renderer against closed forms: a constant-density box has transmittance exp(-sigma L).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "volcast/renderer.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

// Orthographic view straight down +y through a box of constant density: every central ray
// crosses L = ny - 1 voxels. Opacity per voxel alpha gives sigma = -ln(1 - alpha).
struct BoxScene {
  std::shared_ptr<Volume> volume;
  Camera camera;
  TransferFunction tf;
  float length;
};

BoxScene constantBoxScene(float alpha) {
  BoxScene s;
  s.volume = std::make_shared<Volume>(testing::constantBox({9, 41, 9}, VoxelType::U8, 200));
  s.camera = Camera::orbit(*s.volume, 0, 0, 1.0f, Projection::Orthographic);
  s.tf = TransferFunction({{0, 1, 1, 1, alpha}, {1, 1, 1, 1, alpha}}, std::pair{0.f, 255.f});
  s.length = 40.0f;
  return s;
}

TEST(RenderClosedForm, ConstantBoxMatchesBeerLambertForSeveralSteps) {
  const float alpha = 0.03f;
  const double sigma = -std::log(1.0 - alpha);
  BoxScene s = constantBoxScene(alpha);
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(s.volume);
  for (float step : {0.25f, 0.5f, 1.0f, 2.0f}) {
    RenderOptions o;
    o.width = o.height = 9;
    o.shading = false;
    o.stepVoxels = step;
    o.terminationAlpha = 1.0f;
    o.background = {0, 0, 0, 0};
    const Image img = r->render(s.camera, s.tf, o, nullptr);
    const float a = img.at(4, 4)[3];
    const double exact = 1.0 - std::exp(-sigma * s.length);
    // The lattice covers L to within one step: |error| <= sigma * step * T.
    EXPECT_NEAR(a, exact, sigma * step * (1 - exact) + 1e-4) << "step " << step;
  }
}

TEST(RenderClosedForm, EarlyTerminationChangesAPixelByAtMostOneMinusThreshold) {
  BoxScene s = constantBoxScene(0.2f);
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(s.volume);
  RenderOptions o;
  o.width = o.height = 16;
  o.background = {0.2f, 0.7f, 0.4f, 1.0f};
  for (float threshold : {0.9f, 0.95f, 0.99f}) {
    o.terminationAlpha = 1.0f;
    const Image full = r->render(s.camera, s.tf, o, nullptr);
    o.terminationAlpha = threshold;
    const Image cut = r->render(s.camera, s.tf, o, nullptr);
    for (size_t i = 0; i < full.floatCount(); ++i) {
      ASSERT_LE(std::fabs(full.data()[i] - cut.data()[i]), 1.0f - threshold + 1e-6f);
    }
  }
}

TEST(RenderDeterminism, SameImageForAnyThreadCount) {
  auto vol = std::make_shared<Volume>(testing::sheppLogan(48));
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(vol);
  const Camera cam = Camera::orbit(*vol, 35, 25);
  const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
  RenderOptions o;
  o.width = 67;
  o.height = 45;
  o.jitter = true;
  std::vector<Image> images;
  for (int t : {1, 2, 7}) {
    o.threads = t;
    images.push_back(r->render(cam, tf, o, nullptr));
  }
  for (size_t i = 1; i < images.size(); ++i) {
    ASSERT_EQ(0, std::memcmp(images[0].data(), images[i].data(), images[0].floatCount() * 4));
  }
}

}  // namespace
}  // namespace volcast
