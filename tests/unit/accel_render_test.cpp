// Rendering from the work lists through the public Renderer: --ess conservative gives the image of
// --ess none (max abs <= 1e-6; in practice bit-identical) on real and procedural volumes, for all
// three modes, cameras outside, inside and grazing the volume; --ess corners stays close; a TF
// edit between frames gives the image a fresh renderer gives.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "accel_test_scenes.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

struct Frames {
  Image none, skipped;
  RenderStats noneStats, skippedStats;
};

Frames renderBoth(Renderer& r, const Camera& cam, const TransferFunction& tf, RenderOptions o,
                  EssMode ess) {
  Frames f;
  o.ess = EssMode::None;
  f.none = r.render(cam, tf, o, &f.noneStats);
  o.ess = ess;
  f.skipped = r.render(cam, tf, o, &f.skippedStats);
  return f;
}

std::string sceneName(const std::string& data, const RenderOptions& o, int cam) {
  return data + "_" + std::string(toString(o.mode)) + "_cam" + std::to_string(cam);
}

// Conservative against none for a set of cameras and all modes; returns the samples saved.
double expectConservativeEqualsNone(const std::shared_ptr<Volume>& v, const std::string& name,
                                    const std::vector<Camera>& cams, const TransferFunction& tf,
                                    RenderOptions o) {
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(v);
  uint64_t none = 0, taken = 0;
  for (RenderMode mode : {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso}) {
    o.mode = mode;
    for (size_t c = 0; c < cams.size(); ++c) {
      const Frames f = renderBoth(*r, cams[c], tf, o, EssMode::Conservative);
      const testing::ImageDiff d = testing::compareImages(f.none, f.skipped);
      const std::string scene = sceneName(name, o, int(c));
      if (d.maxAbs > 1e-6) {
        testing::writeDiffImage(testing::testOutputPath(scene + "_diff.png"), f.none, f.skipped);
      }
      EXPECT_LE(d.maxAbs, 1e-6) << scene << ": " << d.differing << " pixels differ";
      EXPECT_LE(f.skippedStats.samples, f.noneStats.samples) << scene;
      none += f.noneStats.samples;
      taken += f.skippedStats.samples;
    }
  }
  return none ? 1.0 - double(taken) / double(none) : 0.0;
}

std::vector<Camera> cameraSet(const Volume& v, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Camera> cams = {Camera::orbit(v, 30, 20), Camera::orbit(v, -120, -35, 0.8f),
                              Camera::orbit(v, 90, 0, 1.2f, Projection::Orthographic),
                              testing::insideCamera(rng, v), testing::grazingPerspectiveCamera(v)};
  cams.push_back(testing::randomOrbitCamera(rng, v));
  return cams;
}

TEST(EssRender, ConservativeEqualsNoneOnNucleon) {
  VOLCAST_REQUIRE_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  RawParams p;
  p.dims = {41, 41, 41};
  LoadOptions lo;
  lo.raw = p;
  lo.progress = false;
  auto v = std::make_shared<Volume>(loadVolume(path, lo));
  RenderOptions o;
  o.width = 61;
  o.height = 47;
  o.isoValue = 120;
  const double saved = expectConservativeEqualsNone(v, "nucleon", cameraSet(*v, 3),
                                                    TransferFunction::preset("ct-soft-bone"), o);
  EXPECT_GT(saved, 0.05);
}

TEST(EssRender, ConservativeEqualsNoneOnSparseBlobsWithJitterAndOddTiles) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(48, 6, 9));
  RenderOptions o;
  o.width = 53;
  o.height = 40;
  o.jitter = true;
  o.jitterSeed = 5;
  o.regionSize = 3;
  o.tileWidth = 13;
  o.tileHeight = 7;
  o.stepVoxels = 0.7f;
  o.isoValue = 100;
  const double saved = expectConservativeEqualsNone(v, "blobs", cameraSet(*v, 4),
                                                    TransferFunction::preset("ct-bone"), o);
  EXPECT_GT(saved, 0.5) << "a sparse volume should skip most samples";
}

TEST(EssRender, ConservativeEqualsNoneOnAnAnisotropicPhantomForSeveralK) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(40, VoxelType::I16));
  v->spacing = {0.8f, 1.0f, 1.7f};
  v->origin = {5.0f, -3.0f, 12.0f};
  for (int k : {1, 8}) {  // k = 4 runs in every other test
    RenderOptions o;
    o.width = 40;
    o.height = 40;
    o.regionSize = k;
    o.isoValue = 1500;
    SCOPED_TRACE("k " + std::to_string(k));
    expectConservativeEqualsNone(v, "phantom_k" + std::to_string(k), cameraSet(*v, 10 + k),
                                 TransferFunction::preset("ct-soft-bone"), o);
  }
}

TEST(EssRender, ConservativeEqualsNoneForGrazingOrthographicRays) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(32, 8, 2));
  RenderOptions o;
  o.width = o.height = 32;  // one pixel ray per voxel column, the outer ones on the faces
  o.isoValue = 90;
  expectConservativeEqualsNone(v, "grazing", {testing::grazingOrthoCamera(*v)},
                               TransferFunction::preset("ct-bone"), o);
}

TEST(EssRender, ConservativeEqualsNoneOnThinAndDegenerateVolumes) {
  // Two slices, and a single slice whose sampled box has no thickness along z.
  for (const Dims d : {Dims{37, 29, 2}, Dims{33, 21, 1}}) {
    auto v = std::make_shared<Volume>(testing::randomVolume(d, VoxelType::U8, 7, 0, 255));
    RenderOptions o;
    o.width = 40;
    o.height = 32;
    o.isoValue = 128;
    SCOPED_TRACE("dims z " + std::to_string(d.z));
    expectConservativeEqualsNone(v, "thin" + std::to_string(d.z), cameraSet(*v, 21),
                                 TransferFunction::preset("ct-bone"), o);
  }
}

TEST(EssRender, CornersStayCloseToNone) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(48, 6, 9));
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(v);
  RenderOptions o;
  o.width = o.height = 64;
  const Frames f = renderBoth(*r, Camera::orbit(*v, 30, 20), TransferFunction::preset("ct-bone"), o,
                              EssMode::Corners);
  const testing::ImageDiff d = testing::compareImages(f.none, f.skipped);
  EXPECT_GT(d.psnr, 30.0);
  EXPECT_LT(f.skippedStats.samples, f.noneStats.samples / 2);
  EXPECT_GT(f.skippedStats.skippedFraction, 0.5);
  EXPECT_GE(f.skippedStats.stage1Ms, 0.0);
}

TEST(EssRender, ATfEditBetweenFramesGivesTheImageOfAFreshRenderer) {
  auto v = std::make_shared<Volume>(testing::sparseBlobs(40, 5, 12));
  std::mt19937 rng(31);
  RenderOptions o;
  o.width = o.height = 40;
  o.ess = EssMode::Conservative;
  const Camera cam = Camera::orbit(*v, 10, 40);
  auto kept = Renderer::create(Backend::Cpu);
  kept->setVolume(v);
  for (int i = 0; i < 6; ++i) {
    const TransferFunction tf = testing::randomTf(rng, i % 2 == 1, *v);
    o.mode = i < 4 ? RenderMode::Dvr : RenderMode::Mip;
    const Image a = kept->render(cam, tf, o);
    auto fresh = Renderer::create(Backend::Cpu);
    fresh->setVolume(v);
    const Image b = fresh->render(cam, tf, o);
    RenderOptions none = o;
    none.ess = EssMode::None;
    const Image c = fresh->render(cam, tf, none);
    EXPECT_EQ(testing::compareImages(a, b).maxAbs, 0.0) << "edit " << i;
    EXPECT_EQ(testing::compareImages(a, c).maxAbs, 0.0) << "edit " << i;
  }
}

TEST(EssRender, ConservativeEqualsNoneOnAvmAndBonsai) {
  for (const char* rel :
       {"VolumeRenderingData/Prism/AVM.nii.gz", "VolumeRenderingData/OpenSciVis/bonsai.nii.gz"}) {
    VOLCAST_REQUIRE_DATASET(path, rel);
    LoadOptions lo;
    lo.progress = false;
    std::shared_ptr<Volume> v;
    try {
      v = std::make_shared<Volume>(loadVolume(path, lo));
    } catch (const Error& e) {
      GTEST_SKIP() << "no reader for " << rel << " in this build yet: " << e.what();
    }
    RenderOptions o;
    o.width = o.height = 64;
    o.stepVoxels = 1.0f;
    o.isoValue = 100;
    std::mt19937 rng(5);
    const std::vector<Camera> cams = {Camera::orbit(*v, 30, 20), testing::insideCamera(rng, *v)};
    const double saved =
        expectConservativeEqualsNone(v, std::filesystem::path(rel).stem().stem().string(), cams,
                                     TransferFunction::preset("ct-bone"), o);
    EXPECT_GT(saved, 0.3) << rel;
  }
}

}  // namespace
}  // namespace volcast
