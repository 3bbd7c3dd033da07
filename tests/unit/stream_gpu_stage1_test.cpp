// The GPU stage-1 kernel's body (cuda::gpuRegionList: accel/region_builder.h with the GPU's
// fixed span set, prefix-form range table and per-region corner rays) run on the CPU against
// src/accel's WorklistBuilder (growing span lists, threshold table, corner rays shared between
// regions): every region's list must be the same bit for bit, and the coverage sums the same,
// over random sparse volumes, cameras (perspective, orthographic, axis-aligned with rays
// parallel to faces, inside the volume), TFs, modes and both skipping modes. This is the check
// that needs no GPU; the GPU test StreamPipeline.GpuStageOneBuildsTheCpuBuildersLists repeats
// it on the device.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "accel_test_scenes.h"
#include "cuda/gpu_worklist_builder.h"
#include "model/frame_setup.h"
#include "segment_text.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast::cuda {
namespace {

struct DeviceViews {
  accel::OctreeView tree;
  accel::RangeTableView table;
  RangeTableUpload ranges;  // owns the prefix the view points at
};

DeviceViews viewsOf(const accel::MinMaxOctree& t, const std::vector<core::Vec4>& baked,
                    const core::MarchParams& m) {
  DeviceViews v;
  v.tree = t.view();
  v.ranges = makeRangeTable(baked.data(), int(baked.size()), m, t.finiteMagnitude());
  v.table = prefixView(v.ranges, v.ranges.prefix.data());
  return v;
}

using volcast::testing::listText;

struct Case {
  std::string what;
  const Volume* volume;
  Camera camera;
  TransferFunction tf;
  RenderOptions options;
};

// The number of regions whose lists differ (the first few are reported).
int differingRegions(const Case& c, EssMode ess, const accel::MinMaxOctree& tree) {
  RenderOptions o = c.options;
  o.ess = ess;
  const core::FrameParams f = makeFrameParams(*c.volume, c.camera, c.tf, o);
  const std::vector<core::Vec4> baked = bakeTransferTable(c.tf, o);
  const auto ranges = accel::OpacityRangeTable::build(baked.data(), int(baked.size()), f.march,
                                                      tree.finiteMagnitude());
  accel::WorklistBuildOptions wo;
  wo.mode = ess;
  wo.threads = 2;
  accel::Worklist cpu;
  const accel::WorklistBuildStats cs =
      accel::WorklistBuilder(tree).build(f, ranges, 0, f.tiles.tileCount(), wo, cpu);
  const DeviceViews dv = viewsOf(tree, baked, f.march);
  const int cap = core::kMaxSegmentsPerRegion;
  std::vector<core::RaySegment> mine(static_cast<size_t>(cap));
  accel::RegionTally tally;
  int differing = 0;
  for (int r = 0; r < cpu.regionCount(); ++r) {
    const int n = gpuRegionList(f, dv.tree, dv.table, ess == EssMode::Conservative, cap, r,
                                mine.data(), tally);
    const uint32_t b = cpu.regionBegin[size_t(r)], e = cpu.regionBegin[size_t(r) + 1];
    bool same = uint32_t(n) == e - b;
    for (int i = 0; same && i < n; ++i) {
      same = mine[size_t(i)].t0 == cpu.segments[b + size_t(i)].t0 &&
             mine[size_t(i)].t1 == cpu.segments[b + size_t(i)].t1;
    }
    if (!same && differing++ < 3) {
      ADD_FAILURE() << c.what << " ess " << int(ess) << ": region " << r << "\n  GPU code "
                    << listText(mine.data(), uint32_t(n)) << "\n  accel    "
                    << listText(cpu.segments.data() + b, e - b);
    }
  }
  EXPECT_EQ(tally.regions, cs.regions) << c.what;
  EXPECT_NEAR(tally.inside, cs.insideLength, 1e-9 * (1 + cs.insideLength)) << c.what;
  EXPECT_NEAR(tally.listed, cs.listedLength, 1e-9 * (1 + cs.listedLength)) << c.what;
  return differing;
}

TEST(StreamGpuStage1, RegionListsEqualTheCpuBuildersBitForBit) {
  const uint32_t seed = volcast::testing::testSeed();
  std::mt19937 rng(seed);
  const Volume blobs = testing::sparseBlobs(56, 14, seed);
  Volume phantom = testing::sheppLogan(40, VoxelType::U16);
  phantom.spacing = {0.7f, 1.0f, 1.9f};
  const Volume field = testing::marschnerLobb(33, VoxelType::F32);
  const accel::MinMaxOctree blobsTree = accel::MinMaxOctree::build(blobs);
  const accel::MinMaxOctree phantomTree = accel::MinMaxOctree::build(phantom);
  const accel::MinMaxOctree fieldTree = accel::MinMaxOctree::build(field);

  std::vector<std::pair<Case, const accel::MinMaxOctree*>> cases;
  auto add = [&](const std::string& what, const Volume& v, const accel::MinMaxOctree& t,
                 const Camera& cam, const TransferFunction& tf, RenderMode mode, int w, int h,
                 int k = 4) {
    Case c{what, &v, cam, tf, RenderOptions{}};
    c.options.width = w;
    c.options.height = h;
    c.options.mode = mode;
    c.options.regionSize = k;
    c.options.tileHeight = std::max(4, k);
    if (mode == RenderMode::Iso) {
      const auto [lo, hi] = tf.resolveWindow(v);
      c.options.isoValue = lo + (0.2f + 0.5f * float(rng() % 100) / 100.0f) * (hi - lo);
    }
    cases.emplace_back(c, &t);
  };
  const RenderMode modes[] = {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso};
  for (int i = 0; i < 6; ++i) {
    const RenderMode mode = modes[i % 3];
    add("blobs random " + std::to_string(i), blobs, blobsTree,
        testing::randomOrbitCamera(rng, blobs), testing::randomTf(rng, i % 2 == 1, blobs), mode,
        61 + int(rng() % 40), 45 + int(rng() % 30));
  }
  add("blobs inside", blobs, blobsTree, testing::insideCamera(rng, blobs),
      TransferFunction::preset("cool-warm"), RenderMode::Dvr, 64, 48);
  add("blobs axis-aligned", blobs, blobsTree, Camera::orbit(blobs, 0, 0, 1.1f),
      TransferFunction::preset("cool-warm"), RenderMode::Dvr, 70, 52);
  add("blobs grazing ortho", blobs, blobsTree, testing::grazingOrthoCamera(blobs),
      TransferFunction::preset("cool-warm"), RenderMode::Mip, 56, 56);
  add("phantom u16 anisotropic k8", phantom, phantomTree, Camera::orbit(phantom, 110, -20),
      TransferFunction::preset("ct-soft-bone"), RenderMode::Dvr, 64, 50, 8);
  add("phantom ortho", phantom, phantomTree,
      Camera::orbit(phantom, -40, 35, 1.2f, Projection::Orthographic),
      TransferFunction::preset("phantom"), RenderMode::Iso, 58, 58);
  add("marschner-lobb f32", field, fieldTree, Camera::orbit(field, 25, 40),
      TransferFunction::preset("cool-warm"), RenderMode::Dvr, 50, 50);

  for (const auto& [c, tree] : cases) {
    for (EssMode ess : {EssMode::Conservative, EssMode::Corners}) {
      EXPECT_EQ(differingRegions(c, ess, *tree), 0)
          << c.what << " ess " << int(ess) << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace volcast::cuda
