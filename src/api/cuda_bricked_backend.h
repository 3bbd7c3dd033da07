// The bricked CUDA renderer of volcast/gpu_memory.h (compiled only with the CUDA backend): the
// frame conductor with the GPU's brick pool as its stage 2 (cuda/brick_renderer.h, passes by
// accel::BrickScheduler).
#pragma once

#include <cstdint>
#include <memory>

#include "api/stage2_target.h"
#include "cuda/brick_renderer.h"
#include "volcast/gpu_memory.h"
#include "volcast/renderer.h"

namespace volcast {

struct CudaBrickedConfig {
  uint64_t budgetBytes = 0;  // the pool with its tables and staging
  int brickSize = 32;
  bool strict = false;
  bool overlap = true;
  int threads = 0;
};

// Renders every volume from bricks through a pool that fits budgetBytes. Throws Error(Runtime)
// at setVolume when the budget cannot hold a single brick with the tables.
std::unique_ptr<Renderer> makeCudaBrickedRenderer(const CudaBrickedConfig& config);
// The target alone (the budgeted renderer's bricked choice).
std::unique_ptr<Stage2Target> makeCudaBrickedTarget(const CudaBrickedConfig& config);

}  // namespace volcast
