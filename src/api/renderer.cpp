// Renderer::create, the one factory: which renderer a backend and a GPU memory budget get.
#include "volcast/renderer.h"

#include "api/cpu_backend.h"
#include "api/cuda_device.h"
#include "volcast/cuda_interop.h"
#include "volcast/error.h"
#include "volcast/gpu_memory.h"

#if VOLCAST_WITH_CUDA
#include "api/cuda_budgeted_backend.h"
#include "api/cuda_pipeline_backend.h"
#include "cuda/cuda_renderer.h"
#include "cuda/stream_sync.h"
#endif

namespace volcast {

int cudaDeviceCount() noexcept {
#if VOLCAST_WITH_CUDA
  return cuda::deviceCount();
#else
  return 0;
#endif
}

bool cudaBackendBuilt() noexcept {
  return VOLCAST_WITH_CUDA != 0;
}

bool cudaDeviceAvailable() noexcept {
  return cudaDeviceCount() > 0;
}

void synchronizeCudaStream(std::uintptr_t stream) {
#if VOLCAST_WITH_CUDA
  cuda::synchronizeStream(stream);
#else
  (void)stream;
  throw Error(ErrorKind::Runtime, "CUDA stream: this build has no CUDA backend");
#endif
}

namespace {

// The CUDA renderer the options ask for: the budgeted one (in core or bricked) with a memory
// budget, else the streaming pipeline (one launch for --ess none, units otherwise).
std::unique_ptr<Renderer> createCuda(const GpuMemoryOptions* memory) {
#if VOLCAST_WITH_CUDA
  if (!cudaDeviceAvailable()) {
    throw Error(ErrorKind::Runtime, "--backend cuda: no CUDA device is present");
  }
  if (memory) return makeBudgetedCudaRenderer(*memory);
  return makeCudaPipelineRenderer();
#else
  (void)memory;
  throw Error(ErrorKind::Usage,
              "--backend cuda: this build has no CUDA backend (configure with VOLCAST_CUDA=ON)");
#endif
}

std::unique_ptr<Renderer> createFor(Backend backend, const GpuMemoryOptions* memory) {
  switch (backend) {
    case Backend::Cuda:
      return createCuda(memory);
    case Backend::Auto:
      if (cudaDeviceAvailable()) return createCuda(memory);
      return makeCpuRenderer();
    case Backend::Cpu:
      break;
  }
  return makeCpuRenderer();
}

}  // namespace

std::unique_ptr<Renderer> Renderer::create(Backend backend) {
  return createFor(backend, nullptr);
}

std::unique_ptr<Renderer> Renderer::create(Backend backend, const GpuMemoryOptions& memory) {
  memory.validate();
  return createFor(backend, &memory);
}

}  // namespace volcast
