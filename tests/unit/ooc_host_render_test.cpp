// The bricked renderer on the host (the GPU's bricked path with the pool in host memory) against
// the in-core CPU renderer: bit-identical images with a pool of an eighth of the bricks (several
// passes), with and without work lists, for every mode and for cameras outside, orthographic and
// inside; a linear ramp with no seam at brick borders; eviction and reload under a moving
// camera; pools of one and two slots; early stop; the apron widening for isosurfaces; the
// clean-up passes when the plan misses bricks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "accel_test_scenes.h"
#include "cpu/brick_host_renderer.h"
#include "cpu/cpu_renderer.h"
#include "model/frame_setup.h"
#include "render_modes.h"
#include "render_scene.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using Scene = testing::RenderScene;
using testing::makeScene;

Image renderInCore(const Scene& s, const core::WorklistView* wl = nullptr) {
  const core::FrameParams f = makeFrameParams(*s.volume, s.camera, s.tf, s.options);
  const std::vector<core::Vec4> table = bakeTransferTable(s.tf, s.options);
  Image img(s.options.width, s.options.height);
  cpu::renderFrame(*s.volume, f, table.data(), int(table.size()), wl, img.data(), 0);
  return img;
}

Image renderBricked(cpu::HostBrickedRenderer& r, const Scene& s, cpu::HostBrickedFrame* out,
                    const core::WorklistView* wl = nullptr) {
  const core::FrameParams f = makeFrameParams(*s.volume, s.camera, s.tf, s.options);
  const std::vector<core::Vec4> table = bakeTransferTable(s.tf, s.options);
  Image img(s.options.width, s.options.height);
  const cpu::HostBrickedFrame fr = r.render(f, table, wl, img.data());
  if (out) *out = fr;
  return img;
}

bool identical(const Image& a, const Image& b) {
  return a.floatCount() == b.floatCount() &&
         std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)) == 0;
}

void expectIdentical(const Scene& s, const Image& inCore, const Image& bricked) {
  if (identical(inCore, bricked)) return;
  const testing::ImageDiff d = testing::compareImages(inCore, bricked);
  testing::writeDiffImage(testing::testOutputPath("ooc_" + s.name + "_diff.png"), inCore, bricked);
  ADD_FAILURE() << s.name << ": bricked differs from in-core: max " << d.maxAbs << ", "
                << d.differing << " pixels";
}

std::vector<Scene> scenesOf(const std::string& name, std::shared_ptr<Volume> v,
                            const TransferFunction& tf, uint32_t seed) {
  std::mt19937 rng(seed);
  const std::vector<std::pair<std::string, Camera>> cams = {
      {"orbit", Camera::orbit(*v, 35, 25)},
      {"ortho", Camera::orbit(*v, -120, 60, 1.3f, Projection::Orthographic)},
      {"axis", Camera::orbit(*v, 0, 0, 1.1f)},
      {"inside", testing::insideCamera(rng, *v)}};
  std::vector<Scene> out;
  for (const testing::ModeCase& m : testing::kFourModes) {
    for (const auto& [cn, cam] : cams) {
      Scene s = makeScene(name + "_" + m.name + "_" + cn, v, cam, tf, 46, 34);
      s.options.mode = m.mode;
      s.options.shading = m.shading;
      s.options.jitter = cn == "orbit";
      s.options.jitterSeed = seed;
      if (m.mode == RenderMode::Iso) {
        const auto [lo, hi] = tf.resolveWindow(*v);
        s.options.isoValue = lo + 0.4f * (hi - lo);
      }
      out.push_back(s);
    }
  }
  return out;
}

uint32_t eighthOf(const cpu::HostBrickedRenderer& r) {
  return std::max(1u, r.layout().brickCount() / 8);
}

void expectScenesIdentical(const std::string& name, std::shared_ptr<Volume> v,
                           const TransferFunction& tf, int brickSize, uint32_t seed) {
  int multiPass = 0;
  cpu::HostBrickedRenderer probe(v, brickSize, 1);
  cpu::HostBrickedRenderer r(v, brickSize, eighthOf(probe));
  for (const Scene& s : scenesOf(name, v, tf, seed)) {
    cpu::HostBrickedFrame fr;
    const Image bricked = renderBricked(r, s, &fr);
    expectIdentical(s, renderInCore(s), bricked);
    multiPass += fr.stats.multiPass ? 1 : 0;
  }
  EXPECT_GT(multiPass, 0) << name << ": no scene needed more than the pool";
}

TEST(OocHostRender, SheppLoganBrickedEqualsInCoreWithAnEighthOfTheBricks) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(48));
  expectScenesIdentical("shepp", v, TransferFunction::preset("phantom"), 8, 1);
}

TEST(OocHostRender, FloatAndSixteenBitVolumesBrickedEqualInCore) {
  auto ml = std::make_shared<Volume>(testing::marschnerLobb(33, VoxelType::F32));
  ml->spacing = {1.0f, 1.3f, 0.8f};  // anisotropic: gradients and steps per axis
  std::mt19937 rng(4);
  expectScenesIdentical("ml", ml, testing::randomTf(rng, false, *ml), 4, 2);
  auto r16 =
      std::make_shared<Volume>(testing::randomVolume({21, 30, 17}, VoxelType::U16, 8, 0, 65535));
  expectScenesIdentical("u16", r16, testing::randomTf(rng, true, *r16), 4, 3);
}

TEST(OocHostRender, SparseVolumeBrickedEqualsInCoreAndSkipsEmptyBricks) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(48, 5, 21));
  const TransferFunction tf(
      {{0, 0, 0, 0, 0}, {0.15f, 0, 0, 0, 0}, {0.5f, 1, 0.6f, 0.2f, 0.3f}, {1, 1, 1, 1, 0.8f}});
  cpu::HostBrickedRenderer r(v, 8, 64);
  Scene s = makeScene("sparse", v, Camera::orbit(*v, 20, 30), tf, 50, 40);
  cpu::HostBrickedFrame fr;
  const Image img = renderBricked(r, s, &fr);
  expectIdentical(s, renderInCore(s), img);
  EXPECT_LT(fr.needs.tfVisible, r.layout().brickCount() / 2) << "the blobs leave bricks empty";
  EXPECT_LE(fr.stats.needed, fr.needs.tfVisible);
}

TEST(OocHostRender, WorkListsAndBricksTogetherGiveTheInCoreImage) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(40));
  const TransferFunction tf = TransferFunction::preset("phantom");
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(*v);
  accel::WorklistBuilder builder(tree);
  cpu::HostBrickedRenderer r(v, 8, 16);
  for (Scene s : scenesOf("wl", v, tf, 5)) {
    const core::FrameParams f = makeFrameParams(*s.volume, s.camera, s.tf, s.options);
    const std::vector<core::Vec4> table = bakeTransferTable(s.tf, s.options);
    const accel::OpacityRangeTable ranges = accel::OpacityRangeTable::build(
        table.data(), int(table.size()), f.march, tree.finiteMagnitude());
    accel::Worklist wl;
    accel::WorklistBuildOptions wo;
    wo.mode = EssMode::Conservative;
    builder.build(f, ranges, 0, f.tiles.tileCount(), wo, wl);
    const core::WorklistView view = wl.view();
    expectIdentical(s, renderInCore(s, &view), renderBricked(r, s, nullptr, &view));
  }
}

// A linear ramp along x, emission only: the image's columns, whose rays cross the bricks' borders
// at different depths, step evenly; bricked equals in-core; both equal the closed form.
TEST(OocHostRender, ALinearRampAcrossBrickBordersRendersWithoutASeam) {
  const int nx = 64;
  auto v = std::make_shared<Volume>(testing::linearField({nx, 24, 20}, 0.0f, 1.0f / 63, 0, 0));
  // MIP of a ramp along x seen along y: pixel = classify(max over the ray) = the ramp at the
  // pixel's x. A grey ramp TF, opaque, makes the closed form direct.
  const TransferFunction tf({{0, 0, 0, 0, 1}, {1, 1, 1, 1, 1}}, std::pair<float, float>{0, 1});
  Scene s;
  s.name = "ramp";
  s.volume = v;
  s.camera.projection = Projection::Orthographic;
  s.camera.eye = {31.5f, -10, 9.5f};
  s.camera.target = {31.5f, 0, 9.5f};
  s.camera.orthoHeight = 20;
  s.tf = tf;
  s.options.width = 192;
  s.options.height = 60;
  s.options.mode = RenderMode::Mip;
  s.options.shading = false;
  s.options.background = {0, 0, 0, 1};
  cpu::HostBrickedRenderer r(v, 8, 6);  // 8 bricks along x, a pool of 6 of the 8*3*3
  cpu::HostBrickedFrame fr;
  const Image bricked = renderBricked(r, s, &fr);
  expectIdentical(s, renderInCore(s), bricked);
  EXPECT_TRUE(fr.stats.multiPass);
  // Row through the middle: pixel x covers world x = 31.5 + (2 (px + .5) / 192 - 1) * 32 (ortho
  // half width = 10 * 192 / 60 = 32).
  const int y = 30;
  double maxStep = 0, minStep = 1e9;
  int inside = 0;
  for (int px = 0; px < s.options.width; ++px) {
    const double wx = 31.5 + (2.0 * (px + 0.5) / 192.0 - 1.0) * 32.0;
    if (wx < 0.5 || wx > nx - 1.5) continue;
    ++inside;
    EXPECT_NEAR(bricked.at(px, y)[0], wx / 63.0, 2e-6) << "pixel " << px;
    if (px > 0 && 31.5 + (2.0 * (px - 0.5) / 192.0 - 1.0) * 32.0 >= 0.5) {
      const double step = bricked.at(px, y)[0] - bricked.at(px - 1, y)[0];
      maxStep = std::max(maxStep, step);
      minStep = std::min(minStep, step);
    }
  }
  EXPECT_GT(inside, 150);
  const double even = (32.0 / 96.0) / 63.0;  // ramp per pixel
  EXPECT_NEAR(maxStep, even, 1e-5);
  EXPECT_NEAR(minStep, even, 1e-5);
}

TEST(OocHostRender, AMovingCameraEvictsAndReloadsBricksAndStaysExact) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(48));
  const TransferFunction tf = TransferFunction::preset("phantom");
  std::vector<Scene> frames = testing::lookAroundFromCentre(v, tf, "orbit", 40, 32, 1.5f);
  for (Scene& s : frames)
    s.options.shading = false;
  // The largest frame's need fits; the whole volume does not.
  uint32_t most = 0;
  {
    cpu::HostBrickedRenderer probe(v, 8, 512);
    for (const Scene& s : frames) {
      cpu::HostBrickedFrame fr;
      renderBricked(probe, s, &fr);
      most = std::max(most, fr.stats.needed);
    }
    ASSERT_LT(most, probe.layout().brickCount() * 3 / 4) << "frames should see part of the volume";
  }
  cpu::HostBrickedRenderer r(v, 8, most + 4);
  uint32_t uploadsAfterFirst = 0, evictions = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    cpu::HostBrickedFrame fr;
    const Image img = renderBricked(r, frames[i], &fr);
    expectIdentical(frames[i], renderInCore(frames[i]), img);
    EXPECT_FALSE(fr.stats.multiPass) << i;
    EXPECT_EQ(fr.stats.cacheHits + fr.stats.uploaded, fr.stats.needed) << i;
    if (i > 0) uploadsAfterFirst += fr.stats.uploaded;
    evictions += fr.stats.evicted;
    if (i == 0) {
      EXPECT_EQ(fr.stats.uploaded, fr.stats.needed);
    }
    if (i == frames.size() - 1) {
      // Back at the first view after a full circle: its bricks were evicted on the way and
      // come back.
      EXPECT_GT(fr.stats.uploaded, 0u);
    }
  }
  EXPECT_GT(uploadsAfterFirst, 0u);
  EXPECT_GT(evictions, 0u);
  // The same frame again: everything resident, one pass, nothing uploaded.
  cpu::HostBrickedFrame again;
  renderBricked(r, frames.back(), &again);
  EXPECT_EQ(again.stats.uploaded, 0u);
  EXPECT_EQ(again.stats.cacheHits, again.stats.needed);
  EXPECT_EQ(again.stats.passes, 1);
}

TEST(OocHostRender, PoolsOfOneAndTwoSlotsRenderCorrectlyInManyPasses) {
  auto v = std::make_shared<Volume>(testing::marschnerLobb(25, VoxelType::U8));
  const TransferFunction tf({{0, 0, 0, 0, 0}, {0.5f, 0.9f, 0.5f, 0.2f, 0.1f}, {1, 1, 1, 1, 0.4f}});
  for (const uint32_t slots : {1u, 2u}) {
    cpu::HostBrickedRenderer r(v, 8, slots);
    for (Scene s : scenesOf("tiny" + std::to_string(slots), v, tf, 7)) {
      // Keep it short: every mode with two slots, a few scenes with one.
      if (slots != 2 &&
          (s.options.mode == RenderMode::Iso || s.name.find("axis") != std::string::npos ||
           s.name.find("ortho") != std::string::npos)) {
        continue;
      }
      cpu::HostBrickedFrame fr;
      const Image img = renderBricked(r, s, &fr);
      expectIdentical(s, renderInCore(s), img);
      if (fr.stats.needed > slots) {
        EXPECT_TRUE(fr.stats.multiPass);
        const uint32_t chunk = slots >= 2 ? slots / 2 : slots;
        EXPECT_EQ(fr.stats.chunks, int((fr.stats.needed + chunk - 1) / chunk)) << s.name;
      }
    }
  }
  EXPECT_THROW(cpu::HostBrickedRenderer(v, 8, 0), Error);
}

TEST(OocHostRender, OverlapOrNotTheImageIsTheSame) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(40));
  const TransferFunction tf = TransferFunction::preset("phantom");
  accel::BrickSchedulerOptions serial;
  serial.overlap = false;
  cpu::HostBrickedRenderer a(v, 8, 20), b(v, 8, 20, serial);
  for (const Scene& s : scenesOf("overlap", v, tf, 9)) {
    cpu::HostBrickedFrame fa, fb;
    EXPECT_TRUE(identical(renderBricked(a, s, &fa), renderBricked(b, s, &fb))) << s.name;
    if (fa.stats.multiPass) {
      EXPECT_GE(fa.stats.chunks, fb.stats.chunks) << s.name;
    }
  }
}

TEST(OocHostRender, OpaqueFrontStopsTheFrameBeforeTheLastChunk) {
  auto v = std::make_shared<Volume>(testing::constantBox({40, 40, 40}, VoxelType::U8, 200));
  const TransferFunction tf({{0, 1, 1, 1, 1}, {1, 1, 1, 1, 1}}, std::pair<float, float>{0, 255});
  cpu::HostBrickedRenderer r(v, 8, 24);
  Scene s = makeScene("opaque", v, Camera::orbit(*v, 30, 20), tf, 40, 40);
  cpu::HostBrickedFrame fr;
  const Image img = renderBricked(r, s, &fr);
  expectIdentical(s, renderInCore(s), img);
  EXPECT_TRUE(fr.stats.multiPass);
  EXPECT_TRUE(fr.stats.stoppedEarly);
  EXPECT_LT(fr.stats.uploaded, fr.stats.needed);
}

TEST(OocHostRender, IsosurfacesWidenTheApron) {
  auto v = std::make_shared<Volume>(testing::marschnerLobb(30, VoxelType::F32));
  cpu::HostBrickedRenderer r(v, 8, 10, {}, 0, 1);
  Scene s =
      makeScene("apron", v, Camera::orbit(*v, 10, 40), TransferFunction::preset("phantom"), 40, 30);
  s.options.mode = RenderMode::Iso;
  s.options.isoValue = 0.5f;
  cpu::HostBrickedFrame fr;
  expectIdentical(s, renderInCore(s), renderBricked(r, s, &fr));
  EXPECT_TRUE(fr.apronGrown);
  EXPECT_EQ(fr.apron, 2);
  s.options.mode = RenderMode::Dvr;  // a narrower need keeps the wider apron
  expectIdentical(s, renderInCore(s), renderBricked(r, s, &fr));
  EXPECT_FALSE(fr.apronGrown);
}

// A plan that names no brick at all (every brick missing): the rays ask for theirs, clean-up
// passes serve them, and the image is still exact.
TEST(OocHostRender, CleanUpPassesServeBricksThePlanMissed) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(32));
  const TransferFunction tf = TransferFunction::preset("phantom");
  Scene s = makeScene("cleanup", v, Camera::orbit(*v, 60, 15), tf, 30, 30);
  const core::FrameParams f = makeFrameParams(*v, s.camera, tf, s.options);
  const std::vector<core::Vec4> table = bakeTransferTable(tf, s.options);
  const core::BrickLayout l = core::makeBrickLayout({32, 32, 32}, 3, 1);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(*v, 8);
  const accel::BrickRanges ranges = accel::BrickRanges::fromOctree(tree, l);
  cpu::HostBrickTarget target(*v, l, 5, ranges.constants);
  accel::BrickScheduler sched(5, l.brickCount());
  accel::BrickNeeds needs;
  needs.baseEntries.assign(l.brickCount(), core::kBrickMissing);
  target.beginFrame(f, table.data(), int(table.size()), nullptr);
  const accel::BrickFrameStats st = sched.renderFrame(target, needs);
  Image img(30, 30);
  target.endFrame(img.data());
  expectIdentical(s, renderInCore(s), img);
  EXPECT_GT(st.cleanupPasses, 1);
  EXPECT_GT(st.uploaded, 5u);
}

}  // namespace
}  // namespace volcast
