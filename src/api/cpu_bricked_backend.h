// The bricked renderer on the CPU as a Renderer (cpu/brick_host_renderer.h behind the frame
// conductor): the GPU's bricked path with the pool in host memory, the reference its images are
// checked against. Not one of Renderer::create's backends: tests and benchmarks make it here.
#pragma once

#include <cstdint>
#include <memory>

#include "volcast/renderer.h"

namespace volcast {

struct CpuBrickedConfig {
  int brickSize = 32;   // a power of two >= 2
  uint32_t slots = 0;   // bricks the pool holds; 0: every brick of the volume
  bool overlap = true;  // accel::BrickSchedulerOptions
  int threads = 0;      // 0: all hardware threads
};

std::unique_ptr<Renderer> makeCpuBrickedRenderer(const CpuBrickedConfig& config);

}  // namespace volcast
