// The CPU reference renderer: the shared core's march loop over every pixel, tiles in parallel.
#pragma once

#include <cstdint>

#include "core/frame.h"
#include "volcast/volume.h"

namespace volcast::cpu {

struct CpuFrameResult {
  uint64_t samples = 0;
  uint64_t rays = 0;
  uint64_t skipped = 0;  // fast path: samples skipped in empty leaves (no-skip count = sum)
  int threads = 0;
  uint64_t laneSteps = 0;  // fast path: packet steps x lanes (samples / laneSteps = utilisation)
};

// Renders into rgba (width x height x 4 floats, premultiplied over the background).
// worklist: null for no skipping; else the frame's work lists in the core/worklist.h layout.
// threads: 0 = all hardware threads. The image does not depend on the thread count.
CpuFrameResult renderFrame(const Volume& volume, const core::FrameParams& frame,
                           const core::Vec4* table, int tableSize,
                           const core::WorklistView* worklist, float* rgba, int threads);

}  // namespace volcast::cpu
