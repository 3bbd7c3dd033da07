// The GPU Renderer that Renderer::create(Cuda) returns: --ess none renders in one launch (the
// CUDA renderer of src/cuda as it is); any other --ess runs the streaming pipeline
// (src/cuda/streaming_renderer.h) with stage 1 on CPU worker threads or on the GPU.
#pragma once

#include <memory>

#include "cuda/cuda_renderer.h"
#include "volcast/renderer.h"

namespace volcast {

std::unique_ptr<Renderer> makeCudaPipelineRenderer();
// With explicit kernel paths (tests use the strict path for bit-exact comparisons).
std::unique_ptr<Renderer> makeCudaPipelineRenderer(const cuda::KernelOptions& kernel);

}  // namespace volcast
