// Compiled only into builds with the CUDA backend (VOLCAST_WITH_CUDA).
#if VOLCAST_WITH_CUDA
#include "api/cuda_budgeted_backend.h"

#include <algorithm>

#include "api/cuda_bricked_backend.h"
#include "api/cuda_pipeline_backend.h"
#include "api/frame_conductor.h"
#include "volcast/error.h"

namespace volcast {

namespace {

// In core (the streaming pipeline) or bricked, decided when the volume is set.
class BudgetedCudaTarget final : public Stage2Target {
 public:
  explicit BudgetedCudaTarget(const GpuMemoryOptions& o) : options_(o) {}

  void setVolume(const std::shared_ptr<const Volume>& volume, SkippingState& skipping) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    inner_.reset();  // frees the old volume's device memory before measuring what is free
    hasReport_ = false;
    ResidencyReport r = decide(*volume);
    std::unique_ptr<Stage2Target> inner = r.bricked ? makeCudaBrickedTarget(brickedConfig(r))
                                                    : makeCudaStreamedTarget(cuda::KernelOptions{});
    inner->setVolume(volume, skipping);
    if (r.bricked) copyPoolFigures(*inner->residency(), r);
    inner_ = std::move(inner);
    report_ = r;
    hasReport_ = true;
  }

  FrameNeeds prepare(RenderOptions& o, SkippingState& skipping) override {
    return inner_->prepare(o, skipping);
  }

  Image render(const FrameWork& work, RenderStats& stats) override {
    Image img = inner_->render(work, stats);
    if (report_.bricked) copyPoolFigures(*inner_->residency(), report_);  // the apron may grow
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
    return inner_ ? inner_->lastBrickedFrame() : nullptr;
  }

 private:
  // In core or bricked: the options' residency, or whether the volume fits the budget and the
  // free device memory.
  ResidencyReport decide(const Volume& volume) const {
    uint64_t freeBytes = 0, totalBytes = 0;
    cuda::deviceMemory(&freeBytes, &totalBytes);
    ResidencyReport r;
    r.volumeBytes = volume.byteSize();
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
    return r;
  }

  static void copyPoolFigures(const ResidencyReport& pool, ResidencyReport& r) {
    r.brickSize = pool.brickSize;
    r.apron = pool.apron;
    r.bricks = pool.bricks;
    r.slots = pool.slots;
    r.poolBytes = pool.poolBytes;
  }

  CudaBrickedConfig brickedConfig(const ResidencyReport& r) const {
    CudaBrickedConfig c;
    const uint64_t usable =
        r.freeBytes > cuda::kDeviceMemoryReserve ? r.freeBytes - cuda::kDeviceMemoryReserve : 0;
    c.budgetBytes = std::min<uint64_t>(r.budgetBytes, usable);
    c.brickSize = options_.brickSize;
    c.strict = options_.strict;
    c.overlap = options_.overlap;
    c.threads = options_.threads;
    return c;
  }

  GpuMemoryOptions options_;
  std::unique_ptr<Stage2Target> inner_;
  ResidencyReport report_;
  bool hasReport_ = false;
};

}  // namespace

std::unique_ptr<Renderer> makeBudgetedCudaRenderer(const GpuMemoryOptions& options) {
  options.validate();
  return std::make_unique<FrameConductor>(std::make_unique<BudgetedCudaTarget>(options));
}

}  // namespace volcast

#endif  // VOLCAST_WITH_CUDA
