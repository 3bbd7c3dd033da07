// Work-list invariants on random rays, cameras, TFs and modes: the flat layout is consistent,
// lists are sorted, disjoint, capped, on the base lattice and inside the volume-box intervals of
// the rays that built them; conservative lists hold every sample a no-skip render could composite
// (DVR: opacity > 0; MIP: visible; iso: both samples of every crossing pair); corner lists hold
// every visible sample of the corner rays they are built from.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "accel_test_scenes.h"
#include "model/frame_setup.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using accel::Worklist;
using accel::WorklistBuilder;
using accel::WorklistBuildOptions;
using accel::WorklistBuildStats;

template <class F>
void withSampler(const Volume& v, F&& f) {
  const Dims d = v.dims();
  const core::Int3 n{int(d.x), int(d.y), int(d.z)};
  const float s = sampleScale(v.type());
  switch (v.type()) {
    case VoxelType::U8:
      return f(core::DenseGrid<uint8_t>{v.as<uint8_t>(), n, s});
    case VoxelType::U16:
      return f(core::DenseGrid<uint16_t>{v.as<uint16_t>(), n, s});
    case VoxelType::I16:
      return f(core::DenseGrid<int16_t>{v.as<int16_t>(), n, s});
    case VoxelType::F32:
      return f(core::DenseGrid<float>{v.as<float>(), n, s});
  }
}

struct Built {
  core::FrameParams frame;
  std::vector<core::Vec4> table;
  Worklist lists;
  WorklistBuildStats stats;
};

Built buildLists(const Volume& v, const accel::MinMaxOctree& tree, const Camera& cam,
                 const TransferFunction& tf, const RenderOptions& o, EssMode mode, int cap,
                 int threads = 2, int tileBegin = 0, int tileEnd = -1) {
  Built b;
  b.frame = makeFrameParams(v, cam, tf, o);
  b.table = bakeTransferTable(tf, o);
  const auto ranges = accel::OpacityRangeTable::build(b.table.data(), int(b.table.size()),
                                                      b.frame.march, tree.finiteMagnitude());
  WorklistBuilder builder(tree);
  WorklistBuildOptions wo;
  wo.mode = mode;
  wo.maxSegmentsPerRegion = cap;
  wo.threads = threads;
  b.stats = builder.build(b.frame, ranges, tileBegin,
                          tileEnd < 0 ? b.frame.tiles.tileCount() : tileEnd, wo, b.lists);
  return b;
}

// Counts of what a check looked at, so a test can show it was not vacuous.
struct Checked {
  long segments = 0;
  long visibleSamples = 0;
  long crossings = 0;
};

// Where a region's list may lie: the traversing rays' intervals of the volume box, recomputed
// here from their definitions (corners: the four corner rays; conservative: the centre ray
// against the box dilated by the beam radius = spread over the corner pixels times the farthest
// box corner's distance, or the corner-to-centre offset for orthographic views), with 0.05 voxel
// of rounding allowance.
core::Interval listHull(const core::FrameParams& f, core::PixelRect p, EssMode mode) {
  const core::CameraFrame& c = f.camera;
  auto interval = [&](const core::Ray& w, float rho) {
    const core::Ray r = core::toIndexSpace(w, f.volumeOrigin, f.invSpacing);
    const core::Vec3 g = f.invSpacing * rho + core::splat3(0.05f);
    return core::intersect(r, core::Aabb{f.march.box.lo - g, f.march.box.hi + g}, 0.0f, 3e38f);
  };
  core::Interval h{3e38f, -3e38f};
  auto grow = [&](core::Interval i) {
    if (core::isEmpty(i)) return;
    h.t0 = std::min(h.t0, i.t0);
    h.t1 = std::max(h.t1, i.t1);
  };
  if (mode == EssMode::Corners) {
    for (int y : {p.y0, p.y1}) {
      for (int x : {p.x0, p.x1})
        grow(interval(core::generateRay(c, float(x), float(y)), 0.0f));
    }
    return h;
  }
  const core::Ray centre =
      core::generateRay(c, 0.5f * float(p.x0 + p.x1), 0.5f * float(p.y0 + p.y1));
  float rho = 0;
  for (int y : {p.y0, p.y1 - 1}) {
    for (int x : {p.x0, p.x1 - 1}) {
      const core::Ray q = core::pixelRay(c, x, y);
      if (c.orthographic) {
        rho = std::max(rho, core::length(q.origin - centre.origin));
      } else {
        float far = 0;
        for (int k = 0; k < 8; ++k) {
          const core::Vec3 idx =
              core::make3(k & 1 ? f.march.box.hi.x : 0.0f, k & 2 ? f.march.box.hi.y : 0.0f,
                          k & 4 ? f.march.box.hi.z : 0.0f);
          far = std::max(far, core::length(f.volumeOrigin + idx / f.invSpacing - c.eye));
        }
        rho = std::max(rho, core::length(q.dir - centre.dir) * far * 1.001f);
      }
    }
  }
  grow(interval(centre, rho));
  return h;
}

void checkLayoutAndShape(const Built& b, EssMode mode, int cap, Checked& seen) {
  const core::FrameParams& f = b.frame;
  const Worklist& wl = b.lists;
  const float dt = f.march.dt;
  const float pad = f.march.mode == core::Mode::Iso ? dt : 0.0f;
  ASSERT_EQ(wl.regionBegin.front(), 0u);
  ASSERT_EQ(wl.regionBegin.back(), wl.segments.size());
  for (int r = 0; r < wl.regionCount(); ++r) {
    const uint32_t s0 = wl.regionBegin[size_t(r)], s1 = wl.regionBegin[size_t(r) + 1];
    ASSERT_LE(s0, s1);
    ASSERT_LE(int(s1 - s0), cap) << "region " << r;
    const core::PixelRect p = f.tiles.regionPixels(wl.firstRegion + r);
    const core::Interval hull = p.empty() ? core::Interval{1, 0} : listHull(f, p, mode);
    if (core::isEmpty(hull)) {
      ASSERT_EQ(s0, s1) << "region " << r << ": its rays miss the volume but it has a list";
    }
    for (uint32_t i = s0; i < s1; ++i) {
      const core::RaySegment s = wl.segments[i];
      ++seen.segments;
      ASSERT_LE(s.t0, s.t1);
      if (i + 1 < s1) {
        ASSERT_LT(s.t1, wl.segments[i + 1].t0) << "sorted and disjoint";
      }
      for (float t : {s.t0, s.t1}) {
        const double m = double(t) / dt;
        ASSERT_NEAR(m, std::round(m), 1e-5 * std::fabs(m) + 1e-4) << "off the base lattice";
      }
      const float tol = dt * 1.01f + pad + 1e-4f * std::fabs(hull.t1);
      ASSERT_GE(s.t0, hull.t0 - tol) << "region " << r << ": starts before its rays enter the box";
      ASSERT_LE(s.t1, hull.t1 + tol) << "region " << r << ": ends after its rays leave the box";
    }
  }
}

// Every sample a no-skip render of the region's pixels could need lies in the region's list.
void checkConservative(const Volume& v, const Built& b, Checked& seen) {
  const core::FrameParams& f = b.frame;
  const core::MarchParams& m = f.march;
  const core::TableClassifier classify{b.table.data(), int(b.table.size())};
  withSampler(v, [&](const auto& grid) {
    for (int y = 0; y < f.tiles.imageHeight; ++y) {
      for (int x = 0; x < f.tiles.imageWidth; ++x) {
        const core::PixelRay pr = core::setupPixelRay(f, x, y);
        if (core::isEmpty(pr.box)) continue;
        const int r = f.tiles.regionOf(x, y) - b.lists.firstRegion;
        const uint32_t s0 = b.lists.regionBegin[size_t(r)], s1 = b.lists.regionBegin[size_t(r) + 1];
        // Lattice indices each segment yields for this pixel, as the renderer computes them.
        std::vector<std::pair<int, int>> ks;
        for (uint32_t i = s0; i < s1; ++i) {
          const float t0 = std::max(b.lists.segments[i].t0, pr.box.t0);
          const float t1 = std::min(b.lists.segments[i].t1, pr.box.t1);
          if (t0 <= t1) {
            ks.push_back({core::firstLatticeIndex(t0, pr.tBase, m.dt),
                          core::lastLatticeIndex(t1, pr.tBase, m.dt)});
          }
        }
        auto covered = [&](int k) {
          for (auto [a, e] : ks) {
            if (a <= k && k <= e) return true;
          }
          return false;
        };
        const int kb = core::firstLatticeIndex(pr.box.t0, pr.tBase, m.dt);
        const int ke = core::lastLatticeIndex(pr.box.t1, pr.tBase, m.dt);
        float prev = 0;
        for (int k = kb; k <= ke; ++k) {
          const float t = pr.tBase + float(k) * m.dt;
          const float val = grid.sample(core::pointAt(pr.index, t));
          const core::Vec4 c = classify(core::normalizeScalar(val, m.windowLo, m.windowInvWidth));
          if (m.mode == core::Mode::Dvr && c.w > 0) {
            ++seen.visibleSamples;
            ASSERT_TRUE(covered(k)) << "pixel " << x << "," << y << " sample " << k << " t " << t;
          } else if (m.mode == core::Mode::Mip && (c.x != 0 || c.y != 0 || c.z != 0 || c.w != 0)) {
            ++seen.visibleSamples;
            ASSERT_TRUE(covered(k)) << "pixel " << x << "," << y << " sample " << k << " t " << t;
          } else if (m.mode == core::Mode::Iso && k > kb &&
                     (prev < m.isoValue) != (val < m.isoValue)) {
            ++seen.crossings;
            ASSERT_TRUE(covered(k - 1) && covered(k))
                << "pixel " << x << "," << y << " crossing at sample " << k << " t " << t;
          }
          prev = val;
        }
      }
    }
  });
}

// Corners mode: every visible sample (on the base lattice) of every corner ray lies in the list
// of each region that has that corner, within the region's hull.
void checkCornersHoldTheirRays(const Volume& v, const Built& b, Checked& seen) {
  const core::FrameParams& f = b.frame;
  const core::MarchParams& m = f.march;
  const core::TableClassifier classify{b.table.data(), int(b.table.size())};
  withSampler(v, [&](const auto& grid) {
    for (int r = 0; r < b.lists.regionCount(); ++r) {
      const core::PixelRect p = f.tiles.regionPixels(b.lists.firstRegion + r);
      if (p.empty()) continue;
      float hull0 = 3e38f, hull1 = -3e38f;
      for (int y = p.y0; y < p.y1; ++y) {
        for (int x = p.x0; x < p.x1; ++x) {
          const core::PixelRay pr = core::setupPixelRay(f, x, y);
          if (core::isEmpty(pr.box)) continue;
          hull0 = std::min(hull0, pr.box.t0);
          hull1 = std::max(hull1, pr.box.t1);
        }
      }
      const uint32_t s0 = b.lists.regionBegin[size_t(r)], s1 = b.lists.regionBegin[size_t(r) + 1];
      for (int cy : {p.y0, p.y1}) {
        for (int cx : {p.x0, p.x1}) {
          const core::Ray w = core::generateRay(f.camera, float(cx), float(cy));
          const core::Ray ir = core::toIndexSpace(w, f.volumeOrigin, f.invSpacing);
          const core::Interval box = core::intersect(ir, m.box, 0.0f, 3e38f);
          if (core::isEmpty(box)) continue;
          for (int k = core::firstLatticeIndex(box.t0, 0, m.dt);
               k <= core::lastLatticeIndex(box.t1, 0, m.dt); ++k) {
            const float t = float(k) * m.dt;
            if (t < hull0 || t > hull1) continue;
            const float val = grid.sample(core::pointAt(ir, t));
            const core::Vec4 c = classify(core::normalizeScalar(val, m.windowLo, m.windowInvWidth));
            if (m.mode != core::Mode::Dvr || !(c.w > 0)) continue;
            ++seen.visibleSamples;
            bool in = false;
            for (uint32_t i = s0; i < s1 && !in; ++i) {
              in = b.lists.segments[i].t0 <= t && t <= b.lists.segments[i].t1;
            }
            ASSERT_TRUE(in) << "region " << r << " corner " << cx << "," << cy << " t " << t;
          }
        }
      }
    }
  });
}

struct RandomScene {
  RenderOptions o;
  Camera cam;
  TransferFunction tf;
};

RandomScene randomScene(std::mt19937& rng, const Volume& v, bool inside) {
  RandomScene s;
  s.o.mode = testing::randomMode(rng);
  s.o.width = 20 + int(rng() % 29);
  s.o.height = 20 + int(rng() % 29);
  const float steps[] = {0.3f, 0.5f, 1.0f, 2.5f};
  s.o.stepVoxels = steps[rng() % 4];
  s.o.jitter = rng() % 2 == 0;
  s.o.jitterSeed = rng();
  s.o.regionSize = 1 + int(rng() % 6);
  const int tiles[][2] = {{32, 4}, {8, 8}, {13, 7}, {5, 11}};
  const int* t = tiles[rng() % 4];
  s.o.tileWidth = t[0];
  s.o.tileHeight = t[1];
  s.o.tableSize = rng() % 2 ? 1024 : 64;
  s.tf = testing::randomTf(rng, rng() % 2 == 0, v);
  const ValueRange vr = v.valueRange();
  s.o.isoValue = float(vr.min + (vr.max - vr.min) * (0.1 + 0.6 * double(rng() % 100) / 100.0));
  s.cam = inside ? testing::insideCamera(rng, v) : testing::randomOrbitCamera(rng, v);
  return s;
}

std::string describe(const RandomScene& s, EssMode mode, int cap) {
  return std::string(toString(s.o.mode)) + " ess " + std::string(toString(mode)) + " " +
         std::to_string(s.o.width) + "x" + std::to_string(s.o.height) + " k " +
         std::to_string(s.o.regionSize) + " tile " + std::to_string(s.o.tileWidth) + "x" +
         std::to_string(s.o.tileHeight) + " step " + std::to_string(s.o.stepVoxels) +
         (s.o.jitter ? " jitter" : "") + " cap " + std::to_string(cap);
}

void runRandomScenes(const Volume& v, uint32_t seed, int scenes, Checked& seen) {
  std::mt19937 rng(seed);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(v);
  for (int i = 0; i < scenes; ++i) {
    const RandomScene s = randomScene(rng, v, i % 4 == 3);
    for (EssMode mode : {EssMode::Conservative, EssMode::Corners}) {
      const int caps[] = {core::kMaxSegmentsPerRegion, 1, 3};
      const int cap = caps[rng() % 3];
      SCOPED_TRACE("scene " + std::to_string(i) + ": " + describe(s, mode, cap));
      const Built b = buildLists(v, tree, s.cam, s.tf, s.o, mode, cap);
      checkLayoutAndShape(b, mode, cap, seen);
      if (mode == EssMode::Conservative) {
        checkConservative(v, b, seen);
      } else if (!s.o.jitter && cap == core::kMaxSegmentsPerRegion) {
        checkCornersHoldTheirRays(v, b, seen);
      }
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(Worklist, InvariantsOnSparseBlobsWithRandomCamerasTfsAndModes) {
  const Volume v = testing::sparseBlobs(40, 5, 3);
  Checked seen;
  runRandomScenes(v, 1234, 24, seen);
  EXPECT_GT(seen.segments, 500);
  EXPECT_GT(seen.visibleSamples, 5000);
  EXPECT_GT(seen.crossings, 50);
}

TEST(Worklist, InvariantsOnAnAnisotropicShiftedPhantom) {
  Volume v = testing::sheppLogan(28, VoxelType::U16);
  v.spacing = {0.7f, 1.3f, 2.1f};
  v.origin = {-11.0f, 4.0f, 30.0f};
  Checked seen;
  runRandomScenes(v, 77, 16, seen);
  EXPECT_GT(seen.visibleSamples, 5000);
}

TEST(Worklist, GrazingRaysAlongTheFacesAreCovered) {
  // Make the faces matter: solid voxels on the x = 0, x = n-1, z = 0 and z = n-1 planes.
  Volume w = testing::sparseBlobs(24, 6, 17);
  uint8_t* d = w.mutableAs<uint8_t>();
  for (int z = 0; z < 24; ++z) {
    for (int y = 0; y < 24; y += 3) {
      for (int x = 0; x < 24; ++x) {
        if (x == 0 || x == 23 || z == 0 || z == 23) d[(size_t(z) * 24 + y) * 24 + x] = 220;
      }
    }
  }
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(w);
  const TransferFunction tf({{0, 1, 1, 1, 0}, {0.5f, 1, 1, 1, 0}, {1, 1, 1, 1, 0.6f}},
                            std::pair{0.f, 255.f});
  Checked seen;
  for (RenderMode mode : {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso}) {
    for (int k : {1, 4}) {
      RenderOptions o;
      o.mode = mode;
      o.isoValue = 150;
      o.regionSize = k;
      o.width = 24;
      o.height = 24;
      o.stepVoxels = 0.5f;
      SCOPED_TRACE(std::string(toString(mode)) + " k " + std::to_string(k));
      for (const Camera& cam :
           {testing::grazingOrthoCamera(w), testing::grazingPerspectiveCamera(w)}) {
        const Built b = buildLists(w, tree, cam, tf, o, EssMode::Conservative, 32);
        checkLayoutAndShape(b, EssMode::Conservative, 32, seen);
        checkConservative(w, b, seen);
      }
    }
  }
  EXPECT_GT(seen.visibleSamples, 1000);
  EXPECT_GT(seen.crossings, 50);
}

TEST(Worklist, IsoCrossingsJustBeforeANeededLeafAreCoveredWithJitter) {
  // A step from 0 to 255 between x = 8 and x = 9: leaf [0, 8] holds only zeros (empty for any
  // iso value), leaf [8, 16] holds the step. Rays along +x cross the iso value at x ~ 8.5, just
  // after entering the needed leaf; with jittered lattices the sample before the crossing often
  // lies in the empty leaf, before the leaf's snapped interval: only the dt padding of iso lists
  // keeps it.
  Volume v = Volume::allocate({24, 6, 6}, VoxelType::U8);
  uint8_t* d = v.mutableAs<uint8_t>();
  for (size_t i = 0; i < v.voxelCount(); ++i)
    d[i] = (i % 24) >= 9 ? 255 : 0;
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(v);
  Camera cam;
  cam.projection = Projection::Orthographic;
  cam.eye = {-5.0f, 2.5f, 2.5f};
  cam.target = {0.0f, 2.5f, 2.5f};
  cam.orthoHeight = 4.0f;
  RenderOptions o;
  o.mode = RenderMode::Iso;
  o.isoValue = 128;
  o.stepVoxels = 2.5f;
  o.jitter = true;
  o.width = o.height = 16;
  o.regionSize = 1;  // no beam widening: only the padding can cover the pair
  const TransferFunction tf = TransferFunction::preset("grayscale");
  Checked seen;
  for (unsigned seed = 0; seed < 4; ++seed) {
    o.jitterSeed = seed;
    const Built b = buildLists(v, tree, cam, tf, o, EssMode::Conservative, 32);
    checkConservative(v, b, seen);
    const Built corners = buildLists(v, tree, cam, tf, o, EssMode::Corners, 32);
    checkConservative(v, corners, seen);  // k = 1 and parallel rays: corners are exact too
  }
  EXPECT_GT(seen.crossings, 500);
}

TEST(Worklist, ARangeOfTilesEqualsTheSameSliceOfTheWholeFrame) {
  const Volume v = testing::sparseBlobs(32, 4, 5);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(v);
  std::mt19937 rng(8);
  for (EssMode mode : {EssMode::Corners, EssMode::Conservative}) {
    RenderOptions o;
    o.width = 70;
    o.height = 45;
    o.jitter = true;
    const Camera cam = Camera::orbit(v, 40, 25, 0.9f);
    const TransferFunction tf = TransferFunction::preset("ct-bone");
    const Built whole = buildLists(v, tree, cam, tf, o, mode, 32, 2);
    const Built serial = buildLists(v, tree, cam, tf, o, mode, 32, 1);
    EXPECT_EQ(whole.lists.regionBegin, serial.lists.regionBegin) << "thread count changed lists";
    const int tiles = whole.frame.tiles.tileCount(), rpt = whole.frame.tiles.regionsPerTile();
    for (int trial = 0; trial < 6; ++trial) {
      int a = int(rng() % uint32_t(tiles)), e = int(rng() % uint32_t(tiles + 1));
      if (a > e) std::swap(a, e);
      const Built part = buildLists(v, tree, cam, tf, o, mode, 32, 2, a, e);
      ASSERT_EQ(part.lists.firstRegion, a * rpt);
      ASSERT_EQ(part.lists.regionCount(), (e - a) * rpt);
      for (int r = 0; r < part.lists.regionCount(); ++r) {
        const uint32_t p0 = part.lists.regionBegin[size_t(r)],
                       p1 = part.lists.regionBegin[size_t(r) + 1];
        const uint32_t w0 = whole.lists.regionBegin[size_t(a * rpt + r)];
        ASSERT_EQ(p1 - p0, whole.lists.regionBegin[size_t(a * rpt + r) + 1] - w0);
        for (uint32_t i = 0; i < p1 - p0; ++i) {
          ASSERT_EQ(part.lists.segments[p0 + i].t0, whole.lists.segments[w0 + i].t0);
          ASSERT_EQ(part.lists.segments[p0 + i].t1, whole.lists.segments[w0 + i].t1);
          ASSERT_EQ(serial.lists.segments[w0 + i].t0, whole.lists.segments[w0 + i].t0);
        }
      }
    }
  }
}

TEST(Worklist, TraversalVisitsFarFewerNodesThanLeaves) {
  // One small blob in a 128^3 volume: 16^3 = 4096 leaves.
  const Volume v = testing::sparseBlobs(128, 1, 21);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(v);
  RenderOptions o;
  o.width = o.height = 64;
  const TransferFunction tf = TransferFunction::preset("ct-bone");
  for (EssMode mode : {EssMode::Corners, EssMode::Conservative}) {
    const Built b = buildLists(v, tree, Camera::orbit(v, 30, 20), tf, o, mode, 32);
    ASSERT_GT(b.stats.rays, 0u);
    const double perRay = double(b.stats.nodesVisited) / double(b.stats.rays);
    EXPECT_LT(perRay, 60.0) << toString(mode);
    // Most of the image sees only empty space, and the lists say so.
    EXPECT_GT(b.stats.skippedEstimate(), 0.8);
    if (mode == EssMode::Corners) {
      EXPECT_EQ(b.stats.rays, uint64_t(17 * 17)) << "one ray per region corner, shared";
    }
  }
}

TEST(Worklist, CapMergesTheSmallestGapsFirst) {
  std::vector<accel::LatticeSpan> s = {{0, 2}, {10, 12}, {14, 15}, {30, 31}, {33, 40}};
  std::vector<int> scratch;
  accel::capSpans(s, 3, scratch);
  // Gaps: 8, 2, 15, 2 -> the two gaps of 2 close first.
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].m0, 0);
  EXPECT_EQ(s[0].m1, 2);
  EXPECT_EQ(s[1].m0, 10);
  EXPECT_EQ(s[1].m1, 15);
  EXPECT_EQ(s[2].m0, 30);
  EXPECT_EQ(s[2].m1, 40);
  accel::capSpans(s, 1, scratch);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].m0, 0);
  EXPECT_EQ(s[0].m1, 40);
}

TEST(Worklist, RefusesMismatchedInputs) {
  const Volume v = testing::sparseBlobs(16, 2, 1), other = testing::sparseBlobs(17, 2, 1);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(other);
  RenderOptions o;
  o.width = o.height = 16;
  const TransferFunction tf = TransferFunction::preset("ct-bone");
  EXPECT_THROW(buildLists(v, tree, Camera::orbit(v, 0, 0), tf, o, EssMode::Conservative, 32),
               Error);
  const accel::MinMaxOctree good = accel::MinMaxOctree::build(v);
  EXPECT_THROW(buildLists(v, good, Camera::orbit(v, 0, 0), tf, o, EssMode::None, 32), Error);
  EXPECT_THROW(buildLists(v, good, Camera::orbit(v, 0, 0), tf, o, EssMode::Corners, 0), Error);
  EXPECT_THROW(buildLists(v, good, Camera::orbit(v, 0, 0), tf, o, EssMode::Corners, 32, 2, 3, 2),
               Error);
}

}  // namespace
}  // namespace volcast
