// Waiting for a producer's CUDA stream before reading its memory (device arrays handed in through
// __cuda_array_interface__, whose "stream" entry names the stream their data was written on).
#pragma once

#include <cstdint>

namespace volcast::cuda {

// stream: 1 (the legacy default stream), 2 (the per-thread default stream) or a cudaStream_t.
// Throws Error(Runtime) through VOLCAST_CUDA_CHECK on failure.
void synchronizeStream(std::uintptr_t stream);

}  // namespace volcast::cuda
