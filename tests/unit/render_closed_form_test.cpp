// The renderer against closed forms: a constant-density box has transmittance exp(-sigma L).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "closed_form_options.h"
#include "core/camera_frame.h"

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

// Renders the box's central pixel at each step and returns its alpha.
std::vector<float> centralAlphas(const BoxScene& s, const std::vector<float>& steps) {
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(s.volume);
  std::vector<float> out;
  for (float step : steps) {
    out.push_back(r->render(s.camera, s.tf, testing::closedFormOptions(step), nullptr).at(4, 4)[3]);
  }
  return out;
}

const std::vector<float> kSteps = {0.1f, 0.25f, 0.5f, 1.0f, 2.0f};

TEST(RenderClosedForm, ConstantBoxMatchesBeerLambertForSeveralSteps) {
  for (float alpha : {0.01f, 0.03f, 0.1f}) {
    const double sigma = -std::log(1.0 - alpha);
    const BoxScene s = constantBoxScene(alpha);
    const std::vector<float> a = centralAlphas(s, kSteps);
    const double exact = 1.0 - std::exp(-sigma * s.length);
    for (size_t i = 0; i < kSteps.size(); ++i) {
      // Point samples cover L to within one step: |error| <= sigma * step * T.
      EXPECT_NEAR(a[i], exact, sigma * kSteps[i] * (1 - exact) + 1e-4)
          << "alpha " << alpha << " step " << kSteps[i];
    }
  }
}

TEST(RenderClosedForm, OpacityCorrectionMakesTheResultStepIndependent) {
  // Stated tolerance: any two steps agree to sigma * (largest step) * T + 1e-4, because each
  // result stands for a length between L and L + step. Without the correction the results
  // would differ by far more (0.25 voxels: 1 - 0.97^160 = 0.992; 2 voxels: 1 - 0.97^20 = 0.46).
  const float alpha = 0.03f;
  const double sigma = -std::log(1.0 - alpha);
  const BoxScene s = constantBoxScene(alpha);
  const std::vector<float> a = centralAlphas(s, kSteps);
  const double transmittance = std::exp(-sigma * s.length);
  const double tolerance = sigma * kSteps.back() * transmittance + 1e-4;
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  EXPECT_LE(*hi - *lo, tolerance) << "alphas from " << *lo << " to " << *hi;
  EXPECT_LT(tolerance, 0.02);  // and that tolerance is tight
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

bool identical(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)) == 0;
}

// A CPU renderer holding a Shepp-Logan phantom of the given side.
struct PhantomRenderer {
  std::shared_ptr<Volume> volume;
  std::unique_ptr<Renderer> renderer;
};
PhantomRenderer cpuPhantom(int side) {
  PhantomRenderer p{std::make_shared<Volume>(testing::sheppLogan(side)),
                    Renderer::create(Backend::Cpu)};
  p.renderer->setVolume(p.volume);
  return p;
}

TEST(RenderDeterminism, SameImageForAnyThreadCountInEveryMode) {
  auto [vol, r] = cpuPhantom(48);
  const Camera cam = Camera::orbit(*vol, 35, 25);
  const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
  for (RenderMode mode : {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso}) {
    RenderOptions o;
    o.width = 67;
    o.height = 45;
    o.mode = mode;
    o.isoValue = 40;
    o.jitter = true;
    o.tileWidth = 8;  // more tiles than threads, so the schedule really varies
    std::vector<Image> images;
    for (int t : {1, 2, 7}) {
      o.threads = t;
      RenderStats stats;
      images.push_back(r->render(cam, tf, o, &stats));
      // The fast path (the default) runs at most as many threads as the machine has.
      EXPECT_GE(stats.threads, 1);
      EXPECT_LE(stats.threads, t);
    }
    for (size_t i = 1; i < images.size(); ++i) {
      EXPECT_TRUE(identical(images[0], images[i]))
          << toString(mode) << " differs at " << (i == 1 ? 2 : 7) << " threads";
    }
  }
}

TEST(RenderDeterminism, JitterIsDeterministicPerPixelAndOffByDefault) {
  auto [vol, r] = cpuPhantom(40);
  const Camera cam = Camera::orbit(*vol, 10, 30);
  const TransferFunction tf = TransferFunction::preset("phantom");
  RenderOptions o;
  o.width = o.height = 40;
  EXPECT_FALSE(o.jitter);
  const Image plain = r->render(cam, tf, o, nullptr);
  o.jitter = true;
  const Image j1 = r->render(cam, tf, o, nullptr);
  const Image j2 = r->render(cam, tf, o, nullptr);
  o.jitterSeed = 17;
  const Image j3 = r->render(cam, tf, o, nullptr);
  EXPECT_TRUE(identical(j1, j2));
  EXPECT_FALSE(identical(plain, j1));
  EXPECT_FALSE(identical(j1, j3));
  // The offsets are spread over [0, 1): mean near 1/2, no value outside.
  double sum = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float u = core::pixelJitter(x, y, 0);
      ASSERT_GE(u, 0.0f);
      ASSERT_LT(u, 1.0f);
      sum += u;
    }
  }
  EXPECT_NEAR(sum / 4096.0, 0.5, 0.02);
}

}  // namespace
}  // namespace volcast
