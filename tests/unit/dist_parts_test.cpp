// Data-parallel rendering without MPI (docs/distributed.md): a volume split into N parts, each
// part rendered on its own (RenderOptions::part) and the layers composited front to back in
// one process, against the single-process image; the samples of the parts add up to the single
// process's exactly. The MPI + IceT runs of the same are tests/mpi (ctest label mpi).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dist/kd_split.h"
#include "dist/layers.h"
#include "dist/part_box.h"
#include "model/frame_setup.h"
#include "render_modes.h"
#include "test_seed.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

// The parts sample at the single process's positions bit for bit (core::samplePoint); what is left
// is the float rounding of the regrouped compositing: measured at most 4e-6 over 153 seeds
// (NOTES.md, 24). Positions within rounding instead (before 2026-12-18) gave isosurfaces of white
// noise 6.5e-5 at the 99th percentile and 0.49 at worst, which this bound catches.
constexpr double kTolerance = 3e-5;

struct Frame {
  Camera camera;
  TransferFunction tf;
  RenderOptions options;
};

struct Rendered {
  Image image;
  uint64_t samples = 0;
};

Rendered renderWhole(std::shared_ptr<const Volume> v, const Frame& f) {
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(v);
  RenderStats st;
  Image img = r->render(f.camera, f.tf, f.options, &st);
  return {std::move(img), st.samples};
}

// What the ranks of an MPI job do, one after the other: each part rendered alone, the layers
// composited in visibility order, the image finished on "rank 0".
Rendered renderInParts(const Volume& whole, const Frame& f, int parts) {
  const dist::Decomposition d = dist::splitKd(whole.dims(), parts);
  const ValueRange range = whole.valueRange();
  std::pair<float, float> window{float(range.min), float(range.max)};
  if (f.tf.window) window = *f.tf.window;
  TransferFunction tf = f.tf;
  tf.window = window;
  const int ghost = partGhostLayers(f.options);
  std::vector<Image> layers;
  Rendered out;
  for (const dist::Brick& b : d.bricks) {
    const dist::PartBox box = dist::partBoxOf(b, whole.dims(), ghost);
    auto part = std::make_shared<Volume>(dist::copyPart(whole, box));
    const dist::LayerFrame lf = dist::layerFrame(
        tf, f.options, dist::volumePartOf(b, box, whole.dims(), whole.origin), window);
    auto r = Renderer::create(Backend::Cpu);
    r->setVolume(part);
    RenderStats st;
    layers.push_back(r->render(f.camera, lf.tf, lf.options, &st));
    out.samples += st.samples;
  }
  const core::CameraFrame c = makeCameraFrame(f.camera, f.options.width, f.options.height);
  const core::Vec3 inv =
      core::make3(1 / whole.spacing[0], 1 / whole.spacing[1], 1 / whole.spacing[2]);
  const core::Vec3 o = core::make3(whole.origin[0], whole.origin[1], whole.origin[2]);
  const std::vector<int> order =
      dist::visibilityOrder(d, (c.eye - o) * inv, c.forward * inv, c.orthographic != 0);
  out.image =
      dist::finishComposite(dist::compositeInOrder(layers, order, f.options.mode), tf, f.options);
  return out;
}

// Outside (orbit), inside (the eye in the volume, looking across it) and orthographic.
std::vector<std::pair<std::string, Camera>> cameras(const Volume& v) {
  const WorldBox b = worldBox(v);
  std::array<float, 3> c, inside;
  for (int a = 0; a < 3; ++a) {
    c[a] = 0.5f * (b.lo[a] + b.hi[a]);
    inside[a] = b.lo[a] + 0.3f * (b.hi[a] - b.lo[a]);
  }
  Camera ortho = Camera::orbit(v, 60, 35, 1.2f, Projection::Orthographic);
  return {{"outside", Camera::orbit(v, 30, 20, 1.1f)},
          {"inside", Camera::lookAt(inside, c, {0, 0, 1}, 70.0f)},
          {"orthographic", ortho}};
}

void expectSameImage(const Rendered& whole, const Rendered& parts, const std::string& what) {
  const testing::ImageDiff d = testing::compareImages(whole.image, parts.image);
  EXPECT_LE(d.maxAbs, kTolerance) << what << ": " << d.differing << " pixels differ";
  if (d.maxAbs > kTolerance) {
    testing::writeDiffImage(testing::testOutputPath("dist_parts_diff.png"), whole.image,
                            parts.image);
  }
}

void checkAllSplits(std::shared_ptr<const Volume> v, TransferFunction tf, CpuPath path, EssMode ess,
                    const std::string& label) {
  for (const auto& [camName, cam] : cameras(*v)) {
    for (const testing::ModeCase& m : testing::kFourModes) {
      Frame f{cam, tf, {}};
      f.options.width = 40;
      f.options.height = 32;
      f.options.mode = m.mode;
      f.options.shading = m.shading;
      f.options.terminationAlpha = 1.0f;  // each part would stop on its own (see the next test)
      f.options.cpuPath = path;
      f.options.ess = ess;
      f.options.background = {0.1f, 0.2f, 0.3f, 1.0f};
      const ValueRange r = v->valueRange();
      f.options.isoValue = float(0.5 * (r.min + r.max));
      const Rendered whole = renderWhole(v, f);
      for (int n : {1, 2, 3, 4, 8}) {
        const std::string what =
            label + ", " + camName + ", " + m.name + ", " + std::to_string(n) + " parts";
        const Rendered parts = renderInParts(*v, f, n);
        expectSameImage(whole, parts, what);
        // Each sample belongs to exactly one part (isosurfaces also look one step behind;
        // skipping depends on each part's own octree, and MIP's parts skip nothing).
        if (m.mode != RenderMode::Iso && ess == EssMode::None) {
          EXPECT_EQ(parts.samples, whole.samples) << what;
        }
      }
    }
  }
}

TEST(DistParts, RandomVolumeGivesTheSingleProcessImageForEverySplitAndMode) {
  const uint32_t seed = testing::testSeed();
  auto v = std::make_shared<Volume>(testing::randomVolume({23, 19, 17}, VoxelType::U8, seed));
  v->spacing = {1.0f, 1.3f, 0.8f};
  v->origin = {-3.5f, 2.0f, 7.25f};
  const TransferFunction tf(
      {{0, 0, 0, 0, 0}, {0.4f, 0.9f, 0.5f, 0.2f, 0.05f}, {1, 1, 1, 0.8f, 0.3f}});
  checkAllSplits(v, tf, CpuPath::Reference, EssMode::None, "reference path");
  checkAllSplits(v, tf, CpuPath::Fast, EssMode::Conservative, "fast path, skipping");
}

TEST(DistParts, RealDatasetGivesTheSingleProcessImage) {
  VOLCAST_REQUIRE_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  LoadOptions lo;
  lo.raw = RawParams{{41, 41, 41}, VoxelType::U8};
  auto v = std::make_shared<Volume>(loadVolume(path, lo));
  checkAllSplits(v, TransferFunction::preset("ct-soft-bone"), CpuPath::Fast, EssMode::Conservative,
                 "nucleon");
}

TEST(DistParts, EarlyTerminationDiffersByAtMostOneMinusTheThreshold) {
  auto v = std::make_shared<Volume>(testing::sheppLogan(32));
  Frame f{Camera::orbit(*v, 30, 20), TransferFunction::preset("phantom"), {}};
  f.options.width = f.options.height = 48;
  f.options.terminationAlpha = 0.95f;
  const Rendered whole = renderWhole(v, f);
  for (int n : {2, 4, 8}) {
    const testing::ImageDiff d = testing::compareImages(whole.image, renderInParts(*v, f, n).image);
    EXPECT_LE(d.maxAbs, 1.0 - f.options.terminationAlpha + 1e-5) << n << " parts";
  }
}

// A file the loader reorients (a RAS or sagittal NIfTI, a RAS NRRD) is read in ranges through
// an OrientedView: the part copied from the stored voxels is the part of the loaded volume. The
// loaded volume here is built forwards (stored voxel i goes to loaded index loadedAxis, flip),
// as the loader's VoxelWriter does; copyPart walks the other way.
TEST(DistParts, AnOrientedViewCopiesTheLoadedVolumesParts) {
  const uint32_t seed = testing::testSeed();
  std::mt19937 rng(seed);
  const int64_t n[3] = {11, 7, 5};
  OrientedView view(testing::randomVolume({n[0], n[1], n[2]}, VoxelType::U16, seed, 0, 65535));
  std::array<int, 3> perm{0, 1, 2};
  do {
    for (int f = 0; f < 8; ++f) {
      view.loadedAxis = perm;
      view.flip = {bool(f & 1), bool(f & 2), bool(f & 4)};
      const Dims ld = view.loadedDims();
      Volume loaded = Volume::allocate(ld, VoxelType::U16);
      auto* out = loaded.mutableAs<uint16_t>();
      for (int64_t k = 0; k < n[2]; ++k)
        for (int64_t j = 0; j < n[1]; ++j)
          for (int64_t i = 0; i < n[0]; ++i) {
            const int64_t at[3] = {i, j, k};
            int64_t l[3];
            for (size_t a = 0; a < 3; ++a)
              l[perm[a]] = view.flip[a] ? n[a] - 1 - at[a] : at[a];
            out[(l[2] * ld.y + l[1]) * ld.x + l[0]] = uint16_t(view.voxels.valueAt(i, j, k));
          }
      const int64_t ln[3] = {ld.x, ld.y, ld.z};
      for (int trial = 0; trial < 10; ++trial) {
        dist::PartBox box;
        int64_t size[3];
        for (size_t a = 0; a < 3; ++a) {
          box.offset[a] = int64_t(rng() % uint32_t(ln[a]));
          size[a] = 1 + int64_t(rng() % uint32_t(ln[a] - box.offset[a]));
        }
        box.dims = {size[0], size[1], size[2]};
        const Volume want = dist::copyPart(loaded, box), got = dist::copyPart(view, box);
        ASSERT_EQ(got.dims(), want.dims());
        ASSERT_EQ(std::memcmp(got.data(), want.data(), want.byteSize()), 0)
            << "seed " << seed << " axes " << perm[0] << perm[1] << perm[2] << " flips " << f
            << " trial " << trial;
      }
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
}

TEST(DistParts, TooSmallAVolumeIsRefused) {
  try {
    dist::splitKd({3, 3, 2}, 5);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("4 cells"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 parts"), std::string::npos) << e.what();
  }
  EXPECT_EQ(dist::splitKd({3, 3, 2}, 4).bricks.size(), 4u);
}

TEST(DistParts, APartWithoutItsGhostLayersOrWindowIsRefused) {
  auto whole = std::make_shared<Volume>(testing::sheppLogan(16));
  const dist::Decomposition d = dist::splitKd(whole->dims(), 2);
  const dist::PartBox thin = dist::partBoxOf(d.bricks[0], whole->dims(), 1);
  auto part = std::make_shared<Volume>(dist::copyPart(*whole, thin));
  RenderOptions o;
  o.width = o.height = 8;
  o.part = dist::volumePartOf(d.bricks[0], thin, whole->dims(), whole->origin);
  TransferFunction tf = TransferFunction::preset("phantom");
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(part);
  const Camera cam = Camera::orbit(*whole, 0, 0);
  EXPECT_THROW(r->render(cam, tf, o), Error);  // no window
  tf.window = std::pair{0.0f, 1.0f};
  try {
    r->render(cam, tf, o);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 ghost layers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace volcast
