// How a frame of a bricked volume is rendered with a pool of P slots: passes over the image,
// each with an indirection table that names the bricks resident for it; rays keep their state
// between passes and suspend at a missing brick (core/brick_march.h). The choice, documented in
// docs/out_of_core.md:
//
//  * The frame's bricks fit (|needed| <= P): they are made resident (least-recently-used slots
//    of bricks this frame does not need are given up) and the frame is one pass. When some had
//    to be uploaded, a first pass runs with the bricks already resident while the upload is in
//    flight (rays that reach a missing brick suspend), and a second pass finishes the frame:
//    the upload overlaps rendering.
//  * They do not fit: several passes, front to back. The needed bricks, sorted by the
//    visibility key, are cut into chunks of P/2; pass i has chunk i resident and chunk i+1 is
//    packed and uploaded into the other half of the pool while pass i renders. Because the key
//    strictly increases along every ray, a ray never needs a brick of an earlier chunk again, so
//    every brick is uploaded once per frame and one slot would suffice. The frame stops early
//    when no ray is left unfinished (everything terminated).
//  * Clean-up (normally never taken): rays still unfinished after the planned passes name the
//    bricks they wait for; those are loaded (up to P) and another pass runs, until none is left.
//    Every such pass lets every ray that got its brick advance, so it ends.
//
// The target (BrickPassTarget) runs the passes: the CPU reference (cpu/brick_host_renderer.h) or
// the GPU (src/api/cuda_bricked_backend.cpp). Tickets number passes and uploads; a pass waits for
// every upload issued before it, an upload for the pass it names (the last one that read the
// slots it overwrites). At most two passes are in flight.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "accel/brick_cache.h"
#include "accel/brick_plan.h"

namespace volcast::accel {

struct BrickUpload {
  uint32_t brick;
  uint32_t slot;
};

struct PassOutcome {
  uint64_t unfinished = 0;          // rays that suspended
  std::vector<uint32_t> requested;  // the bricks they wait for (each once)
};

class BrickPassTarget {
 public:
  virtual ~BrickPassTarget() = default;
  // Packs the bricks and writes them into their slots, once pass `afterPass` (0: none) is done.
  virtual void upload(uint64_t ticket, std::span<const BrickUpload> bricks, uint64_t afterPass) = 0;
  // Runs one pass with this indirection table (one entry per brick), after every upload issued
  // so far. The first pass of a frame starts every ray afresh.
  virtual void launchPass(uint64_t ticket, std::span<const uint32_t> entries) = 0;
  // Waits for the pass; what was left.
  virtual PassOutcome finishPass(uint64_t ticket) = 0;
};

struct BrickSchedulerOptions {
  bool overlap = true;  // upload while rendering (the first pass of a frame, the chunk halves)
};

struct BrickFrameStats {
  uint32_t needed = 0;     // bricks the frame needs
  uint32_t cacheHits = 0;  // of those, already resident when first needed
  uint32_t uploaded = 0;   // bricks uploaded this frame (clean-up included)
  uint32_t evicted = 0;    // resident bricks given up this frame
  int passes = 0;
  int chunks = 0;  // 1 when the frame's bricks fit
  int cleanupPasses = 0;
  bool multiPass = false;     // the frame's bricks did not fit the pool
  bool stoppedEarly = false;  // every ray finished before the last chunk
};

class BrickScheduler {
 public:
  BrickScheduler() = default;
  BrickScheduler(uint32_t slots, uint32_t bricks, BrickSchedulerOptions options = {});

  // Renders one frame through the target (between the target's own begin/end of the frame).
  BrickFrameStats renderFrame(BrickPassTarget& target, const BrickNeeds& needs);

  const BrickSlotCache& cache() const noexcept { return cache_; }
  // The pool's contents were lost (reallocated): nothing is resident any more.
  void invalidate() { cache_.clear(); }

 private:
  void placeAll(std::span<const uint32_t> bricks, uint64_t stamp, uint64_t evictBefore,
                std::vector<BrickUpload>& uploads, uint64_t& waitPass, BrickFrameStats& stats,
                std::vector<uint8_t>* seen);
  void entriesFor(const BrickNeeds& needs, std::span<const uint32_t> resident);
  PassOutcome cleanup(BrickPassTarget& target, const BrickNeeds& needs, PassOutcome outcome,
                      BrickFrameStats& stats, std::vector<uint8_t>& seen);

  BrickSlotCache cache_;
  BrickSchedulerOptions options_;
  uint64_t passTicket_ = 0;
  uint64_t uploadTicket_ = 0;
  std::vector<uint32_t> entries_;
};

}  // namespace volcast::accel
