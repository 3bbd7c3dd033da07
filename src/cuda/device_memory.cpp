#include "cuda/device_memory.h"

#include <cuda_runtime.h>

#include <cstdio>

#include "cuda/cuda_check.h"
#include "volcast/error.h"

namespace volcast::cuda {

void deviceMemory(uint64_t* freeBytes, uint64_t* totalBytes) {
  size_t f = 0, t = 0;
  VOLCAST_CUDA_CHECK(cudaMemGetInfo(&f, &t));
  if (freeBytes) *freeBytes = f;
  if (totalBytes) *totalBytes = t;
}

std::string formatMiB(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", double(bytes) / (1024.0 * 1024.0));
  return buf;
}

void requireDeviceMemory(uint64_t bytesNeeded, uint64_t bytesFree, uint64_t bytesTotal,
                         const std::string& what, const std::string& deviceName) {
  if (bytesNeeded + kDeviceMemoryReserve <= bytesFree) return;
  throw Error(ErrorKind::Runtime, what + ": needs " + formatMiB(bytesNeeded) +
                                      " of GPU memory (plus " + formatMiB(kDeviceMemoryReserve) +
                                      " reserved for frames), but " + deviceName + " has " +
                                      formatMiB(bytesFree) + " free of " + formatMiB(bytesTotal) +
                                      " (volumes larger than GPU memory are not supported yet)");
}

}  // namespace volcast::cuda
