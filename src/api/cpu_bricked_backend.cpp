// The CPU's bricked stage-2 target: cpu::HostBrickedRenderer, with the conductor's lists.
#include "api/cpu_bricked_backend.h"

#include <chrono>

#include "accel/brick_plan.h"
#include "api/brick_report.h"
#include "api/cpu_backend.h"
#include "api/frame_conductor.h"
#include "cpu/brick_host_renderer.h"
#include "volcast/error.h"

namespace volcast {

namespace {

using Clock = std::chrono::steady_clock;
using Ms = std::chrono::duration<double, std::milli>;

class CpuBrickedTarget final : public Stage2Target {
 public:
  explicit CpuBrickedTarget(const CpuBrickedConfig& c) : config_(c) {}

  void setVolume(const std::shared_ptr<const Volume>& volume, SkippingState&) override {
    if (!volume || volume->empty()) throw Error(ErrorKind::Usage, "setVolume: no volume");
    requireHostVoxels(*volume);
    renderer_.reset();
    hasFrame_ = false;
    accel::BrickSchedulerOptions so;
    so.overlap = config_.overlap;
    renderer_ = std::make_unique<cpu::HostBrickedRenderer>(volume, config_.brickSize,
                                                           slotsFor(*volume), so, config_.threads);
  }

  FrameNeeds prepare(RenderOptions& o, SkippingState&) override {
    FrameNeeds needs;
    needs.lists = o.ess != EssMode::None;
    needs.ranges = needs.lists;
    return needs;
  }

  Image render(const FrameWork& work, RenderStats& stats) override {
    const RenderOptions& o = work.options;
    Image image(o.width, o.height);
    const core::WorklistView view = work.lists ? work.lists->view() : core::WorklistView{};
    const auto s2 = Clock::now();
    const cpu::HostBrickedFrame f =
        renderer_->render(work.frame, work.table, work.lists ? &view : nullptr, image.data());
    stats.stage1Ms = work.stage1Ms;
    stats.stage2Ms = Ms(Clock::now() - s2).count();
    stats.samples = f.samples;
    stats.rays = uint64_t(o.width) * uint64_t(o.height);
    stats.skippedFraction = work.lists ? work.listStats.skippedEstimate() : 0.0;
    frame_ = BrickedFrameReport{};
    reportBrickFrame(f.stats, frame_);
    frame_.apronGrown = f.apronGrown;
    hasFrame_ = true;
    return image;
  }

  std::string backendName() const override { return "cpu"; }
  std::string deviceName() const override { return cpuModelName(); }
  const BrickedFrameReport* lastBrickedFrame() const noexcept override {
    return hasFrame_ ? &frame_ : nullptr;
  }

 private:
  uint32_t slotsFor(const Volume& v) const {
    if (config_.slots > 0) return config_.slots;
    const int shift = accel::brickShiftOf(config_.brickSize);
    if (shift < 0) return 1;  // the renderer names the bad size
    const Dims d = v.dims();
    return core::makeBrickLayout(core::Int3{int(d.x), int(d.y), int(d.z)}, shift, 1).brickCount();
  }

  CpuBrickedConfig config_;
  std::unique_ptr<cpu::HostBrickedRenderer> renderer_;
  BrickedFrameReport frame_;
  bool hasFrame_ = false;
};

}  // namespace

std::unique_ptr<Renderer> makeCpuBrickedRenderer(const CpuBrickedConfig& config) {
  return std::make_unique<FrameConductor>(std::make_unique<CpuBrickedTarget>(config));
}

}  // namespace volcast
