// Compiled only into builds with the CUDA backend (VOLCAST_WITH_CUDA).
#if VOLCAST_WITH_CUDA
#include "api/cuda_bricked_backend.h"

#include <chrono>
#include <span>
#include <string>
#include <type_traits>

#include "accel/brick_plan.h"
#include "accel/brick_scheduler.h"
#include "api/brick_report.h"
#include "api/cuda_voxel_kind.h"
#include "api/frame_conductor.h"
#include "core/brick_march.h"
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

class CudaBrickedTarget final : public Stage2Target {
 public:
  explicit CudaBrickedTarget(const CudaBrickedConfig& c) : config_(c), gpu_(0) {
    if (accel::brickShiftOf(c.brickSize) < 3) {
      throw Error(ErrorKind::Usage,
                  "bricked renderer: brick size: expected a power of two in "
                  "8..256, found " +
                      std::to_string(c.brickSize));
    }
  }

  void setVolume(const std::shared_ptr<const Volume>& volume, SkippingState& skipping) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    const Dims d = volume->dims();
    volume_ = volume;
    layout_ = core::makeBrickLayout(core::Int3{int(d.x), int(d.y), int(d.z)},
                                    accel::brickShiftOf(config_.brickSize), 1);
    // One octree serves both: its leaves (8^3) for the work lists, its level of side B for the
    // bricks' ranges.
    ranges_ = accel::BrickRanges::fromOctree(skipping.octree(config_.threads), layout_);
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

  FrameNeeds prepare(RenderOptions& o, SkippingState&) override {
    FrameNeeds needs;
    needs.ranges = true;  // the bricks the frame needs
    needs.lists = o.ess != EssMode::None;
    return needs;
  }

  Image render(const FrameWork& work, RenderStats& stats) override {
    frameReport_ = BrickedFrameReport{};
    widenApronFor(work.frame.march);
    const auto planStart = Clock::now();
    const accel::BrickNeeds needs =
        accel::planBrickNeeds(layout_, ranges_, *work.ranges, work.frame, config_.threads);
    const auto s2 = Clock::now();
    Image image(work.options.width, work.options.height);
    const cuda::BrickFrameTimes t = renderPasses(work, needs, image);
    frameReport_.planMs = Ms(s2 - planStart).count();
    hasFrame_ = true;
    stats.stage1Ms = Ms(s2 - work.start).count();
    stats.stage2Ms = t.kernelMs;
    stats.samples = t.samples;
    stats.rays = uint64_t(work.options.width) * uint64_t(work.options.height);
    stats.skippedFraction = work.lists ? work.listStats.skippedEstimate() : 0.0;
    stats.threads = 0;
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

 private:
  // An isosurface or a longer step needs a wider apron: every stored brick changes, so a new
  // pool with nothing resident.
  void widenApronFor(const core::MarchParams& march) {
    const int need = core::apronNeeded(march);
    if (need <= layout_.apron) return;
    layout_.apron = need;
    buildPool();
    frameReport_.apronGrown = true;
  }

  // The frame's passes through the scheduler into image, and their times in the frame's report.
  cuda::BrickFrameTimes renderPasses(const FrameWork& work, const accel::BrickNeeds& needs,
                                     Image& image) {
    cuda::WorklistInput input;
    if (work.lists) {
      input.view = work.lists->view();
      input.regionCount = size_t(work.lists->regionCount());
      input.segmentCount = work.lists->segments.size();
    }
    gpu_.beginFrame(work.frame, work.table.data(), int(work.table.size()),
                    work.lists ? &input : nullptr);
    GpuBrickTarget target(gpu_);
    reportBrickFrame(scheduler_.renderFrame(target, needs), frameReport_);
    const cuda::BrickFrameTimes t = gpu_.endFrame(image.data());
    BrickedFrameReport& r = frameReport_;
    r.kernelMs = t.kernelMs;
    r.copyMs = t.copyMs;
    r.scatterMs = t.scatterMs;
    r.packMs = t.packMs;
    r.uploadCallMs = t.uploadCallMs;
    r.uploadBytes = t.uploadBytes;
    return t;
  }

  void buildPool();

  CudaBrickedConfig config_;
  cuda::BrickRenderer gpu_;
  std::shared_ptr<const Volume> volume_;
  core::BrickLayout layout_;
  accel::BrickRanges ranges_;
  accel::BrickScheduler scheduler_;
  ResidencyReport report_;
  BrickedFrameReport frameReport_;
  bool hasFrame_ = false;
};

void CudaBrickedTarget::buildPool() {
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
                    std::to_string(layout_.brickCount()) + " bricks (" + formatBytes(b.tableBytes) +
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

}  // namespace

std::unique_ptr<Stage2Target> makeCudaBrickedTarget(const CudaBrickedConfig& config) {
  return std::make_unique<CudaBrickedTarget>(config);
}

std::unique_ptr<Renderer> makeCudaBrickedRenderer(const CudaBrickedConfig& config) {
  return std::make_unique<FrameConductor>(makeCudaBrickedTarget(config));
}

}  // namespace volcast

#endif  // VOLCAST_WITH_CUDA
