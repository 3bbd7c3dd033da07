// VOLCAST_CUDA_CHECK(expr): every CUDA runtime call goes through it. A failure throws
// volcast::Error(Runtime) naming the expression, file:line and CUDA's own error name and string.
// VOLCAST_CUDA_CHECK_LAUNCH() after every kernel launch catches bad configurations at once.
// With VOLCAST_CUDA_SYNC_LAUNCHES (on in Debug builds, where NDEBUG is not defined, or with the
// CMake option of that name) it also waits for the device, so that a fault inside a kernel is
// reported at the launch that caused it rather than at some later call.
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
#ifndef VOLCAST_CUDA_SYNC_LAUNCHES
#ifdef NDEBUG
#define VOLCAST_CUDA_SYNC_LAUNCHES 0
#else
#define VOLCAST_CUDA_SYNC_LAUNCHES 1
#endif
#endif

#if VOLCAST_CUDA_SYNC_LAUNCHES
#define VOLCAST_CUDA_CHECK_LAUNCH(name)                                                      \
  do {                                                                                       \
    ::volcast::cuda::checkCuda(cudaGetLastError(), "launch of " name, __FILE__, __LINE__);   \
    ::volcast::cuda::checkCuda(cudaDeviceSynchronize(), "kernel " name, __FILE__, __LINE__); \
  } while (0)
#else
#define VOLCAST_CUDA_CHECK_LAUNCH(name) \
  ::volcast::cuda::checkCuda(cudaGetLastError(), "launch of " name, __FILE__, __LINE__)
#endif
