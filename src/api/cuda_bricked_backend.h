// The CUDA renderers of volcast/gpu_memory.h (compiled only with the CUDA backend): the bricked
// renderer, and the budgeted one that picks in-core or bricked at setVolume.
#pragma once

#include <cstdint>
#include <memory>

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

// In core when the volume fits, else bricked (GpuMemoryOptions::residency).
std::unique_ptr<Renderer> makeBudgetedCudaRenderer(const GpuMemoryOptions& options);

}  // namespace volcast
