// The bricked volume on the GPU, host interface (no CUDA headers): a fixed-size brick pool (a 3D
// texture atlas, or linear memory for the strict path), the indirection table, uploads of bricks
// packed from host memory (pinned staging, their own stream, overlapped with rendering) and the
// render passes of core/brick_march.h with the rays' state kept on the device between passes.
// What to upload and which bricks each pass may read is decided on the host by
// accel::BrickScheduler; src/api/cuda_bricked_backend.cpp connects the two.
//
// Ordering: a pass waits for every upload issued before it; an upload waits for the pass it
// names (the last one that read the slots it overwrites). At most kTicketRing - 1 passes (and
// uploads) may be in flight; a ticket that is no longer in the ring is taken as finished.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/brick_layout.h"
#include "core/frame.h"
#include "cuda/cuda_renderer.h"

namespace volcast::cuda {

constexpr int kTicketRing = 8;

struct BrickPoolSpec {
  // The whole volume, x fastest, in host memory (a memory-mapped file is fine: only the bricks
  // that are uploaded are ever read). It must outlive the pool.
  const void* voxels = nullptr;
  VoxelKind type = VoxelKind::U8;
  float sampleScale = 1.0f;
  core::BrickLayout layout;
  uint32_t slots = 0;
  const float* constants = nullptr;  // per brick, copied
  // Texture: the atlas and the texture unit's filter. Strict: linear memory and DenseGrid's
  // float arithmetic (bit for bit the CPU reference's samples).
  SamplerPath sampler = SamplerPath::Texture;
  std::size_t stagingBytes = std::size_t(64) << 20;  // each of the two staging buffers
  int packThreads = 0;                               // 0: all hardware threads
  std::string what = "volume";
};

// Device bytes a pool takes: the slots, the indirection table, constants and request flags, the
// two device staging buffers (frame buffers, ray states and the TF are not included).
uint64_t brickPoolDeviceBytes(const core::BrickLayout& layout, VoxelKind type, uint32_t slots,
                              std::size_t stagingBytes);
uint64_t brickSlotBytes(const core::BrickLayout& layout, VoxelKind type);

struct BrickFrameTimes {
  double kernelMs = 0;       // the frame's pass kernels (CUDA events), summed
  double copyMs = 0;         // host-to-device copies of packed bricks (events, upload stream)
  double scatterMs = 0;      // writing them into their slots (events, upload stream)
  double packMs = 0;         // host time packing bricks into the pinned staging buffers
  double uploadCallMs = 0;   // host time inside upload() (packing, waits for free staging)
  double downloadMs = 0;     // the image
  uint64_t uploadBytes = 0;  // packed brick bytes copied this frame
  uint64_t uploadBricks = 0;
  uint64_t samples = 0;
  int passes = 0;
  double copyGBps() const { return copyMs > 0 ? double(uploadBytes) / (copyMs * 1e6) : 0.0; }
};

class BrickRenderer {
 public:
  explicit BrickRenderer(int device = 0);
  ~BrickRenderer();
  BrickRenderer(const BrickRenderer&) = delete;
  BrickRenderer& operator=(const BrickRenderer&) = delete;

  const DeviceInfo& device() const noexcept;

  // Allocates the pool (replacing any earlier one: nothing is resident afterwards). Checks the
  // free memory and the texture limits first; throws Error(Runtime) naming sizes when they do
  // not allow it.
  void setPool(const BrickPoolSpec& spec);
  bool hasPool() const noexcept;
  uint32_t slots() const noexcept;
  // Slots per atlas axis (texture path; 1 x 1 x slots for the strict path).
  core::Int3 slotGrid() const noexcept;

  // Starts a frame: the TF table, the optional work lists (core/worklist.h layout), the image
  // and ray-state buffers. The next pass starts every ray afresh.
  void beginFrame(const core::FrameParams& frame, const core::Vec4* table, int tableSize,
                  const WorklistInput* worklist);
  // pairs: count (brick, slot) pairs.
  void upload(uint64_t ticket, const uint32_t* pairs, std::size_t count, uint64_t afterPass);
  void launchPass(uint64_t ticket, const uint32_t* entries, std::size_t count);
  // Waits for the pass; returns the rays it left unfinished and, when there are any, the bricks
  // they wait for.
  uint64_t finishPass(uint64_t ticket, std::vector<uint32_t>* requested);
  // Waits for everything of the frame; rgba: width x height x 4 floats, or null to leave it.
  BrickFrameTimes endFrame(float* rgba);

  // A plain pinned host-to-device cudaMemcpy of `bytes`, the best of `repeats` (GB/s): the
  // ceiling the brick uploads are compared with.
  double pinnedCopyGBps(std::size_t bytes, int repeats);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volcast::cuda
