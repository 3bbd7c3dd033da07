// The streaming pipeline on the device (label gpu): a pipelined frame, cut into units of N tiles
// and rendered unit by unit on several streams, is bit for bit the single-shot render of the
// whole frame's lists (N = 1, 3, a size that does not divide the tile count, every tile); so are
// the serial schedule, reused lists and GPU-built lists; edge cases (1x1 and odd images, the
// camera inside the volume, the volume off-screen, a TF that hides everything) give the no-skip
// image, and an empty frame launches nothing; the statistics are consistent with the timeline.
#include <cstring>
#include <random>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "api/cuda_octree_upload.h"
#include "api/cuda_pipeline_backend.h"
#include "cuda/gpu_worklist_builder.h"
#include "gpu_test_support.h"
#include "segment_text.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using gputest::Scene;

bool sameBits(const Image& a, const Image& b) {
  return a.floatCount() == b.floatCount() &&
         std::memcmp(a.data(), b.data(), a.floatCount() * sizeof(float)) == 0;
}

double maxAbs(const Image& a, const Image& b) {
  double m = 0;
  for (size_t i = 0; i < a.floatCount(); ++i)
    m = std::max(m, double(std::fabs(a.data()[i] - b.data()[i])));
  return m;
}

Scene sceneOf(std::shared_ptr<Volume> v, const Camera& cam, int w, int h, RenderMode mode,
              EssMode ess, const char* tf = "cool-warm") {
  Scene s;
  s.volume = std::move(v);
  s.camera = cam;
  s.tf = TransferFunction::preset(tf);
  s.options.width = w;
  s.options.height = h;
  s.options.mode = mode;
  s.options.ess = ess;
  s.options.streaming.reuseWorklists = false;
  if (mode == RenderMode::Iso) {
    const auto [lo, hi] = s.tf.resolveWindow(*s.volume);
    s.options.isoValue = lo + 0.3f * (hi - lo);
  }
  return s;
}

// The reference: the CPU builder's lists of the whole frame, rendered in one launch.
Image singleShotWithWholeFrameLists(const Scene& s, const cuda::KernelOptions& k) {
  const core::FrameParams f = makeFrameParams(*s.volume, s.camera, s.tf, s.options);
  const std::vector<core::Vec4> table = bakeTransferTable(s.tf, s.options);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(*s.volume);
  const auto ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march,
                                                      tree.finiteMagnitude());
  accel::WorklistBuildOptions wo;
  wo.mode = s.options.ess;
  accel::Worklist w;
  accel::WorklistBuilder(tree).build(f, ranges, 0, f.tiles.tileCount(), wo, w);
  const cuda::WorklistInput in{w.view(), size_t(w.regionCount()), w.segments.size()};
  return gputest::Gpu::instance().render(s, k, &in);
}

Image renderPipelined(Renderer& r, const Scene& s, RenderStats* st = nullptr) {
  r.setVolume(s.volume);
  return r.render(s.camera, s.tf, s.options, st);
}

// Every pixel the (premultiplied) background colour: what an empty ray composites to.
Image backgroundOf(const Scene& s) {
  const auto& b = s.options.background;
  Image img(s.options.width, s.options.height);
  for (size_t p = 0; p < img.floatCount() / 4; ++p) {
    for (int c = 0; c < 3; ++c)
      img.data()[p * 4 + size_t(c)] = b[size_t(c)] * b[3];
    img.data()[p * 4 + 3] = b[3];
  }
  return img;
}

const RenderMode kModes[] = {RenderMode::Dvr, RenderMode::Mip, RenderMode::Iso};

TEST(StreamPipeline, PipelinedEqualsSingleShotForEveryUnitSize) {
  VOLCAST_REQUIRE_GPU();
  const uint32_t seed = volcast::testing::testSeed();
  auto v = std::make_shared<Volume>(testing::sparseBlobs(64, 14, seed));
  auto r = makeCudaPipelineRenderer();
  for (RenderMode mode : kModes) {
    for (EssMode ess : {EssMode::Conservative, EssMode::Corners}) {
      Scene s = sceneOf(v, Camera::orbit(*v, 40, 25), 83, 61, mode, ess);  // 48 tiles
      s.options.streaming.essOn = EssPlacement::Cpu;
      const Image ref = singleShotWithWholeFrameLists(s, cuda::KernelOptions{});
      const int tiles = makeFrameParams(*v, s.camera, s.tf, s.options).tiles.tileCount();
      ASSERT_EQ(tiles, 48);
      for (int n : {1, 3, 7, tiles}) {
        s.options.streaming.unitTiles = n;
        RenderStats st;
        const Image img = renderPipelined(*r, s, &st);
        EXPECT_TRUE(sameBits(img, ref)) << "N " << n << " mode " << int(mode) << " ess " << int(ess)
                                        << " seed " << seed << " max diff " << maxAbs(img, ref);
        EXPECT_EQ(st.streaming.units, (tiles + n - 1) / n);
        EXPECT_EQ(st.streaming.essOn, "cpu");
      }
    }
  }
}

TEST(StreamPipeline, StrictPathSerialScheduleAndReuseGiveTheSameBits) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(48));
  cuda::KernelOptions strict;
  strict.sampler = cuda::SamplerPath::Strict;
  auto r = makeCudaPipelineRenderer(strict);
  Scene s = sceneOf(v, Camera::orbit(*v, -60, 30), 97, 70, RenderMode::Dvr, EssMode::Conservative,
                    "ct-soft-bone");
  s.options.streaming.essOn = EssPlacement::Cpu;
  s.options.streaming.unitTiles = 5;
  const Image ref = singleShotWithWholeFrameLists(s, strict);
  RenderStats st;
  EXPECT_TRUE(sameBits(renderPipelined(*r, s, &st), ref));
  s.options.streaming.schedule = StreamSchedule::Serial;
  EXPECT_TRUE(sameBits(r->render(s.camera, s.tf, s.options, &st), ref));
  EXPECT_EQ(st.streaming.schedule, "serial");
  double lastBuild = 0, firstKernel = 1e30;
  for (const UnitTiming& u : st.streaming.timeline) {
    lastBuild = std::max(lastBuild, u.buildEndMs);
    if (u.launched) firstKernel = std::min(firstKernel, u.kernelStartMs);
  }
  // Serial: no kernel starts before the last unit's stage 1 ended (clocks agree to ~10 us).
  EXPECT_GE(firstKernel, lastBuild - 0.05);
  // Reuse: the second frame with the same camera and TF skips stage 1 and the copies.
  s.options.streaming.schedule = StreamSchedule::Pipelined;
  s.options.streaming.reuseWorklists = true;
  RenderStats first, second;
  const Image a = r->render(s.camera, s.tf, s.options, &first);
  const Image b = r->render(s.camera, s.tf, s.options, &second);
  EXPECT_FALSE(first.streaming.reused);
  EXPECT_TRUE(second.streaming.reused);
  EXPECT_EQ(second.streaming.stage1WallMs, 0.0);
  EXPECT_EQ(second.streaming.copyMs, 0.0);
  EXPECT_TRUE(sameBits(a, ref));
  EXPECT_TRUE(sameBits(b, ref));
  // A changed camera is not reused.
  RenderStats third;
  const Camera moved = Camera::orbit(*v, -59, 30);
  r->render(moved, s.tf, s.options, &third);
  EXPECT_FALSE(third.streaming.reused);
}

using testing::listText;

// GPU stage 1 against the CPU builder, region by region.
void compareGpuAndCpuLists(const Volume& v, const Camera& cam, RenderOptions o, EssMode ess,
                           const TransferFunction& tf, const std::string& what) {
  o.ess = ess;
  const core::FrameParams f = makeFrameParams(v, cam, tf, o);
  const std::vector<core::Vec4> table = bakeTransferTable(tf, o);
  const accel::MinMaxOctree tree = accel::MinMaxOctree::build(v);
  const auto ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()), f.march,
                                                      tree.finiteMagnitude());
  accel::WorklistBuildOptions wo;
  wo.mode = ess;
  accel::Worklist cpu;
  const accel::WorklistBuildStats cs =
      accel::WorklistBuilder(tree).build(f, ranges, 0, f.tiles.tileCount(), wo, cpu);

  cuda::GpuWorklistBuilder gpu;
  gpu.setOctree(octreeUpload(tree));
  const cuda::GpuBuildResult gr = gpu.build(
      f, cuda::makeRangeTable(table.data(), int(table.size()), f.march),
      ess == EssMode::Conservative ? cuda::GpuEssMode::Conservative : cuda::GpuEssMode::Corners,
      core::kMaxSegmentsPerRegion);
  std::vector<uint32_t> begin;
  std::vector<core::RaySegment> segs;
  gpu.download(begin, segs);
  ASSERT_EQ(begin.size(), cpu.regionBegin.size()) << what;
  EXPECT_EQ(gr.segmentCount, cpu.segments.size()) << what;
  int differing = 0;
  for (size_t r = 0; r + 1 < begin.size(); ++r) {
    const uint32_t gb = begin[r], ge = begin[r + 1], cb = cpu.regionBegin[r],
                   ce = cpu.regionBegin[r + 1];
    bool same = ge - gb == ce - cb;
    for (uint32_t i = 0; same && i < ge - gb; ++i) {
      same =
          segs[gb + i].t0 == cpu.segments[cb + i].t0 && segs[gb + i].t1 == cpu.segments[cb + i].t1;
    }
    if (!same && differing++ < 3) {
      ADD_FAILURE() << what << ": region " << r << " GPU " << listText(segs.data() + gb, ge - gb)
                    << " CPU " << listText(cpu.segments.data() + cb, ce - cb);
    }
  }
  EXPECT_EQ(differing, 0) << what << ": regions whose GPU list differs from the CPU's";
  EXPECT_NEAR(gr.listedLength, cs.listedLength, 1e-6 * (1 + cs.listedLength)) << what;
  EXPECT_NEAR(gr.insideLength, cs.insideLength, 1e-6 * (1 + cs.insideLength)) << what;
}

TEST(StreamPipeline, GpuStageOneBuildsTheCpuBuildersLists) {
  VOLCAST_REQUIRE_GPU();
  const uint32_t seed = volcast::testing::testSeed();
  auto v = std::make_shared<Volume>(testing::sparseBlobs(72, 16, seed));
  for (const auto& [name, cam] : gputest::testCameras(*v)) {
    for (RenderMode mode : kModes) {
      RenderOptions o;
      o.width = 91;
      o.height = 67;
      o.mode = mode;
      const TransferFunction tf = TransferFunction::preset("cool-warm");
      if (mode == RenderMode::Iso) o.isoValue = 60.0f;
      for (EssMode ess : {EssMode::Conservative, EssMode::Corners}) {
        compareGpuAndCpuLists(*v, cam, o, ess, tf,
                              name + " mode " + std::to_string(int(mode)) + " ess " +
                                  std::to_string(int(ess)) + " seed " + std::to_string(seed));
      }
    }
  }
  // Anisotropic spacing, a u16 volume and k = 8 with 32 x 8 tiles.
  Volume a = testing::sheppLogan(40, VoxelType::U16);
  a.spacing = {0.7f, 1.0f, 1.9f};
  RenderOptions o;
  o.width = 64;
  o.height = 50;
  o.regionSize = 8;
  o.tileHeight = 8;
  compareGpuAndCpuLists(a, Camera::orbit(a, 110, -20), o, EssMode::Conservative,
                        TransferFunction::preset("ct-soft-bone"), "phantom u16 anisotropic k8");
}

TEST(StreamPipeline, GpuStageOneImageEqualsCpuStageOneImage) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sparseBlobs(64, 12, volcast::testing::testSeed()));
  auto r = makeCudaPipelineRenderer();
  for (RenderMode mode : kModes) {
    Scene s = sceneOf(v, Camera::orbit(*v, 15, 50), 120, 90, mode, EssMode::Conservative);
    s.options.streaming.essOn = EssPlacement::Cpu;
    RenderStats cs, gs;
    const Image cpu = renderPipelined(*r, s, &cs);
    s.options.streaming.essOn = EssPlacement::Gpu;
    const Image gpu = r->render(s.camera, s.tf, s.options, &gs);
    EXPECT_EQ(gs.streaming.essOn, "gpu");
    EXPECT_EQ(gs.streaming.schedule, "gpu-stage1");
    EXPECT_EQ(cs.streaming.segments, gs.streaming.segments);
    EXPECT_TRUE(sameBits(cpu, gpu)) << "mode " << int(mode) << " max diff " << maxAbs(cpu, gpu);
    // Auto with nothing measured: the GPU (docs/performance.md).
    s.options.streaming.essOn = EssPlacement::Auto;
    RenderStats as;
    auto fresh = makeCudaPipelineRenderer();
    renderPipelined(*fresh, s, &as);
    EXPECT_EQ(as.streaming.essOn, "gpu");
  }
}

TEST(StreamPipeline, EdgeCasesMatchTheNoSkipRender) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(40));
  auto r = makeCudaPipelineRenderer();
  std::mt19937 rng(volcast::testing::testSeed());
  const Dims d = v->dims();
  const std::array<float, 3> inside{0.45f * float(d.x - 1), 0.5f * float(d.y - 1),
                                    0.52f * float(d.z - 1)};
  struct Case {
    std::string name;
    Camera cam;
    int w, h;
  };
  const std::vector<Case> cases{
      {"1x1", Camera::orbit(*v, 30, 20), 1, 1},
      {"odd 37x23", Camera::orbit(*v, -30, 10), 37, 23},
      {"inside",
       Camera::lookAt(inside, {inside[0] + 5, inside[1] + 2, inside[2] - 1}, {0, 0, 1}, 80), 64,
       48},
      {"off-screen", Camera::lookAt({-50, -50, -50}, {-100, -120, -80}, {0, 0, 1}, 30), 50, 40},
  };
  for (const Case& c : cases) {
    for (EssPlacement site : {EssPlacement::Cpu, EssPlacement::Gpu}) {
      Scene s = sceneOf(v, c.cam, c.w, c.h, RenderMode::Dvr, EssMode::Conservative, "ct-soft-bone");
      s.options.streaming.essOn = site;
      s.options.streaming.unitTiles = 1 + int(rng() % 4);
      RenderStats st;
      const Image img = renderPipelined(*r, s, &st);
      Scene none = s;
      none.options.ess = EssMode::None;
      const Image ref = r->render(none.camera, none.tf, none.options, nullptr);
      EXPECT_LE(maxAbs(img, ref), 1e-6) << c.name << " site " << int(site);
      EXPECT_TRUE(sameBits(img, singleShotWithWholeFrameLists(s, cuda::KernelOptions{})))
          << c.name << " site " << int(site);
      if (c.name == "off-screen") {
        EXPECT_EQ(st.streaming.unitsLaunched, 0) << "nothing to render: nothing launched";
        EXPECT_TRUE(sameBits(img, backgroundOf(s)));
      }
    }
  }
}

TEST(StreamPipeline, ATfThatHidesEverythingLaunchesNothing) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(32));
  auto r = makeCudaPipelineRenderer();
  for (EssPlacement site : {EssPlacement::Cpu, EssPlacement::Gpu}) {
    for (RenderMode mode : {RenderMode::Dvr, RenderMode::Mip}) {
      Scene s = sceneOf(v, Camera::orbit(*v, 30, 20), 70, 50, mode, EssMode::Conservative);
      s.tf = TransferFunction({{0.0f, 0.3f, 0.2f, 0.1f, 0.0f}, {1.0f, 0.9f, 0.8f, 0.7f, 0.0f}},
                              std::nullopt, "clear");
      if (mode == RenderMode::Mip) {
        s.tf = TransferFunction({{0.0f, 0, 0, 0, 0}, {1.0f, 0, 0, 0, 0}}, std::nullopt, "black");
      }
      s.options.streaming.essOn = site;
      s.options.background = {0.2f, 0.4f, 0.6f, 1.0f};
      RenderStats st;
      const Image img = renderPipelined(*r, s, &st);
      EXPECT_EQ(st.streaming.unitsLaunched, 0);
      EXPECT_EQ(st.samples, 0u);
      EXPECT_TRUE(sameBits(img, backgroundOf(s))) << "site " << int(site) << " mode " << int(mode);
      Scene none = s;
      none.options.ess = EssMode::None;
      EXPECT_LE(maxAbs(img, r->render(none.camera, none.tf, none.options, nullptr)), 1e-6);
    }
  }
}

TEST(StreamPipeline, StatisticsAgreeWithTheTimeline) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(96));
  auto r = makeCudaPipelineRenderer();
  Scene s = sceneOf(v, Camera::orbit(*v, 30, 20), 512, 384, RenderMode::Dvr, EssMode::Conservative,
                    "phantom");
  s.options.streaming.essOn = EssPlacement::Cpu;
  s.options.streaming.unitTiles = 64;
  s.options.streaming.workers = 4;
  RenderStats st;
  renderPipelined(*r, s, &st);
  const StreamingStats& p = st.streaming;
  const int tiles = 16 * 96;
  EXPECT_EQ(p.units, tiles / 64);
  EXPECT_EQ(p.unitTiles, 64);
  EXPECT_EQ(p.workers, 4);
  ASSERT_EQ(p.timeline.size(), size_t(p.units));
  uint64_t segments = 0;
  int launched = 0;
  for (const UnitTiming& u : p.timeline) {
    segments += u.segments;
    EXPECT_EQ(u.tileEnd - u.tileBegin, 64);
    EXPECT_GE(u.worker, 0);
    EXPECT_LT(u.worker, 4);
    EXPECT_LE(u.buildStartMs, u.buildEndMs);
    if (!u.launched) continue;
    ++launched;
    // Host and GPU clocks agree to well under a millisecond (aligned at the start event).
    EXPECT_LE(u.buildEndMs, u.copyStartMs + 0.5) << "unit " << u.unit;
    EXPECT_LE(u.copyStartMs, u.copyEndMs);
    EXPECT_LE(u.copyEndMs, u.kernelStartMs + 1e-3);
    EXPECT_LT(u.kernelStartMs, u.kernelEndMs);
  }
  EXPECT_EQ(launched, p.unitsLaunched);
  EXPECT_GT(launched, 0);
  EXPECT_EQ(segments, p.segments);
  EXPECT_GE(p.overlapFraction, 0.0);
  EXPECT_LE(p.overlapFraction, 1.0);
  EXPECT_GE(p.gpuWaitMs, 0.0);
  EXPECT_GT(p.stage2Ms, 0.0);
  EXPECT_GT(p.stage1CpuMs, 0.0);
  EXPECT_LE(p.stage1CpuMs, 4 * p.stage1WallMs + 1e-6) << "4 workers: at most 4x the span";
  EXPECT_GT(p.stage1Rays, 0u);
  EXPECT_GT(st.skippedFraction, 0.0);
  EXPECT_LT(st.skippedFraction, 1.0);
  std::printf(
      "512x384: %d units, stage 1 %.3f ms (summed %.3f), stage 2 %.3f ms, wait %.3f ms, "
      "overlap %.2f\n",
      p.units, p.stage1WallMs, p.stage1CpuMs, p.stage2Ms, p.gpuWaitMs, p.overlapFraction);
  const std::string json = p.timelineJson();
  EXPECT_NE(json.find("\"units\": ["), std::string::npos);
}

}  // namespace
}  // namespace volcast
