// Host wall time of the renderers' uploads, packing and downloads, in milliseconds.
#pragma once

#include <chrono>

namespace volcast::cuda {

using HostClock = std::chrono::steady_clock;

inline double msSince(HostClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(HostClock::now() - t0).count();
}

}  // namespace volcast::cuda
