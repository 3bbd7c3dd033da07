#include "cuda/cuda_check.h"

#include <string>

#include "volcast/error.h"

namespace volcast::cuda {

void throwCudaError(cudaError_t status, const char* expression, const char* file, int line) {
  // Clear a non-sticky error so the next call does not report this one again.
  (void)cudaGetLastError();
  throw Error(ErrorKind::Runtime, std::string("CUDA: ") + expression + " failed at " + file + ":" +
                                      std::to_string(line) + ": " + cudaGetErrorName(status) +
                                      " (" + cudaGetErrorString(status) + ")");
}

}  // namespace volcast::cuda
