// Whether a CUDA device is there, for the factory and the GPU tests.
#pragma once

namespace volcast {

// CUDA devices present; 0 when there is none, no driver or no CUDA build. Never throws.
int cudaDeviceCount() noexcept;

}  // namespace volcast
