// The CPU backend's Renderer: the frame conductor with the CPU's tiles as its stage 2 (the
// reference renderer or the fast path).
#pragma once

#include "volcast/renderer.h"

namespace volcast {

std::unique_ptr<Renderer> makeCpuRenderer();
std::string cpuModelName();
// Error(Usage) naming the volume when its voxels are in device memory.
void requireHostVoxels(const Volume& volume);

}  // namespace volcast
