#include "volcast/renderer.h"

#include "api/cpu_backend.h"
#include "volcast/cuda_interop.h"
#include "volcast/error.h"

#if VOLCAST_WITH_CUDA
#include "api/cuda_backend.h"
#include "api/cuda_pipeline_backend.h"
#include "cuda/stream_sync.h"
#endif

namespace volcast {

bool cudaBackendBuilt() noexcept {
  return VOLCAST_WITH_CUDA != 0;
}

bool cudaDeviceAvailable() noexcept {
#if VOLCAST_WITH_CUDA
  return cudaDeviceCount() > 0;
#else
  return false;
#endif
}

void synchronizeCudaStream(std::uintptr_t stream) {
#if VOLCAST_WITH_CUDA
  cuda::synchronizeStream(stream);
#else
  (void)stream;
  throw Error(ErrorKind::Runtime, "CUDA stream: this build has no CUDA backend");
#endif
}

std::unique_ptr<Renderer> Renderer::create(Backend backend) {
  switch (backend) {
    case Backend::Cpu:
      return makeCpuRenderer();
    case Backend::Cuda:
#if VOLCAST_WITH_CUDA
      // The streaming pipeline (issue 6): one launch for --ess none, units otherwise.
      if (cudaDeviceAvailable()) return makeCudaPipelineRenderer();
      throw Error(ErrorKind::Runtime, "--backend cuda: no CUDA device is present");
#else
      throw Error(
          ErrorKind::Usage,
          "--backend cuda: this build has no CUDA backend (configure with VOLCAST_CUDA=ON)");
#endif
    case Backend::Auto:
      if (cudaDeviceAvailable()) return create(Backend::Cuda);
      return makeCpuRenderer();
  }
  return makeCpuRenderer();
}

}  // namespace volcast
