// Compiled only into builds with the CUDA backend (VOLCAST_WITH_CUDA).
#if VOLCAST_WITH_CUDA
#include "api/cuda_bricked_backend.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <span>
#include <type_traits>

#include "accel/brick_plan.h"
#include "accel/brick_scheduler.h"
#include "accel/minmax_octree.h"
#include "accel/opacity_range_cache.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "api/cuda_pipeline_backend.h"
#include "api/cuda_voxel_kind.h"
#include "api/residency.h"
#include "core/brick_march.h"
#include "model/frame_setup.h"
#include "volcast/error.h"

namespace volcast {

namespace {

using Ms = std::chrono::duration<double, std::milli>;
using Clock = std::chrono::steady_clock;

static_assert(sizeof(accel::BrickUpload) == 8 && std::is_standard_layout_v<accel::BrickUpload>,
              "uploads are handed to the GPU as (brick, slot) pairs");

// The scheduler's passes and uploads, run by the GPU.
class GpuBrickTarget final : public accel::BrickPassTarget {
 public:
  explicit GpuBrickTarget(cuda::BrickRenderer& gpu) : gpu_(gpu) {}
  void upload(uint64_t ticket, std::span<const accel::BrickUpload> bricks,
              uint64_t afterPass) override {
    gpu_.upload(ticket, reinterpret_cast<const uint32_t*>(bricks.data()), bricks.size(), afterPass);
  }
  void launchPass(uint64_t ticket, std::span<const uint32_t> entries) override {
    gpu_.launchPass(ticket, entries.data(), entries.size());
  }
  accel::PassOutcome finishPass(uint64_t ticket) override {
    accel::PassOutcome o;
    o.unfinished = gpu_.finishPass(ticket, &o.requested);
    return o;
  }

 private:
  cuda::BrickRenderer& gpu_;
};

class CudaBrickedRenderer final : public Renderer, public ResidencyAware {
 public:
  explicit CudaBrickedRenderer(const CudaBrickedConfig& c) : config_(c), gpu_(0) {
    if (accel::brickShiftOf(c.brickSize) < 3) {
      throw Error(ErrorKind::Usage,
                  "bricked renderer: brick size: expected a power of two in "
                  "8..256, found " +
                      std::to_string(c.brickSize));
    }
  }

  void setVolume(std::shared_ptr<const Volume> volume) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    const Dims d = volume->dims();
    volume_ = std::move(volume);
    layout_ = core::makeBrickLayout(core::Int3{int(d.x), int(d.y), int(d.z)},
                                    accel::brickShiftOf(config_.brickSize), 1);
    // One octree serves both: its leaves (8^3) for the work lists, its level of side B for the
    // bricks' ranges.
    octree_ = accel::MinMaxOctree::build(*volume_, accel::MinMaxOctree::kDefaultLeafSize,
                                         config_.threads);
    ranges_ = accel::BrickRanges::fromOctree(octree_, layout_);
    builder_ = std::make_unique<accel::WorklistBuilder>(octree_);
    rangeCache_.invalidate();
    report_ = ResidencyReport{};
    report_.bricked = true;
    report_.reason = "a bricked renderer";
    report_.volumeBytes = volume_->byteSize();
    report_.budgetBytes = config_.budgetBytes;
    report_.bricks = layout_.brickCount();
    report_.brickSize = config_.brickSize;
    hasFrame_ = false;
    buildPool();
  }

  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               RenderStats* stats) override {
    if (!volume_) throw Error(ErrorKind::Usage, "render: setVolume was not called");
    const auto start = Clock::now();
    const core::FrameParams frame = makeFrameParams(*volume_, camera, tf, options);
    const std::vector<core::Vec4> table = bakeTransferTable(tf, options);
    frameReport_ = BrickedFrameReport{};
    const int need = core::apronNeeded(frame.march);
    if (need > layout_.apron) {
      layout_.apron = need;  // every stored brick changes: a new pool, nothing resident
      buildPool();
      frameReport_.apronGrown = true;
    }
    const accel::OpacityRangeTable& ranges =
        rangeCache_.get(table, frame.march, octree_.finiteMagnitude());
    accel::WorklistBuildStats built;
    cuda::WorklistInput input;
    const bool skip = options.ess != EssMode::None;
    if (skip) {
      accel::WorklistBuildOptions wo;
      wo.mode = options.ess;
      wo.threads = options.threads;
      built = builder_->build(frame, ranges, 0, frame.tiles.tileCount(), wo, worklist_);
      input.view = worklist_.view();
      input.regionCount = size_t(worklist_.regionCount());
      input.segmentCount = worklist_.segments.size();
    }
    const auto planStart = Clock::now();
    const accel::BrickNeeds needs =
        accel::planBrickNeeds(layout_, ranges_, ranges, frame, config_.threads);
    const auto s2 = Clock::now();
    Image image(options.width, options.height);
    gpu_.beginFrame(frame, table.data(), int(table.size()), skip ? &input : nullptr);
    GpuBrickTarget target(gpu_);
    const accel::BrickFrameStats st = scheduler_.renderFrame(target, needs);
    const cuda::BrickFrameTimes t = gpu_.endFrame(image.data());
    const auto end = Clock::now();

    BrickedFrameReport& r = frameReport_;
    r.needed = st.needed;
    r.cacheHits = st.cacheHits;
    r.uploaded = st.uploaded;
    r.evicted = st.evicted;
    r.passes = st.passes;
    r.chunks = st.chunks;
    r.cleanupPasses = st.cleanupPasses;
    r.multiPass = st.multiPass;
    r.stoppedEarly = st.stoppedEarly;
    r.planMs = Ms(s2 - planStart).count();
    r.kernelMs = t.kernelMs;
    r.copyMs = t.copyMs;
    r.scatterMs = t.scatterMs;
    r.packMs = t.packMs;
    r.uploadCallMs = t.uploadCallMs;
    r.uploadBytes = t.uploadBytes;
    hasFrame_ = true;
    if (stats) {
      stats->totalMs = Ms(end - start).count();
      stats->stage1Ms = Ms(s2 - start).count();
      stats->stage2Ms = t.kernelMs;
      stats->samples = t.samples;
      stats->rays = uint64_t(options.width) * uint64_t(options.height);
      stats->skippedFraction = skip ? built.skippedEstimate() : 0.0;
      stats->backend = "cuda";
      stats->device = deviceName();
      stats->threads = 0;
    }
    return image;
  }

  std::string backendName() const override { return "cuda"; }
  std::string deviceName() const override { return gpu_.device().describe(); }
  const ResidencyReport* residency() const noexcept override {
    return volume_ ? &report_ : nullptr;
  }
  const BrickedFrameReport* lastBrickedFrame() const noexcept override {
    return hasFrame_ ? &frameReport_ : nullptr;
  }
  ResidencyReport& report() noexcept { return report_; }

 private:
  void buildPool() {
    const cuda::VoxelKind kind = cudaVoxelKind(volume_->type());
    const accel::BrickBudget b =
        accel::brickBudgetFor(config_.budgetBytes, layout_, voxelSize(volume_->type()));
    const std::string what = volume_->source.empty() ? "volume" : volume_->source;
    if (b.slots == 0) {
      throw Error(ErrorKind::Runtime,
                  what + ": a GPU memory budget of " + formatBytes(config_.budgetBytes) +
                      " cannot hold one brick of " + std::to_string(config_.brickSize) + "^3 (" +
                      std::to_string(layout_.stored()) + "^3 with the apron, " +
                      formatBytes(b.slotBytes) + ") with the tables of " +
                      std::to_string(layout_.brickCount()) + " bricks (" +
                      formatBytes(b.tableBytes) +
                      ") and two staging buffers; the smallest "
                      "budget for this volume is " +
                      formatBytes(b.minimumBytes));
    }
    cuda::BrickPoolSpec spec;
    spec.voxels = volume_->data();
    spec.type = kind;
    spec.sampleScale = sampleScale(volume_->type());
    spec.layout = layout_;
    spec.slots = b.slots;
    spec.constants = ranges_.constants.data();
    spec.sampler = config_.strict ? cuda::SamplerPath::Strict : cuda::SamplerPath::Texture;
    spec.stagingBytes = size_t(b.stagingBytes);
    spec.packThreads = config_.threads;
    spec.what = what;
    gpu_.setPool(spec);
    accel::BrickSchedulerOptions so;
    so.overlap = config_.overlap;
    scheduler_ = accel::BrickScheduler(gpu_.slots(), layout_.brickCount(), so);
    report_.slots = gpu_.slots();
    report_.apron = layout_.apron;
    report_.poolBytes = cuda::brickPoolDeviceBytes(layout_, kind, gpu_.slots(), spec.stagingBytes);
  }

  CudaBrickedConfig config_;
  cuda::BrickRenderer gpu_;
  std::shared_ptr<const Volume> volume_;
  core::BrickLayout layout_;
  accel::MinMaxOctree octree_;
  accel::BrickRanges ranges_;
  std::unique_ptr<accel::WorklistBuilder> builder_;
  accel::Worklist worklist_;
  accel::OpacityRangeCache rangeCache_;
  accel::BrickScheduler scheduler_;
  ResidencyReport report_;
  BrickedFrameReport frameReport_;
  bool hasFrame_ = false;
};

// In core or bricked, decided when the volume is set.
class BudgetedCudaRenderer final : public Renderer, public ResidencyAware {
 public:
  explicit BudgetedCudaRenderer(const GpuMemoryOptions& o) : options_(o) {}

  void setVolume(std::shared_ptr<const Volume> volume) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    inner_.reset();  // frees the old volume's device memory before measuring what is free
    bricked_ = nullptr;
    uint64_t freeBytes = 0, totalBytes = 0;
    cuda::deviceMemory(&freeBytes, &totalBytes);
    ResidencyReport r;
    r.volumeBytes = volume->byteSize();
    r.freeBytes = freeBytes;
    r.budgetFromFreeMemory = !options_.budgetBytes;
    r.budgetBytes = options_.budgetBytes.value_or(
        uint64_t(GpuMemoryOptions::kDefaultFraction * double(freeBytes)));
    const bool fitsBudget = r.volumeBytes <= r.budgetBytes;
    const bool fitsDevice = r.volumeBytes + cuda::kDeviceMemoryReserve <= freeBytes;
    switch (options_.residency) {
      case Residency::InCore:
        r.bricked = false;
        r.reason = "asked for";
        break;
      case Residency::Bricked:
        r.bricked = true;
        r.reason = "asked for";
        break;
      case Residency::Auto:
        r.bricked = !fitsBudget || !fitsDevice;
        r.reason = !fitsBudget   ? "the volume does not fit the budget"
                   : !fitsDevice ? "the volume does not fit the free GPU memory"
                                 : "the volume fits the budget";
        break;
    }
    if (r.bricked) {
      CudaBrickedConfig c;
      c.budgetBytes = std::min<uint64_t>(r.budgetBytes, freeBytes > cuda::kDeviceMemoryReserve
                                                            ? freeBytes - cuda::kDeviceMemoryReserve
                                                            : 0);
      c.brickSize = options_.brickSize;
      c.strict = options_.strict;
      c.overlap = options_.overlap;
      c.threads = options_.threads;
      auto b = std::make_unique<CudaBrickedRenderer>(c);
      b->setVolume(volume);
      const ResidencyReport& br = *b->residency();
      r.brickSize = br.brickSize;
      r.apron = br.apron;
      r.bricks = br.bricks;
      r.slots = br.slots;
      r.poolBytes = br.poolBytes;
      bricked_ = b.get();
      inner_ = std::move(b);
    } else {
      inner_ = makeCudaPipelineRenderer();
      inner_->setVolume(volume);
    }
    report_ = r;
    hasReport_ = true;
  }

  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               RenderStats* stats) override {
    if (!inner_) throw Error(ErrorKind::Usage, "render: setVolume was not called");
    Image img = inner_->render(camera, tf, options, stats);
    if (bricked_) {
      // The apron may have widened: the pool's figures with it.
      const ResidencyReport& br = *bricked_->residency();
      report_.apron = br.apron;
      report_.slots = br.slots;
      report_.poolBytes = br.poolBytes;
    }
    return img;
  }

  std::string backendName() const override { return "cuda"; }
  std::string deviceName() const override {
    return inner_ ? inner_->deviceName() : std::string("CUDA device");
  }
  const ResidencyReport* residency() const noexcept override {
    return hasReport_ ? &report_ : nullptr;
  }
  const BrickedFrameReport* lastBrickedFrame() const noexcept override {
    return bricked_ ? bricked_->lastBrickedFrame() : nullptr;
  }

 private:
  GpuMemoryOptions options_;
  std::unique_ptr<Renderer> inner_;
  CudaBrickedRenderer* bricked_ = nullptr;
  ResidencyReport report_;
  bool hasReport_ = false;
};

}  // namespace

std::unique_ptr<Renderer> makeCudaBrickedRenderer(const CudaBrickedConfig& config) {
  return std::make_unique<CudaBrickedRenderer>(config);
}

std::unique_ptr<Renderer> makeBudgetedCudaRenderer(const GpuMemoryOptions& options) {
  options.validate();
  return std::make_unique<BudgetedCudaRenderer>(options);
}

}  // namespace volcast

#endif  // VOLCAST_WITH_CUDA
