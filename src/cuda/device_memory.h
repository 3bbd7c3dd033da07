// The device's memory as the CUDA renderers check it before they allocate: what is free, the
// reserve kept for frames, the check and its message. Free of CUDA headers.
#pragma once

#include <cstdint>
#include <string>

namespace volcast::cuda {

constexpr uint64_t kDeviceMemoryReserve = 256ull << 20;  // frame buffers, work lists, the TF

// Free and total memory of the current device, in bytes.
void deviceMemory(uint64_t* freeBytes, uint64_t* totalBytes);

// Throws Error(Runtime) when `bytesNeeded` (plus a reserve for frame buffers) does not fit in
// `bytesFree`; the message names what, both sizes and the device. Pure: testable without a GPU.
void requireDeviceMemory(uint64_t bytesNeeded, uint64_t bytesFree, uint64_t bytesTotal,
                         const std::string& what, const std::string& deviceName);

// "12.5 MiB": the sizes in the messages.
std::string formatMiB(uint64_t bytes);

}  // namespace volcast::cuda
