// The Renderer backed by the CUDA renderer (src/cuda). Compiled by the host compiler: it hands
// src/cuda plain data only (frame parameters, the baked table, voxels, work lists).
#pragma once

#include <memory>

#include "cuda/cuda_renderer.h"
#include "volcast/renderer.h"

namespace volcast {

// CUDA devices present; 0 when there is none or no driver. Never throws.
int cudaDeviceCount() noexcept;

// The default kernel paths (texture sampling, table in shared memory).
std::unique_ptr<Renderer> makeCudaRenderer();
// With explicit paths: tests use the strict path and small shared-memory capacities.
std::unique_ptr<Renderer> makeCudaRenderer(const cuda::KernelOptions& kernel);

// What the last render() of a CUDA renderer measured (null for any other renderer).
const cuda::FrameResult* lastCudaFrame(const Renderer& renderer) noexcept;

}  // namespace volcast
