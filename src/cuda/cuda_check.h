// VOLCAST_CUDA_CHECK(expr): every CUDA runtime call goes through it. A failure throws
// volcast::Error(Runtime) naming the expression, file:line and CUDA's own error name and string.
// VOLCAST_CUDA_CHECK_LAUNCH() after every kernel launch catches bad configurations at once.
#pragma once

#include <cuda_runtime.h>

namespace volcast::cuda {

[[noreturn]] void throwCudaError(cudaError_t status, const char* expression, const char* file,
                                 int line);

inline void checkCuda(cudaError_t status, const char* expression, const char* file, int line) {
  if (status != cudaSuccess) throwCudaError(status, expression, file, line);
}

}  // namespace volcast::cuda

#define VOLCAST_CUDA_CHECK(expr) ::volcast::cuda::checkCuda((expr), #expr, __FILE__, __LINE__)
#define VOLCAST_CUDA_CHECK_LAUNCH(name) \
  ::volcast::cuda::checkCuda(cudaGetLastError(), "launch of " name, __FILE__, __LINE__)
