// Host wall time in milliseconds, as the stage timings and the prefetcher's statistics report it.
#pragma once

#include <chrono>

namespace volcast {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace volcast
