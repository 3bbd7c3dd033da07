// The plan of data-parallel rendering: the k-d split tiles the cells, the visibility order is
// the order in which rays meet the bricks, the camera matrices put points on their pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "dist/kd_split.h"
#include "dist/part_box.h"
#include "model/frame_setup.h"
#include "model/screen_projection.h"
#include "test_seed.h"

namespace volcast {
namespace {

int brickOf(const dist::Decomposition& d, const double p[3]) {
  for (size_t i = 0; i < d.bricks.size(); ++i) {
    const dist::Brick& b = d.bricks[i];
    const int64_t n[3] = {d.whole.x, d.whole.y, d.whole.z};
    bool in = true;
    for (size_t a = 0; a < 3; ++a) {
      const bool lastCell = b.hi[a] == n[a] - 1;
      in = in && p[a] >= double(b.lo[a]) &&
           (p[a] < double(b.hi[a]) || (lastCell && p[a] <= double(b.hi[a])));
    }
    if (in) return int(i);
  }
  return -1;
}

TEST(DistPlan, BricksTileTheCellsWithAtLeastOneEach) {
  for (const Dims dims : {Dims{64, 64, 64}, Dims{100, 37, 9}, Dims{5, 300, 2}, Dims{2, 2, 2}}) {
    for (int parts = 1; parts <= 16; ++parts) {
      const int64_t cells = (dims.x - 1) * (dims.y - 1) * (dims.z - 1);
      if (cells < parts) continue;
      const dist::Decomposition d = dist::splitKd(dims, parts);
      ASSERT_EQ(d.bricks.size(), size_t(parts));
      int64_t sum = 0;
      for (const dist::Brick& b : d.bricks) {
        const int64_t c = (b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
        EXPECT_GE(c, 1);
        sum += c;
      }
      EXPECT_EQ(sum, cells) << parts << " parts";
    }
  }
}

TEST(DistPlan, BalancedWhereTheCellsAllow) {
  const dist::Decomposition d = dist::splitKd({257, 257, 257}, 8);
  for (const dist::Brick& b : d.bricks)
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(b.hi[size_t(a)] - b.lo[size_t(a)], 128);
}

TEST(DistPlan, RaysMeetTheBricksInVisibilityOrder) {
  std::mt19937 rng(testing::testSeed());
  std::uniform_real_distribution<double> u(-40.0, 80.0), dir(-1.0, 1.0);
  for (int parts : {2, 3, 5, 8, 13}) {
    const dist::Decomposition d = dist::splitKd({41, 33, 29}, parts);
    for (int trial = 0; trial < 200; ++trial) {
      const bool ortho = trial % 3 == 0;
      const double eye[3] = {u(rng), u(rng), u(rng)};
      const double fwd[3] = {dir(rng), dir(rng), dir(rng)};
      const std::vector<int> order =
          dist::visibilityOrder(d, core::make3(float(eye[0]), float(eye[1]), float(eye[2])),
                                core::make3(float(fwd[0]), float(fwd[1]), float(fwd[2])), ortho);
      std::vector<int> rankOf(static_cast<size_t>(parts));
      for (int i = 0; i < parts; ++i)
        rankOf[size_t(order[size_t(i)])] = i;
      // A ray from the eye (perspective: any direction; orthographic: along fwd).
      const double r[3] = {ortho ? fwd[0] : dir(rng), ortho ? fwd[1] : dir(rng),
                           ortho ? fwd[2] : dir(rng)};
      int last = -1;
      for (double t = 0; t < 400; t += 0.25) {
        const double p[3] = {eye[0] + t * r[0], eye[1] + t * r[1], eye[2] + t * r[2]};
        const int b = brickOf(d, p);
        if (b < 0) continue;
        ASSERT_GE(rankOf[size_t(b)], last) << parts << " parts, trial " << trial;
        last = rankOf[size_t(b)];
      }
    }
  }
}

TEST(DistPlan, PartBoxesHoldTheGhostLayersInsideTheVolume) {
  const Dims whole{50, 40, 30};
  const dist::Decomposition d = dist::splitKd(whole, 6);
  for (const dist::Brick& b : d.bricks) {
    const dist::PartBox p = dist::partBoxOf(b, whole, 3);
    const int64_t n[3] = {whole.x, whole.y, whole.z}, s[3] = {p.dims.x, p.dims.y, p.dims.z};
    for (size_t a = 0; a < 3; ++a) {
      EXPECT_EQ(p.offset[a], std::max<int64_t>(0, b.lo[a] - 3));
      EXPECT_EQ(p.offset[a] + s[a] - 1, std::min<int64_t>(n[a] - 1, b.hi[a] + 3));
    }
  }
}

TEST(DistPlan, CameraMatricesPutPointsOnTheirPixels) {
  std::mt19937 rng(testing::testSeed());
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const Projection proj : {Projection::Perspective, Projection::Orthographic}) {
    Camera cam = Camera::lookAt({3, -20, 5}, {1, 2, -1}, {0, 0, 1}, 40.0f);
    cam.projection = proj;
    cam.orthoHeight = 12.0f;
    const int w = 64, h = 48;
    const core::CameraFrame c = makeCameraFrame(cam, w, h);
    const ScreenProjection p = screenProjection(c, 100.0);
    for (int i = 0; i < 100; ++i) {
      const float px = u(rng) * w, py = u(rng) * h, t = 1.0f + 50.0f * u(rng);
      const core::Ray ray = core::generateRay(c, px, py);
      const core::Vec3 q = core::pointAt(ray, t);
      double x = 0, y = 0;
      ASSERT_TRUE(projectToPixel(p, {q.x, q.y, q.z}, x, y, w, h));
      EXPECT_NEAR(x, px, 1e-3);
      EXPECT_NEAR(y, py, 1e-3);
    }
  }
}

}  // namespace
}  // namespace volcast
