// The one march loop: samples sit on the ray's global lattice, segments never shift or repeat a
// sample, MIP and isosurface agree with closed forms on linear fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/frame.h"
#include "model/frame_setup.h"
#include "test_seed.h"
#include "volcast/camera.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using core::make3;

// Wraps a grid and records every point it is asked for.
struct RecordingSampler {
  core::DenseGrid<float> grid;
  mutable std::vector<core::Vec3> points;
  float sample(core::Vec3 p) const {
    points.push_back(p);
    return grid.sample(p);
  }
};

struct Scene {
  Volume volume;
  core::DenseGrid<float> grid;
  std::vector<core::Vec4> table;
  core::MarchParams march;
};

Scene randomScene(uint32_t seed) {
  Scene s{testing::randomVolume({12, 10, 14}, VoxelType::F32, seed, 0.0, 1.0), {}, {}, {}};
  s.grid = core::DenseGrid<float>{s.volume.as<float>(), {12, 10, 14}, 1.0f};
  for (int i = 0; i < 256; ++i) {
    const float x = float(i) / 255.0f;
    s.table.push_back(core::make4(0.9f * x * 0.2f, 0.4f * x * 0.2f, 0.1f * x * 0.2f, x * 0.2f));
  }
  s.march.dt = 0.37f;
  s.march.termination = 1.0f;
  s.march.box = {make3(0, 0, 0), make3(11, 9, 13)};
  return s;
}

TEST(CoreMarch, SamplesSitOnTheGlobalLatticeInsideTheSegment) {
  Scene s = randomScene(7);
  s.march.shading.enabled = 0;  // only the reconstruction samples get recorded
  RecordingSampler rec{s.grid, {}};
  const core::TableClassifier classify{s.table.data(), int(s.table.size())};
  const core::Ray ray{make3(-3, 2.5f, 4), core::normalize(make3(1, 0.3f, 0.5f))};
  const float tBase = 0.123f, t0 = 3.3f, t1 = 11.9f;
  core::RayState st;
  core::marchSegment(rec, classify, s.march, ray, ray.dir, tBase, t0, t1, st);
  ASSERT_FALSE(rec.points.empty());
  const int k0 = int(std::ceil((t0 - tBase) / s.march.dt));
  for (size_t i = 0; i < rec.points.size(); ++i) {
    const float t = tBase + float(k0 + int(i)) * s.march.dt;
    const core::Vec3 expect = core::pointAt(ray, t);
    EXPECT_NEAR(rec.points[i].x, expect.x, 1e-5f);
    EXPECT_NEAR(rec.points[i].y, expect.y, 1e-5f);
    EXPECT_NEAR(rec.points[i].z, expect.z, 1e-5f);
    EXPECT_GE(t, t0 - 1e-5f);
    EXPECT_LE(t, t1 + 1e-5f);
  }
  EXPECT_EQ(int(rec.points.size()), int(std::floor((t1 - tBase) / s.march.dt)) - k0 + 1);
  EXPECT_EQ(st.samples, rec.points.size());
}

TEST(CoreMarch, SplittingASegmentChangesNothing) {
  std::mt19937 rng(volcast::testing::testSeed());
  std::uniform_real_distribution<float> u(0, 1);
  Scene s = randomScene(rng());
  const core::TableClassifier classify{s.table.data(), int(s.table.size())};
  for (int trial = 0; trial < 50; ++trial) {
    const core::Ray ray{make3(-2, 4.5f, 6), core::normalize(make3(1, 0.2f * u(rng), 0.1f))};
    const core::Interval box = core::intersect(ray, s.march.box, 0, 1e30f);
    ASSERT_FALSE(core::isEmpty(box));
    const float tBase = u(rng) * s.march.dt;
    core::RayState whole;
    core::marchSegment(s.grid, classify, s.march, ray, ray.dir, tBase, box.t0, box.t1, whole);
    // The same interval in 1..5 abutting pieces, cut anywhere (including on lattice points).
    std::vector<float> cuts{box.t0, box.t1};
    const int pieces = 1 + trial % 5;
    for (int c = 1; c < pieces; ++c) {
      float t = box.t0 + u(rng) * (box.t1 - box.t0);
      if (c == 1) t = tBase + std::round((t - tBase) / s.march.dt) * s.march.dt;  // on a sample
      cuts.push_back(std::clamp(t, box.t0, box.t1));
    }
    std::sort(cuts.begin(), cuts.end());
    core::RayState split;
    for (size_t c = 0; c + 1 < cuts.size(); ++c) {
      core::marchSegment(s.grid, classify, s.march, ray, ray.dir, tBase, cuts[c], cuts[c + 1],
                         split);
    }
    ASSERT_EQ(split.samples, whole.samples) << "a sample was repeated or skipped";
    EXPECT_EQ(split.acc.x, whole.acc.x);
    EXPECT_EQ(split.acc.w, whole.acc.w);
  }
}

// A linear field f = c0 + c.p over an index-space box with anisotropic spacing, and a frame.
struct LinearScene {
  std::shared_ptr<Volume> volume;
  core::FrameParams frame;
  std::vector<core::Vec4> table;
  core::Vec3 c;
  float c0;
};

LinearScene linearScene(RenderMode mode, float isoStored) {
  LinearScene s;
  s.c0 = 0.1f;
  s.c = make3(0.03f, 0.02f, 0.05f);
  s.volume =
      std::make_shared<Volume>(testing::linearField({30, 24, 20}, s.c0, s.c.x, s.c.y, s.c.z));
  s.volume->spacing = {1.0f, 1.5f, 0.75f};
  const Camera cam = Camera::orbit(*s.volume, 35, 25, 0.9f);
  // Identity TF: colour = window position, opaque, over the volume's value range.
  const TransferFunction tf({{0, 0, 0, 0, 1}, {1, 1, 1, 1, 1}}, std::pair{0.0f, 2.5f});
  RenderOptions o;
  o.width = 40;
  o.height = 30;
  o.mode = mode;
  o.isoValue = isoStored;
  o.stepVoxels = 0.5f;
  o.terminationAlpha = 1.0f;
  o.background = {0, 0, 0, 0};
  s.frame = makeFrameParams(*s.volume, cam, tf, o);
  s.table = bakeTransferTable(tf, o);
  return s;
}

float fieldAt(const LinearScene& s, core::Vec3 idx) {
  return s.c0 + core::dot(s.c, idx);
}

// Marches every pixel ray that enters the box over its whole box interval, then f(x, y, ray,
// state).
template <class F>
void marchEveryPixel(const LinearScene& s, const core::DenseGrid<float>& g,
                     const core::TableClassifier& classify, F&& f) {
  for (int y = 0; y < s.frame.camera.height; ++y) {
    for (int x = 0; x < s.frame.camera.width; ++x) {
      const core::PixelRay r = core::setupPixelRay(s.frame, x, y);
      if (core::isEmpty(r.box)) continue;
      core::RayState st;
      core::marchSegment(g, classify, s.frame.march, r.index, r.world.dir, r.tBase, r.box.t0,
                         r.box.t1, st);
      f(x, y, r, st);
    }
  }
}

TEST(CoreMarch, MipOfALinearFieldIsItsMaximumAlongTheRay) {
  const LinearScene s = linearScene(RenderMode::Mip, 0);
  core::DenseGrid<float> g{s.volume->as<float>(), s.frame.dims, 1.0f};
  const core::TableClassifier classify{s.table.data(), int(s.table.size())};
  int hit = 0;
  marchEveryPixel(
      s, g, classify, [&](int x, int y, const core::PixelRay& r, const core::RayState& st) {
        if (st.samples == 0) return;
        ++hit;
        // A linear function peaks at an end of the segment; the last lattice sample is at most
        // one step short of it, so the error is at most |grad f . dir| * dt.
        const float f0 = fieldAt(s, core::pointAt(r.index, r.box.t0));
        const float f1 = fieldAt(s, core::pointAt(r.index, r.box.t1));
        const float slope = std::fabs(core::dot(s.c, r.index.dir));
        EXPECT_LE(st.maxValue, std::max(f0, f1) + 1e-5f);
        EXPECT_GE(st.maxValue, std::max(f0, f1) - slope * s.frame.march.dt - 1e-5f);
        // The pixel shows the identity TF at that maximum.
        const core::Vec4 px = core::renderPixelNoSkip(g, classify, s.frame, x, y, nullptr);
        EXPECT_NEAR(px.x, st.maxValue / 2.5f, 1e-5f);
      });
  EXPECT_GT(hit, 300);
}

TEST(CoreMarch, IsosurfaceHitDepthMatchesTheAnalyticPlane) {
  const float iso = 1.2f;
  const LinearScene s = linearScene(RenderMode::Iso, iso);
  core::DenseGrid<float> g{s.volume->as<float>(), s.frame.dims, 1.0f};
  const core::TableClassifier classify{s.table.data(), int(s.table.size())};
  int hits = 0, misses = 0;
  marchEveryPixel(
      s, g, classify, [&](int x, int y, const core::PixelRay& r, const core::RayState& st) {
        // f(o + d t) = iso on the ray: t* = (iso - f(o)) / (c . d), in the same t as the world ray.
        const float tStar = (iso - fieldAt(s, r.index.origin)) / core::dot(s.c, r.index.dir);
        const int kFirst = int(std::ceil((r.box.t0 - r.tBase) / s.frame.march.dt));
        const int kLast = int(std::floor((r.box.t1 - r.tBase) / s.frame.march.dt));
        const float tFirst = r.tBase + kFirst * s.frame.march.dt;
        const float tLast = r.tBase + kLast * s.frame.march.dt;
        if (tStar > tFirst + 1e-3f && tStar < tLast - 1e-3f) {
          ASSERT_TRUE(st.done) << "pixel " << x << "," << y << " missed the plane at t " << tStar;
          // Trilinear interpolation of a linear field is the field, so the linear crossing in the
          // last bracket is the plane itself, to rounding (bisection alone: within dt / 256).
          EXPECT_NEAR(st.hitT, tStar, 1e-5f * std::max(1.0f, std::fabs(tStar)));
          EXPECT_EQ(st.acc.w, 1.0f);
          ++hits;
        } else if (tStar < tFirst - 1e-3f || tStar > tLast + 1e-3f) {
          EXPECT_FALSE(st.done) << "pixel " << x << "," << y << " hit a plane it cannot see";
          EXPECT_EQ(st.hitT, -1.0f);
          ++misses;
        }
      });
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 50);
}

}  // namespace
}  // namespace volcast
