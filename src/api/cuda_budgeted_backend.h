// The budgeted CUDA renderer of volcast/gpu_memory.h (compiled only with the CUDA backend): in
// core (the streaming pipeline) when the volume fits, else bricked; decided at setVolume.
#pragma once

#include <memory>

#include "volcast/gpu_memory.h"
#include "volcast/renderer.h"

namespace volcast {

std::unique_ptr<Renderer> makeBudgetedCudaRenderer(const GpuMemoryOptions& options);

}  // namespace volcast
