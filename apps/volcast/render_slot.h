// A prefetch slot of animate (volcast/series_prefetcher.h): a step read and given to this slot's
// own renderer — setVolume builds the octree, and a 1x1 frame builds what a backend builds on
// its first frame (the CPU fast path's padded copy) — all on the prefetch thread.
#pragma once

#include <memory>

#include "render_flags.h"
#include "series_source.h"
#include "volcast/renderer.h"
#include "volcast/series_prefetcher.h"

namespace volcast::cli {

class RenderSlot final : public StepSlot {
 public:
  RenderSlot(const SourceSteps& steps, std::unique_ptr<Renderer> renderer,
             const RenderOptions& options, const TransferFunction& tf)
      : steps_(steps), renderer_(std::move(renderer)), options_(options), tf_(tf) {}

  void prepare(int64_t step) override;
  const std::shared_ptr<Volume>& volume() const noexcept { return volume_; }
  Renderer& renderer() noexcept { return *renderer_; }

 private:
  const SourceSteps& steps_;
  std::unique_ptr<Renderer> renderer_;
  RenderOptions options_;
  TransferFunction tf_;
  std::shared_ptr<Volume> volume_;
};

}  // namespace volcast::cli
