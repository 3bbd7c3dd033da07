// The GPU memory budget, and rendering volumes larger than it from bricks (out of core).
//
// A CUDA renderer made by Renderer::create(backend, GpuMemoryOptions) decides at setVolume:
// the volume stays in core (one 3D texture) when its voxels fit the budget and the free memory,
// else it is rendered from a bricked pool that fits the budget: bricks of B^3 voxels with an
// apron, only those a frame needs resident, least-recently-used replacement, uploads overlapped
// with rendering, and frames whose bricks exceed the pool rendered in several front-to-back
// passes with the same image (docs/out_of_core.md). residencyOf() says which was chosen and why.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "volcast/renderer.h"

namespace volcast {

enum class Residency { Auto, InCore, Bricked };

struct GpuMemoryOptions {
  // Bytes of GPU memory for the volume's voxels: the whole volume in core, or the brick pool
  // with its tables and staging buffers (frame buffers come on top). None: kDefaultFraction of
  // the device's free memory when the volume is set.
  std::optional<uint64_t> budgetBytes;
  // Auto: in core when the volume fits the budget (and the free memory), else bricked.
  Residency residency = Residency::Auto;
  int brickSize = 32;   // B: a power of two, 8..256
  bool strict = false;  // bricked: float trilinear from linear memory (the CPU's arithmetic)
  bool overlap = true;  // bricked: upload while rendering
  int threads = 0;      // bricked: host threads packing bricks and building plans (0 = all)

  static constexpr double kDefaultFraction = 0.8;
  // Throws Error(Usage) naming the field when a value is out of range.
  void validate() const;
};

// "auto" (none), or a byte count: "123456", "512M", "1.5G", "8GiB", "64k" (k/M/G/T are
// powers of 1024). Throws Error(Usage) naming the flag and the text when it is neither.
std::optional<uint64_t> parseGpuMemoryBudget(std::string_view text,
                                             std::string_view flag = "--gpu-memory-budget");
std::string formatBytes(uint64_t bytes);  // "1.5 GiB", "512.0 MiB", "740 B"

// What a renderer chose at setVolume.
struct ResidencyReport {
  bool bricked = false;
  std::string reason;  // why, in words
  uint64_t volumeBytes = 0;
  uint64_t budgetBytes = 0;  // the budget applied
  bool budgetFromFreeMemory = false;
  uint64_t freeBytes = 0;  // device memory free when the volume was set
  int brickSize = 0, apron = 0;
  uint32_t bricks = 0, slots = 0;
  uint64_t poolBytes = 0;        // slots, tables and staging on the device
  std::string describe() const;  // one line for the command line
};

// What the last frame of a bricked renderer did.
struct BrickedFrameReport {
  uint32_t needed = 0, cacheHits = 0, uploaded = 0, evicted = 0;
  int passes = 0, chunks = 0, cleanupPasses = 0;
  bool multiPass = false, stoppedEarly = false, apronGrown = false;
  double planMs = 0;        // which bricks the frame needs (host)
  double kernelMs = 0;      // the passes' kernels
  double copyMs = 0;        // host-to-device copies of packed bricks (upload stream)
  double scatterMs = 0;     // writing them into the atlas
  double packMs = 0;        // packing bricks out of the volume (host, pinned staging)
  double uploadCallMs = 0;  // host time issuing uploads (packing included)
  uint64_t uploadBytes = 0;
  double copyGBps() const { return copyMs > 0 ? double(uploadBytes) / (copyMs * 1e6) : 0.0; }
  std::string describe() const;
};

// Null for renderers not made with GpuMemoryOptions, or before setVolume.
const ResidencyReport* residencyOf(const Renderer& renderer) noexcept;
// Null unless the renderer renders from bricks and has rendered a frame.
const BrickedFrameReport* lastBrickedFrame(const Renderer& renderer) noexcept;

}  // namespace volcast
