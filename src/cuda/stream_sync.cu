#include "cuda/cuda_check.h"
#include "cuda/stream_sync.h"

namespace volcast::cuda {

void synchronizeStream(std::uintptr_t stream) {
  // 1 and 2 are the runtime's own handles cudaStreamLegacy and cudaStreamPerThread.
  VOLCAST_CUDA_CHECK(cudaStreamSynchronize(reinterpret_cast<cudaStream_t>(stream)));
}

}  // namespace volcast::cuda
