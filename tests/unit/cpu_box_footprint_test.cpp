// The fast path's box footprint (cpu/box_footprint.h): on fresh random volumes and cameras
// (perspective and orthographic, outside and inside the box, seed printed), no pixel outside
// the footprint has a ray that meets the box (core::setupPixelRay, the reference's ray), and the
// footprint is within a few pixels of the pixels that do.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/frame.h"
#include "cpu/box_footprint.h"
#include "model/frame_setup.h"
#include "test_seed.h"
#include "volcast/camera.h"
#include "volcast/transfer_function.h"

namespace volcast {
namespace {

struct Scene {
  Volume volume;
  Camera camera;
  RenderOptions options;
};

Scene randomScene(std::mt19937& rng, bool inside) {
  std::uniform_real_distribution<float> u(0, 1);
  auto dim = [&] { return uint32_t(2 + rng() % 60); };
  Scene s;
  s.volume = Volume::allocate({dim(), dim(), dim()}, VoxelType::U8, "footprint test");
  s.volume.spacing = {0.2f + 2 * u(rng), 0.2f + 2 * u(rng), 0.2f + 2 * u(rng)};
  s.volume.origin = {10 * u(rng) - 5, 10 * u(rng) - 5, 10 * u(rng) - 5};
  const WorldBox b = worldBox(s.volume);
  std::array<float, 3> centre, eye, target;
  float radius = 0;
  for (int a = 0; a < 3; ++a) {
    centre[a] = 0.5f * (b.lo[a] + b.hi[a]);
    radius = std::max(radius, b.hi[a] - b.lo[a]);
  }
  for (int a = 0; a < 3; ++a) {
    const float spread = inside ? 0.3f * (b.hi[a] - b.lo[a]) : 2.5f * radius;
    eye[a] = centre[a] + spread * (2 * u(rng) - 1);
    target[a] = centre[a] + 0.4f * radius * (2 * u(rng) - 1);
  }
  if (!inside) eye[rng() % 3] += (u(rng) < 0.5f ? -1 : 1) * 2.0f * radius;
  s.camera = Camera::lookAt(eye, target, {0, 0, 1}, 10 + 80 * u(rng));
  if (u(rng) < 0.3f) {
    s.camera.projection = Projection::Orthographic;
    s.camera.orthoHeight = radius * (0.3f + 2 * u(rng));
  }
  s.options.width = 8 + int(rng() % 60);
  s.options.height = 8 + int(rng() % 60);
  return s;
}

// Where rays through points of the image (in pixels, generateRay's coordinates) meet the box, at
// an eighth of a pixel: the bounds of the points whose rays do (x0 > x1 if none).
struct Bounds {
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
};
Bounds fineHits(const core::FrameParams& f) {
  Bounds b;
  constexpr int kPerPixel = 8;
  for (int j = 0; j < kPerPixel * f.camera.height; ++j) {
    for (int i = 0; i < kPerPixel * f.camera.width; ++i) {
      const float px = (i + 0.5f) / kPerPixel, py = (j + 0.5f) / kPerPixel;
      const core::Ray r =
          core::toIndexSpace(core::generateRay(f.camera, px, py), f.volumeOrigin, f.invSpacing);
      if (core::isEmpty(core::intersect(r, f.march.box, 0.0f, 3.0e38f))) continue;
      b = {std::min(b.x0, double(px)), std::min(b.y0, double(py)), std::max(b.x1, double(px)),
           std::max(b.y1, double(py))};
    }
  }
  return b;
}

// Whether the footprint is the whole image, after checking that no pixel outside it has a
// reference ray that meets the box.
bool expectSafe(const core::FrameParams& f, const core::PixelRect& fp, int i) {
  int outside = 0;
  for (int y = 0; y < f.camera.height; ++y) {
    for (int x = 0; x < f.camera.width; ++x) {
      const bool meets = !core::isEmpty(core::setupPixelRay(f, x, y).box);
      if (meets && !cpu::overlaps(core::PixelRect{x, y, x + 1, y + 1}, fp)) ++outside;
    }
  }
  EXPECT_EQ(outside, 0) << "case " << i << ": " << outside << " pixels meet the box outside ["
                        << fp.x0 << ", " << fp.x1 << ") x [" << fp.y0 << ", " << fp.y1 << ")";
  return fp.x0 == 0 && fp.y0 == 0 && fp.x1 == f.camera.width && fp.y1 == f.camera.height;
}

TEST(CpuBoxFootprint, NoPixelOutsideItMeetsTheBox) {
  std::mt19937 rng(testing::testSeed());
  const TransferFunction tf({{0, 1, 1, 1, 0}, {1, 1, 1, 1, 1}}, std::pair{0.f, 255.f});
  int culled = 0, cases = 0;
  for (int i = 0; i < 300; ++i) {
    const Scene s = randomScene(rng, i % 5 == 0);
    const core::FrameParams f = makeFrameParams(s.volume, s.camera, tf, s.options);
    ++cases;
    if (!expectSafe(f, cpu::boxFootprint(f), i)) ++culled;
  }
  // Most outside cameras see the box smaller than the image: the footprint must cull there.
  EXPECT_GT(culled, cases / 4) << "the footprint was the whole image in " << cases - culled
                               << " of " << cases << " cases";
}

// Orbit cameras frame the box's bounding sphere inside the image, so the whole projected box is
// in view and the footprint's edges are those of the points whose rays meet the box: within the
// margin (1 pixel) and a pixel of rounding. The sampling of fineHits can miss the tip of a corner
// that projects to a wedge thinner than its eighth of a pixel, by a few pixels now and then:
// nine cases in ten must be that tight, and every one within 10 pixels (a wrong projection, such
// as a lost aspect ratio, is off by tens of pixels in most cases).
TEST(CpuBoxFootprint, HugsTheBoxWhenAllOfItIsInView) {
  std::mt19937 rng(testing::testSeed());
  std::uniform_real_distribution<float> u(0, 1);
  const TransferFunction tf({{0, 1, 1, 1, 0}, {1, 1, 1, 1, 1}}, std::pair{0.f, 255.f});
  int checked = 0, tight = 0;
  for (int i = 0; i < 100; ++i) {
    Scene s = randomScene(rng, false);
    const Projection p = u(rng) < 0.3f ? Projection::Orthographic : Projection::Perspective;
    s.camera = Camera::orbit(s.volume, 360 * u(rng), 170 * u(rng) - 85, 1.05f + 2 * u(rng), p,
                             20 + 60 * u(rng));
    s.options.height = 8 + int(rng() % 50);
    s.options.width = s.options.height + int(rng() % 20);  // aspect >= 1: the sphere fits across
    const core::FrameParams f = makeFrameParams(s.volume, s.camera, tf, s.options);
    const core::PixelRect fp = cpu::boxFootprint(f);
    expectSafe(f, fp, i);  // the whole image only where the box nearly fills it (checked next)
    const Bounds fine = fineHits(f);
    if (fine.x0 > fine.x1) continue;  // a thin box seen edge-on can fall between the samples
    const double loosest = std::max({fine.x0 - 0.5 - fp.x0, fp.x1 - (fine.x1 + 0.5),
                                     fine.y0 - 0.5 - fp.y0, fp.y1 - (fine.y1 + 0.5)});
    ++checked;
    if (loosest <= 3.5) ++tight;
    EXPECT_LE(loosest, 10.0) << "case " << i << ": footprint [" << fp.x0 << ", " << fp.x1 << ") x ["
                             << fp.y0 << ", " << fp.y1 << ")";
  }
  EXPECT_GE(tight, checked * 9 / 10) << tight << " of " << checked << " footprints within 3.5 px";
  EXPECT_GT(checked, 50);
}

TEST(CpuBoxFootprint, IsTheWholeImageWhenTheEyeIsInsideThePerspectiveBox) {
  Volume v = Volume::allocate({16, 16, 16}, VoxelType::U8, "footprint test");
  const TransferFunction tf({{0, 1, 1, 1, 0}, {1, 1, 1, 1, 1}}, std::pair{0.f, 255.f});
  RenderOptions o;
  o.width = 40;
  o.height = 30;
  const core::FrameParams f =
      makeFrameParams(v, Camera::lookAt({7, 7, 7}, {7, 9, 7}, {0, 0, 1}, 60), tf, o);
  const core::PixelRect fp = cpu::boxFootprint(f);
  EXPECT_EQ(fp.x0, 0);
  EXPECT_EQ(fp.y0, 0);
  EXPECT_EQ(fp.x1, 40);
  EXPECT_EQ(fp.y1, 30);
}

}  // namespace
}  // namespace volcast
