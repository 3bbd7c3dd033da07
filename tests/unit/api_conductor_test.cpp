// The frame conductor (src/api/frame_conductor.h) with the CPU's targets: the bricked CPU target
// renders the CPU reference image bit for bit through a pool of an eighth of the bricks, with and
// without work lists, in every mode; a renderer given a second volume renders it as a fresh one
// does (the octree, range table and lists are the new volume's); the conductor's errors and the
// statistics it adds.
#include <gtest/gtest.h>

#include <cstring>

#include "api/cpu_backend.h"
#include "api/cpu_bricked_backend.h"
#include "test_seed.h"
#include "volcast/camera.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"
#include "volcast/renderer.h"
#include "volcast/transfer_function.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

bool identical(const Image& a, const Image& b) {
  return a.floatCount() == b.floatCount() &&
         std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)) == 0;
}

RenderOptions optionsFor(RenderMode mode, EssMode ess) {
  RenderOptions o;
  o.width = 45;
  o.height = 31;
  o.mode = mode;
  o.ess = ess;
  o.cpuPath = CpuPath::Reference;
  o.threads = 2;
  return o;
}

TEST(FrameConductor, TheCpuBrickedTargetRendersTheReferenceImageBitForBit) {
  auto volume = std::make_shared<Volume>(testing::sparseBlobs(40, 6, testing::testSeed()));
  const TransferFunction tf = TransferFunction::preset("cool-warm");
  const Camera camera = Camera::orbit(*volume, 30, 20);
  auto reference = makeCpuRenderer();
  reference->setVolume(volume);
  CpuBrickedConfig c;
  c.brickSize = 8;
  c.slots = 16;  // of 125 bricks: several passes
  auto bricked = makeCpuBrickedRenderer(c);
  bricked->setVolume(volume);
  for (const RenderMode mode : {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso}) {
    for (const EssMode ess : {EssMode::None, EssMode::Conservative}) {
      SCOPED_TRACE(::testing::Message() << "mode " << int(mode) << " ess " << int(ess));
      RenderOptions o = optionsFor(mode, ess);
      if (mode == RenderMode::Iso) o.isoValue = 0.3f * 255.0f;
      RenderStats st;
      const Image a = reference->render(camera, tf, o, nullptr);
      const Image b = bricked->render(camera, tf, o, &st);
      EXPECT_TRUE(identical(a, b));
      EXPECT_EQ(st.backend, "cpu");
      EXPECT_GT(st.samples, 0u);
      const BrickedFrameReport* f = lastBrickedFrame(*bricked);
      ASSERT_NE(f, nullptr);
      EXPECT_GT(f->passes, 1);
    }
  }
  EXPECT_EQ(lastBrickedFrame(*reference), nullptr);
  EXPECT_EQ(residencyOf(*reference), nullptr);
}

TEST(FrameConductor, ASecondVolumeRendersAsInAFreshRenderer) {
  const uint32_t seed = testing::testSeed();
  auto first = std::make_shared<Volume>(testing::sparseBlobs(36, 5, seed));
  auto second = std::make_shared<Volume>(testing::sparseBlobs(44, 7, seed + 1));
  const TransferFunction tf = TransferFunction::preset("cool-warm");
  for (const CpuPath path : {CpuPath::Reference, CpuPath::Fast}) {
    for (const EssMode ess : {EssMode::Corners, EssMode::Conservative}) {
      RenderOptions o = optionsFor(RenderMode::Dvr, ess);
      o.cpuPath = path;
      auto reused = makeCpuRenderer();
      reused->setVolume(first);
      (void)reused->render(Camera::orbit(*first, 10, 10), tf, o, nullptr);
      reused->setVolume(second);
      auto fresh = makeCpuRenderer();
      fresh->setVolume(second);
      const Camera cam = Camera::orbit(*second, 50, -20);
      EXPECT_TRUE(
          identical(reused->render(cam, tf, o, nullptr), fresh->render(cam, tf, o, nullptr)))
          << "path " << int(path) << " ess " << int(ess);
    }
  }
}

TEST(FrameConductor, RefusesAFrameBeforeAVolumeAndFillsTheStatsItOwns) {
  auto cpu = makeCpuRenderer();
  const TransferFunction tf = TransferFunction::preset("cool-warm");
  auto volume = std::make_shared<Volume>(testing::sparseBlobs(24, 3, 7));
  const Camera camera = Camera::orbit(*volume, 0, 0);
  try {
    (void)cpu->render(camera, tf, RenderOptions{}, nullptr);
    ADD_FAILURE() << "rendered without a volume";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("setVolume"), std::string::npos);
  }
  EXPECT_THROW(makeCpuBrickedRenderer(CpuBrickedConfig{})->setVolume(nullptr), Error);
  cpu->setVolume(volume);
  RenderStats st;
  st.streaming.frameMs = 123;  // a caller's old value: the conductor starts the stats afresh
  RenderOptions o = optionsFor(RenderMode::Dvr, EssMode::Conservative);
  (void)cpu->render(camera, tf, o, &st);
  EXPECT_EQ(st.backend, cpu->backendName());
  EXPECT_EQ(st.device, cpu->deviceName());
  EXPECT_GT(st.totalMs, 0.0);
  EXPECT_GE(st.totalMs, st.stage1Ms + st.stage2Ms * 0.99);
  EXPECT_EQ(st.streaming.frameMs, 0.0) << "not a streaming frame";
  EXPECT_EQ(st.rays, uint64_t(o.width) * uint64_t(o.height));
  EXPECT_EQ(st.cpuPath, "reference");
}

}  // namespace
}  // namespace volcast
