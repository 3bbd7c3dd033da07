// Stage 2 of a frame, one implementation per target: the CPU's tiles (cpu_backend.cpp), the
// CUDA streaming pipeline (cuda_pipeline_backend.cpp), the CPU's and the GPU's bricked pool
// (cpu_bricked_backend.cpp, cuda_bricked_backend.cpp) and the budgeted GPU renderer that picks
// one of the two GPU targets per volume (cuda_budgeted_backend.cpp). The frame conductor
// (frame_conductor.h) does the set-up every target shares and calls these, as
// accel::BrickScheduler calls a BrickPassTarget.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "api/skipping_state.h"
#include "core/frame.h"
#include "volcast/gpu_memory.h"
#include "volcast/renderer.h"

namespace volcast {

// What a target asks the conductor to set up before its stage 2.
struct FrameNeeds {
  bool ranges = false;  // the opacity range table (the octree is built for it on first use)
  bool lists = false;   // every tile's work lists, by CPU stage 1 (options.ess, options.threads)
};

// A frame as the conductor has set it up.
struct FrameWork {
  const Volume* volume = nullptr;
  RenderOptions options;  // validated, with the target's adjustments
  core::FrameParams frame;
  std::vector<core::Vec4> table;                     // the baked TF
  const accel::OpacityRangeTable* ranges = nullptr;  // when needed
  const accel::Worklist* lists = nullptr;            // when needed
  accel::WorklistBuildStats listStats;
  SkippingState* skipping = nullptr;  // the octree, for targets that make lists of their own
  std::chrono::steady_clock::time_point start;  // when render() was called
  double setupMs = 0;                           // frame parameters and TF table
  double stage1Ms = 0;                          // the range table and the lists
};

class Stage2Target {
 public:
  virtual ~Stage2Target() = default;

  // A new volume (null: none). The target refuses what it cannot render (Error) and makes what
  // it keeps per volume: a device upload, a brick pool, the octree (through `skipping`).
  virtual void setVolume(const std::shared_ptr<const Volume>& volume, SkippingState& skipping) = 0;
  // Before the frame's set-up: what the frame needs. May adjust the options (the streaming
  // pipeline's region size) and build what the frame needs first (the CPU's padded copy).
  virtual FrameNeeds prepare(RenderOptions& options, SkippingState& skipping) = 0;
  // Stage 2 (with any stage 1 the target does itself) into a new image; fills what it knows of
  // the stats (the conductor adds the total time, backend and device).
  virtual Image render(const FrameWork& work, RenderStats& stats) = 0;

  virtual std::string backendName() const = 0;
  virtual std::string deviceName() const = 0;
  virtual const ResidencyReport* residency() const noexcept { return nullptr; }
  virtual const BrickedFrameReport* lastBrickedFrame() const noexcept { return nullptr; }
};

}  // namespace volcast
