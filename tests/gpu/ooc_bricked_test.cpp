// Out-of-core rendering on the GPU (issue 7): volumes rendered from bricks through a pool of a
// fraction of their size against the in-core images.
//
// Tolerances, written down:
//  * Strict bricked path (the pool in linear memory, DenseGrid's float arithmetic, no FMA): the
//    CPU reference's arithmetic, like the in-core strict path: every linear channel within 2e-5
//    of the CPU (in practice bit for bit; only powf in the specular term may round apart).
//  * Texture bricked path (the atlas): samples go through the texture unit like the in-core
//    texture path, at coordinates shifted into a slot, so the 8-bit fixed-point weights may
//    round differently: against the in-core texture image the texture parity thresholds of
//    cuda_parity_test.cpp (DVR, MIP: PSNR >= 50 dB, <= 0.5 % of pixels beyond 2/255; iso:
//    PSNR >= 30 dB, <= 3 %).
#include <cstdio>
#include <fstream>

#include "accel/brick_plan.h"
#include "api/cuda_bricked_backend.h"
#include "gpu_test_support.h"
#include "test_support.h"
#include "volcast/gpu_memory.h"
#include "volcast/mapped_volume.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

using gputest::Scene;

// The modes but the unshaded isosurface, with every test camera.
std::vector<Scene> scenesOf(const std::string& name, std::shared_ptr<Volume> v,
                            const TransferFunction& tf, int width = 96, int height = 72) {
  return gputest::scenesOf(name, std::move(v), tf, width, height, 4);
}

std::unique_ptr<Renderer> brickedRenderer(const std::shared_ptr<Volume>& v, uint64_t budget,
                                          int brickSize, bool strict, bool overlap = true) {
  CudaBrickedConfig c;
  c.budgetBytes = budget;
  c.brickSize = brickSize;
  c.strict = strict;
  c.overlap = overlap;
  auto r = makeCudaBrickedRenderer(c);
  r->setVolume(v);
  return r;
}

Image renderWith(Renderer& r, const Scene& s, RenderStats* stats = nullptr) {
  return r.render(s.camera, s.tf, s.options, stats);
}

void expectStrict(const Scene& s, const Image& cpu, const Image& gpu) {
  const gputest::Diff8 d = gputest::compare8(cpu, gpu);
  std::printf("OOC strict  %-46s maxLin %.2e differing %ld\n", s.name.c_str(), d.maxLinear,
              d.differing);
  ASSERT_TRUE(gputest::allFinite(gpu)) << s.name;
  EXPECT_LE(d.maxLinear, 2e-5) << s.name;
}

void expectTextureParity(const Scene& s, const Image& inCore, const Image& bricked) {
  gputest::expectTextureParity("OOC", 46, s, inCore, bricked);
}

void printFrame(const Renderer& r, const std::string& name) {
  if (const BrickedFrameReport* f = lastBrickedFrame(r)) {
    std::printf("OOC frame   %-46s %s\n", name.c_str(), f->describe().c_str());
  }
}

// Every scene of a volume with a pool of `fraction` of the volume's bytes: strict bricked vs
// the CPU, texture bricked vs the in-core texture image. Returns how many frames needed several
// passes.
int checkVolume(const std::string& name, std::shared_ptr<Volume> v, const TransferFunction& tf,
                double fraction, int brickSize) {
  const uint64_t budget = uint64_t(double(v->byteSize()) * fraction);
  auto strict = brickedRenderer(v, budget, brickSize, true);
  auto texture = brickedRenderer(v, budget, brickSize, false);
  const ResidencyReport* rep = residencyOf(*texture);
  EXPECT_NE(rep, nullptr);
  if (rep) std::printf("OOC volume  %-46s %s\n", name.c_str(), rep->describe().c_str());
  int multi = 0;
  for (const Scene& s : scenesOf(name, v, tf)) {
    const Image cpu = gputest::renderCpu(s);
    expectStrict(s, cpu, renderWith(*strict, s));
    printFrame(*strict, s.name);
    const Image inCore = gputest::Gpu::instance().render(s, cuda::KernelOptions{});
    expectTextureParity(s, inCore, renderWith(*texture, s));
    const BrickedFrameReport* f = lastBrickedFrame(*texture);
    if (f && f->multiPass) ++multi;
  }
  return multi;
}

TEST(OocGpu, RealHeadsqWithAnEighthOfTheVolume) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(dir, "vtk-data/headsq");
  auto v = std::make_shared<Volume>(gputest::loadHeadsq(dir));
  EXPECT_GT(checkVolume("headsq", v, TransferFunction::preset("ct-soft-bone"), 1.0 / 8, 8), 0);
}

TEST(OocGpu, RealCarotidF32WithAnEighthOfTheVolume) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(path, "vtk-data/carotid.vtk");
  auto v = std::make_shared<Volume>(gputest::loadCarotidScalars(path));
  v->origin = {100, 80, 1};
  EXPECT_GT(checkVolume("carotid", v, TransferFunction::preset("cool-warm"), 1.0 / 8, 8), 0);
}

TEST(OocGpu, RealNucleonWithAnEighthOfTheVolume) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(path, "kan_inr/nucleon_41x41x41_uint8.raw");
  RawParams p;
  p.dims = {41, 41, 41};
  auto v = std::make_shared<Volume>(loadRaw(path, p));
  EXPECT_GT(checkVolume("nucleon", v, TransferFunction::preset("cool-warm"), 1.0 / 8, 8), 0);
}

// The 256^3 CT datasets need the NIfTI reader (branch io); until it is in the build the test
// says so and skips.
TEST(OocGpu, RealBonsaiWithAnEighthOfTheVolume) {
  VOLCAST_REQUIRE_GPU();
  VOLCAST_REQUIRE_GPU_DATASET(path, "VolumeRenderingData/OpenSciVis/bonsai.nii.gz");
  std::shared_ptr<Volume> v;
  try {
    LoadOptions lo;
    lo.progress = false;
    v = std::make_shared<Volume>(loadVolume(path, lo));
  } catch (const Error& e) {
    GTEST_SKIP() << "this build cannot read " << path << ": " << e.what();
  }
  EXPECT_GT(checkVolume("bonsai", v, TransferFunction::preset("ct-soft-bone"), 1.0 / 8, 32), 0);
}

// The "done when": a volume four times the budget renders identically to in-core.
TEST(OocGpu, AVolumeFourTimesTheBudgetRendersAsInCore) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(192));
  const uint64_t budget = v->byteSize() / 4;
  auto strict = brickedRenderer(v, budget, 32, true);
  auto texture = brickedRenderer(v, budget, 32, false);
  const ResidencyReport* rep = residencyOf(*texture);
  ASSERT_NE(rep, nullptr);
  EXPECT_LT(uint64_t(rep->slots), uint64_t(rep->bricks) / 4) << rep->describe();
  std::printf("OOC volume  shepp192/4x %s\n", rep->describe().c_str());
  int multi = 0;
  for (Scene s : scenesOf("shepp192-4x", v, TransferFunction::preset("ct-soft-bone"), 160, 120)) {
    const Image cpu = gputest::renderCpu(s);
    expectStrict(s, cpu, renderWith(*strict, s));
    const Image inCore = gputest::Gpu::instance().render(s, cuda::KernelOptions{});
    expectTextureParity(s, inCore, renderWith(*texture, s));
    printFrame(*texture, s.name);
    multi += lastBrickedFrame(*texture)->multiPass ? 1 : 0;
  }
  EXPECT_GT(multi, 0);
}

// A linear ramp along x seen along y in MIP: the pixel is the ramp at its x (closed form); the
// columns whose rays run through brick borders step like all others.
TEST(OocGpu, ALinearRampAcrossBrickBordersHasNoSeam) {
  VOLCAST_REQUIRE_GPU();
  const int nx = 130;
  auto v = std::make_shared<Volume>(
      testing::linearField({nx, 40, 36}, 0.0f, 1.0f / float(nx - 1), 0, 0));
  Scene s;
  s.name = "ramp";
  s.volume = v;
  s.camera.projection = Projection::Orthographic;
  s.camera.eye = {0.5f * (nx - 1), -10, 17.5f};
  s.camera.target = {0.5f * (nx - 1), 0, 17.5f};
  s.camera.orthoHeight = 36;
  s.tf = TransferFunction({{0, 0, 0, 0, 1}, {1, 1, 1, 1, 1}}, std::pair<float, float>{0, 1});
  s.options.width = 390;
  s.options.height = 108;
  s.options.mode = RenderMode::Mip;
  s.options.shading = false;
  for (const bool strictPath : {true, false}) {
    auto r = brickedRenderer(v, v->byteSize() / 8, 16, strictPath);
    const Image img = renderWith(*r, s);
    printFrame(*r, strictPath ? "ramp/strict" : "ramp/texture");
    const double halfWidth = 0.5 * 36.0 * 390.0 / 108.0;
    const int y = 54;
    double minStep = 1e9, maxStep = -1e9, maxErr = 0;
    double prev = -1;
    for (int px = 0; px < s.options.width; ++px) {
      const double wx = 0.5 * (nx - 1) + (2.0 * (px + 0.5) / 390.0 - 1.0) * halfWidth;
      if (wx < 0.5 || wx > nx - 1.5) {
        prev = -1;
        continue;
      }
      const double value = img.at(px, y)[0];
      maxErr = std::max(maxErr, std::fabs(value - wx / (nx - 1)));
      if (prev >= 0) {
        minStep = std::min(minStep, value - prev);
        maxStep = std::max(maxStep, value - prev);
      }
      prev = value;
    }
    const double even = (2.0 * halfWidth / 390.0) / (nx - 1);
    std::printf("OOC ramp    %s max error %.2e, steps %.3e .. %.3e (even %.3e)\n",
                strictPath ? "strict " : "texture", maxErr, minStep, maxStep, even);
    // The texture unit's 8-bit weights: at most 1/512 of a voxel step of the ramp.
    const double tol = strictPath ? 2e-6 : 1.0 / (512.0 * (nx - 1)) + 1e-6;
    EXPECT_LE(maxErr, tol);
    EXPECT_NEAR(minStep, even, 2 * tol);
    EXPECT_NEAR(maxStep, even, 2 * tol);
  }
}

TEST(OocGpu, AMovingCameraEvictsAndReloadsBricks) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(128));
  const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
  const std::vector<Scene> frames =
      testing::lookAroundFromCentre(v, tf, "orbit-from-inside/", 120, 90, 2.5f);
  // Size the pool for the largest frame: each view fits, the whole volume does not.
  uint32_t most = 0, total = 0;
  {
    auto probe = brickedRenderer(v, v->byteSize() * 2, 16, true);
    for (const Scene& s : frames) {
      renderWith(*probe, s);
      most = std::max(most, lastBrickedFrame(*probe)->needed);
    }
    total = residencyOf(*probe)->bricks;
  }
  ASSERT_LT(most, total * 3 / 4);
  // The smallest budget with a few slots to spare over the largest frame.
  const core::BrickLayout l = core::makeBrickLayout({128, 128, 128}, 4, 1);
  uint64_t budget = uint64_t(most) * accel::brickBudgetFor(1, l, 1).slotBytes;
  while (accel::brickBudgetFor(budget, l, 1).slots < most + 6)
    budget += budget / 20 + 1;
  ASSERT_LT(accel::brickBudgetFor(budget, l, 1).slots, total);
  for (const bool strictPath : {true, false}) {
    auto r = brickedRenderer(v, budget, 16, strictPath);
    uint32_t uploads = 0, evictions = 0;
    for (size_t i = 0; i < frames.size(); ++i) {
      const Image img = renderWith(*r, frames[i]);
      const BrickedFrameReport* f = lastBrickedFrame(*r);
      ASSERT_NE(f, nullptr);
      printFrame(*r, frames[i].name + (strictPath ? "/strict" : "/texture"));
      if (i > 0) uploads += f->uploaded;
      evictions += f->evicted;
      EXPECT_FALSE(f->multiPass) << i;
      if (strictPath) {
        expectStrict(frames[i], gputest::renderCpu(frames[i]), img);
      } else {
        expectTextureParity(frames[i],
                            gputest::Gpu::instance().render(frames[i], cuda::KernelOptions{}), img);
      }
    }
    EXPECT_GT(uploads, 0u);
    EXPECT_GT(evictions, 0u);
    // The last frame again: nothing to upload, one pass.
    renderWith(*r, frames.back());
    EXPECT_EQ(lastBrickedFrame(*r)->uploaded, 0u);
    EXPECT_EQ(lastBrickedFrame(*r)->passes, 1);
  }
}

// Documented choice: a budget too small for a frame's bricks renders correctly in several
// passes (down to a single slot); a budget below one brick and its tables fails clearly.
TEST(OocGpu, TooSmallBudgetsRenderInPassesOrFailClearly) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(64));
  // Apron 1 (DVR, MIP) for the refusal; apron 2 (iso) for the smallest pools that render.
  const accel::BrickBudget b1 =
      accel::brickBudgetFor(1, core::makeBrickLayout({64, 64, 64}, 4, 1), 1);
  const accel::BrickBudget b =
      accel::brickBudgetFor(1, core::makeBrickLayout({64, 64, 64}, 4, 2), 1);
  try {
    brickedRenderer(v, b1.minimumBytes - 1, 16, false);
    ADD_FAILURE() << "a budget below one brick was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Runtime);
    EXPECT_NE(std::string(e.what()).find("smallest budget"), std::string::npos) << e.what();
  }
  for (const uint64_t extraSlots : {0ull, 1ull, 5ull}) {
    const uint64_t budget = b.minimumBytes + extraSlots * b.slotBytes;
    auto r = brickedRenderer(v, budget, 16, true);
    for (Scene s : scenesOf("tiny-pool-" + std::to_string(extraSlots + 1), v,
                            TransferFunction::preset("ct-soft-bone"), 48, 36)) {
      if (s.name.find("orbit") == std::string::npos) continue;
      const Image img = renderWith(*r, s);
      expectStrict(s, gputest::renderCpu(s), img);
      printFrame(*r, s.name);
      EXPECT_GE(lastBrickedFrame(*r)->passes, 1);
    }
  }
}

TEST(OocGpu, WorkListsAndBricksTogether) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sparseBlobs(96, 6, 3));
  const TransferFunction tf(
      {{0, 0, 0, 0, 0}, {0.2f, 0, 0, 0, 0}, {0.6f, 1, 0.6f, 0.2f, 0.4f}, {1, 1, 1, 1, 0.9f}});
  auto r = brickedRenderer(v, v->byteSize() / 8, 16, true);
  auto cpu = Renderer::create(Backend::Cpu);
  cpu->setVolume(v);
  double skipped = 0;
  for (Scene s : scenesOf("blobs-ess", v, tf)) {
    s.options.ess = EssMode::Conservative;
    s.options.cpuPath = CpuPath::Reference;  // strict parity is with the scalar core march
    const Image ref = renderWith(*cpu, s);
    RenderStats st;
    expectStrict(s, ref, renderWith(*r, s, &st));
    skipped += st.skippedFraction;
  }
  EXPECT_GT(skipped, 0.0) << "the work lists skip empty space";
}

TEST(OocGpu, OverlapOrNotTheImageIsTheSame) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(96));
  const uint64_t budget = v->byteSize() / 6;
  auto a = brickedRenderer(v, budget, 16, false, true);
  auto b = brickedRenderer(v, budget, 16, false, false);
  for (const Scene& s : scenesOf("overlap", v, TransferFunction::preset("ct-soft-bone"))) {
    const gputest::Diff8 d = gputest::compare8(renderWith(*a, s), renderWith(*b, s));
    EXPECT_EQ(d.differing, 0) << s.name << ": the passes' split must not change the image";
  }
}

TEST(OocGpu, TheBudgetChoosesInCoreOrBrickedAndSaysSo) {
  VOLCAST_REQUIRE_GPU();
  auto v = std::make_shared<Volume>(testing::sheppLogan(96));
  Scene s = scenesOf("budget", v, TransferFunction::preset("ct-soft-bone"))[0];
  const Image inCoreImg = gputest::Gpu::instance().render(s, cuda::KernelOptions{});
  for (const uint64_t budget : {v->byteSize() * 2, v->byteSize() / 3}) {
    GpuMemoryOptions o;
    o.budgetBytes = budget;
    auto r = Renderer::create(Backend::Cuda, o);
    r->setVolume(v);
    const ResidencyReport* rep = residencyOf(*r);
    ASSERT_NE(rep, nullptr);
    std::printf("OOC budget  %s\n", rep->describe().c_str());
    EXPECT_EQ(rep->bricked, budget < v->byteSize());
    EXPECT_NE(rep->describe().find(rep->bricked ? "bricks" : "in core"), std::string::npos);
    expectTextureParity(s, inCoreImg, renderWith(*r, s));
    EXPECT_EQ(lastBrickedFrame(*r) != nullptr, rep->bricked);
  }
  GpuMemoryOptions automatic;  // a fraction of the free memory: 884 KiB fits
  auto r = Renderer::create(Backend::Cuda, automatic);
  r->setVolume(v);
  ASSERT_NE(residencyOf(*r), nullptr);
  EXPECT_FALSE(residencyOf(*r)->bricked);
  EXPECT_TRUE(residencyOf(*r)->budgetFromFreeMemory);
}

// A raw file on disk, memory-mapped, rendered from bricks: the image of the loaded volume.
TEST(OocGpu, AMemoryMappedFileRendersFromBricks) {
  VOLCAST_REQUIRE_GPU();
  const Volume loaded = testing::sheppLogan(128);
  const std::string path = testing::testOutputPath("ooc_gpu_shepp128.raw");
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(loaded.data()), std::streamsize(loaded.byteSize()));
  }
  RawParams p;
  p.dims = loaded.dims();
  auto mapped = std::make_shared<Volume>(mapRawVolume(path, p));
  auto r = brickedRenderer(mapped, mapped->byteSize() / 5, 32, true);
  for (const Scene& s : scenesOf("mapped", mapped, TransferFunction::preset("ct-soft-bone"))) {
    if (s.options.mode == RenderMode::Iso) continue;
    expectStrict(s, gputest::renderCpu(s), renderWith(*r, s));
  }
}

}  // namespace
}  // namespace volcast
