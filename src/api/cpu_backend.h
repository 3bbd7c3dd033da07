// The Renderer backed by the CPU reference renderer.
#pragma once

#include "volcast/renderer.h"

namespace volcast {

std::unique_ptr<Renderer> makeCpuRenderer();
std::string cpuModelName();

}  // namespace volcast
