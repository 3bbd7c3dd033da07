// The bricked renderer on the CPU: the same pool, indirection table, scheduler, passes and march
// (core/brick_march.h) as the GPU's bricked path, with the pool in host memory and the passes
// run by OpenMP threads. It is the reference the GPU's bricked images are checked against, and
// where the out-of-core logic is tested without a GPU: with BrickGrid sampling it renders the
// in-core CPU image bit for bit, whatever the pool size.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "accel/brick_plan.h"
#include "accel/brick_scheduler.h"
#include "accel/minmax_octree.h"
#include "core/brick_layout.h"
#include "core/frame.h"
#include "volcast/volume.h"

namespace volcast::cpu {

// Executes passes on the host. upload() packs bricks from the volume into the pool at once;
// launchPass() renders the pass at once; finishPass() returns what it left.
class HostBrickTarget final : public accel::BrickPassTarget {
 public:
  HostBrickTarget(const Volume& volume, const core::BrickLayout& layout, uint32_t slots,
                  const std::vector<float>& constants, int threads = 0);

  void beginFrame(const core::FrameParams& frame, const core::Vec4* table, int tableSize,
                  const core::WorklistView* worklist);
  void upload(uint64_t ticket, std::span<const accel::BrickUpload> bricks,
              uint64_t afterPass) override;
  void launchPass(uint64_t ticket, std::span<const uint32_t> entries) override;
  accel::PassOutcome finishPass(uint64_t ticket) override;
  // The frame's image (width x height x 4 floats); every pixel is written by then.
  void endFrame(float* rgba) const;

  uint64_t frameSamples() const noexcept { return samples_; }
  uint64_t uploadedBricks() const noexcept { return uploadedBricks_; }
  const core::BrickLayout& layout() const noexcept { return layout_; }

 private:
  template <class T>
  void runPass(std::span<const uint32_t> entries);

  const Volume* volume_;
  core::BrickLayout layout_;
  uint32_t slots_;
  std::vector<std::byte> pool_;
  std::vector<float> constants_;
  int threads_;
  core::FrameParams frame_;
  const core::Vec4* table_ = nullptr;
  int tableSize_ = 0;
  const core::WorklistView* worklist_ = nullptr;
  std::vector<core::RayState> states_;
  std::vector<float> image_;
  std::vector<uint8_t> requested_;
  bool firstPass_ = true;
  accel::PassOutcome last_;
  uint64_t samples_ = 0;
  uint64_t uploadedBricks_ = 0;
};

struct HostBrickedFrame {
  accel::BrickFrameStats stats;
  accel::BrickNeeds needs;
  uint64_t samples = 0;
  int apron = 0;
  bool apronGrown = false;  // the pool was rebuilt with a wider apron for this frame
};

// Octree, brick ranges, target and scheduler for one volume: renders frames through a pool of
// `slots` bricks of side `brickSize` (a power of two >= 2).
class HostBrickedRenderer {
 public:
  HostBrickedRenderer(std::shared_ptr<const Volume> volume, int brickSize, uint32_t slots,
                      accel::BrickSchedulerOptions options = {}, int threads = 0, int apron = 1);

  // table: the frame's baked TF; worklist: null for no skipping. rgba: width x height x 4.
  HostBrickedFrame render(const core::FrameParams& frame, const std::vector<core::Vec4>& table,
                          const core::WorklistView* worklist, float* rgba);

  const core::BrickLayout& layout() const noexcept { return layout_; }
  const accel::BrickScheduler& scheduler() const noexcept { return scheduler_; }
  const accel::BrickRanges& ranges() const noexcept { return ranges_; }

 private:
  std::shared_ptr<const Volume> volume_;
  core::BrickLayout layout_;
  uint32_t slots_;
  int threads_;
  accel::BrickSchedulerOptions options_;
  accel::MinMaxOctree octree_;
  accel::BrickRanges ranges_;
  std::unique_ptr<HostBrickTarget> target_;
  accel::BrickScheduler scheduler_;
};

}  // namespace volcast::cpu
