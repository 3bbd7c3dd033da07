// The GPU Renderer that Renderer::create(Cuda) returns: the frame conductor with the streamed
// CUDA target. --ess none renders in one launch (the CUDA renderer of src/cuda as it is); any
// other --ess runs the streaming pipeline (src/stream/frame_loop.h with
// src/cuda/streaming_renderer.h as its device) with stage 1 on CPU worker threads or on the GPU.
#pragma once

#include <memory>

#include "api/stage2_target.h"
#include "cuda/cuda_renderer.h"
#include "volcast/renderer.h"

namespace volcast {

std::unique_ptr<Renderer> makeCudaPipelineRenderer();
// With explicit kernel paths (tests use the strict path for bit-exact comparisons).
std::unique_ptr<Renderer> makeCudaPipelineRenderer(const cuda::KernelOptions& kernel);
// The target alone (the budgeted renderer's in-core choice).
std::unique_ptr<Stage2Target> makeCudaStreamedTarget(const cuda::KernelOptions& kernel);

}  // namespace volcast
