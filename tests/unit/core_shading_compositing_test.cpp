// Blinn-Phong, classification, opacity correction and compositing against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/classify.h"
#include "core/composite.h"
#include "core/shading.h"
#include "test_seed.h"

namespace volcast {
namespace {

using core::make3;
using core::make4;
using core::Vec3;

core::ShadingParams params() {
  core::ShadingParams p;
  p.ambient = 0.2f;
  p.diffuse = 0.6f;
  p.specular = 0.4f;
  p.shininess = 16.0f;
  return p;
}

TEST(CoreShading, HeadlightOnAFacingSurfaceGivesAmbientDiffuseAndFullSpecular) {
  const core::ShadingParams p = params();
  const Vec3 toEye = make3(0, 0, 1);
  // Density grows away from the eye: the outward normal -grad faces the eye.
  const Vec3 c = core::blinnPhong(make3(0.5f, 0.25f, 0.1f), 0.5f, make3(0, 0, -3), toEye, toEye, p);
  const float k = p.ambient + p.diffuse;        // n.l = 1
  const float spec = p.specular * 1.0f * 0.5f;  // n.h = 1, times alpha (premultiplied)
  EXPECT_NEAR(c.x, 0.5f * k + spec, 1e-6f);
  EXPECT_NEAR(c.y, 0.25f * k + spec, 1e-6f);
  EXPECT_NEAR(c.z, 0.1f * k + spec, 1e-6f);
}

TEST(CoreShading, TwoSidedSurfacesLookTheSameFromEitherSide) {
  const core::ShadingParams p = params();
  std::mt19937 rng(volcast::testing::testSeed());
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 g = make3(u(rng), u(rng), u(rng));
    const Vec3 toEye = core::normalize(make3(u(rng), u(rng), u(rng)));
    const Vec3 a = core::blinnPhong(make3(0.3f, 0.3f, 0.3f), 0.3f, g, toEye, toEye, p);
    const Vec3 b = core::blinnPhong(make3(0.3f, 0.3f, 0.3f), 0.3f, -g, toEye, toEye, p);
    EXPECT_NEAR(a.x, b.x, 1e-6f);
    // With a headlight the visible side is always lit: never darker than ambient.
    EXPECT_GE(a.x, 0.3f * p.ambient - 1e-6f);
  }
}

TEST(CoreShading, DiffuseFollowsTheCosineAndLightFromBehindLeavesAmbient) {
  const core::ShadingParams p = params();
  const Vec3 toEye = make3(0, 0, 1), grad = make3(0, 0, -1);
  const float angle = 0.7f;
  const Vec3 toLight = make3(std::sin(angle), 0, std::cos(angle));
  const Vec3 c = core::blinnPhong(make3(1, 1, 1), 1.0f, grad, toEye, toLight, p);
  const Vec3 h = core::normalize(toEye + toLight);
  const float expect =
      p.ambient + p.diffuse * std::cos(angle) + p.specular * std::pow(h.z, p.shininess);
  EXPECT_NEAR(c.x, expect, 1e-5f);
  const Vec3 back = core::blinnPhong(make3(1, 1, 1), 1.0f, grad, toEye, make3(0, 0, -1), p);
  EXPECT_NEAR(back.x, p.ambient, 1e-6f);
}

TEST(CoreShading, FlatRegionsAreUnshaded) {
  const core::ShadingParams p = params();
  const Vec3 c = core::blinnPhong(make3(0.4f, 0.2f, 0), 0.4f, make3(0, 0, 0), make3(0, 0, 1),
                                  make3(0, 0, 1), p);
  EXPECT_NEAR(c.x, 0.4f * (p.ambient + p.diffuse), 1e-6f);
  EXPECT_NEAR(c.z, 0.0f, 1e-6f);
}

TEST(CoreClassify, OpacityCorrectionComposesAcrossSubSteps) {
  // Two half steps must absorb what one full step does: 1 - (1 - a')^2 = a.
  for (float a : {0.0f, 0.01f, 0.3f, 0.9f, 0.999f}) {
    for (float ratio : {0.25f, 0.5f, 1.0f, 2.0f}) {
      const float ac = core::correctOpacity(a, ratio);
      const float n = 1.0f / ratio;
      EXPECT_NEAR(1.0f - std::pow(1.0f - ac, n), a, 2e-5f) << "alpha " << a << " ratio " << ratio;
    }
  }
  EXPECT_EQ(core::correctOpacity(1.0f, 0.5f), 1.0f);
  EXPECT_EQ(core::correctOpacity(0.0f, 0.5f), 0.0f);
}

TEST(CoreClassify, TableLookupInterpolatesLinearlyAndClamps) {
  std::vector<core::Vec4> table;
  const int n = 5;
  for (int i = 0; i < n; ++i)
    table.push_back(make4(float(i), 2.0f * i, 0, 0.1f * i));
  EXPECT_FLOAT_EQ(core::lookupTable(table.data(), n, 0.0f).x, 0.0f);
  EXPECT_FLOAT_EQ(core::lookupTable(table.data(), n, 1.0f).x, 4.0f);
  EXPECT_FLOAT_EQ(core::lookupTable(table.data(), n, 0.3f).x, 1.2f);  // 0.3 * (n - 1)
  EXPECT_FLOAT_EQ(core::lookupTable(table.data(), n, 0.3f).y, 2.4f);
  EXPECT_FLOAT_EQ(core::lookupTable(table.data(), n, -5.0f).x, 0.0f);
  EXPECT_FLOAT_EQ(core::lookupTable(table.data(), n, 7.0f).x, 4.0f);
  EXPECT_FLOAT_EQ(core::normalizeScalar(0.75f, 0.5f, 4.0f), 1.0f);
  EXPECT_FLOAT_EQ(core::normalizeScalar(0.5625f, 0.5f, 4.0f), 0.25f);
  EXPECT_FLOAT_EQ(core::normalizeScalar(0.1f, 0.5f, 4.0f), 0.0f);
}

TEST(CoreComposite, FrontToBackMatchesTheClosedFormForEqualSamples) {
  for (float a : {0.05f, 0.3f, 0.8f}) {
    core::Vec4 acc;
    const float r = 0.7f;
    for (int i = 0; i < 20; ++i)
      core::compositeFrontToBack(acc, make4(r * a, 0, 0, a));
    const float alpha = 1.0f - std::pow(1.0f - a, 20.0f);
    EXPECT_NEAR(acc.w, alpha, 1e-5f);
    EXPECT_NEAR(acc.x, r * alpha, 1e-5f);  // premultiplied colour of a uniform medium
  }
}

TEST(CoreComposite, OrderMattersFrontSampleWins) {
  core::Vec4 acc;
  core::compositeFrontToBack(acc, make4(1, 0, 0, 1));  // opaque red in front
  core::compositeFrontToBack(acc, make4(0, 1, 0, 1));
  EXPECT_FLOAT_EQ(acc.x, 1.0f);
  EXPECT_FLOAT_EQ(acc.y, 0.0f);
  EXPECT_TRUE(core::opaqueEnough(acc, 0.99f));
  const core::Vec4 out = core::overBackground(make4(0.25f, 0, 0, 0.5f), make4(0, 0, 1, 1));
  EXPECT_FLOAT_EQ(out.x, 0.25f);
  EXPECT_FLOAT_EQ(out.z, 0.5f);
  EXPECT_FLOAT_EQ(out.w, 1.0f);
}

}  // namespace
}  // namespace volcast
