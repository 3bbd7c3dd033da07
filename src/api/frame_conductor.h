// The one Renderer of every backend: the per-frame set-up every target shares, done once here
// (options checked, the target's say, frame parameters and the baked TF via
// model/frame_setup.h, the opacity range table, the CPU's whole-frame work lists), then the
// target's stage 2 (stage2_target.h).
#pragma once

#include <memory>

#include "api/residency.h"
#include "api/skipping_state.h"
#include "api/stage2_target.h"
#include "volcast/renderer.h"

namespace volcast {

class FrameConductor final : public Renderer, public ResidencyAware {
 public:
  explicit FrameConductor(std::unique_ptr<Stage2Target> target);

  void setVolume(std::shared_ptr<const Volume> volume) override;
  Image render(const Camera& camera, const TransferFunction& tf, const RenderOptions& options,
               RenderStats* stats) override;
  std::string backendName() const override { return target_->backendName(); }
  std::string deviceName() const override { return target_->deviceName(); }

  const ResidencyReport* residency() const noexcept override { return target_->residency(); }
  const BrickedFrameReport* lastBrickedFrame() const noexcept override {
    return target_->lastBrickedFrame();
  }

 private:
  void setUpFrame(const Camera& camera, const TransferFunction& tf, FrameWork& work);
  void runStage1(const FrameNeeds& needs, FrameWork& work);

  std::shared_ptr<const Volume> volume_;
  SkippingState skipping_;
  // Declared after skipping_, so destroyed first: its list builders read the octree.
  std::unique_ptr<Stage2Target> target_;
};

}  // namespace volcast
