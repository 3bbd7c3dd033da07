// Prepares the next step of a series on its own thread while the caller uses the current one:
// reading a step and building what renders it (a renderer's octree) is hidden behind the
// rendering of the step before. What "prepare" means is the slot's: the CLI's slot reads the step
// (VolumeSeries::load) and gives it to its own renderer (setVolume). The GPU upload on its own
// stream is meant to become another slot, on top of the frame conductor.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>

namespace volcast {

// One prepared step. prepare() runs on the prefetch thread (or on the caller's, when the step
// asked for was not prefetched); it is never called while the caller holds this slot.
class StepSlot {
 public:
  virtual ~StepSlot() = default;
  virtual void prepare(int64_t step) = 0;
};

struct PrefetchStats {
  int hits = 0;           // steps acquired ready or in flight (prepared on the prefetch thread)
  int misses = 0;         // steps prepared on the caller's thread (the first, and out of order)
  double prefetchMs = 0;  // time the prefetch thread spent preparing
  double waitMs = 0;      // the caller's time waiting for the prefetch thread
  double inlineMs = 0;    // the caller's time preparing misses
  // The share of the prefetch thread's work the caller did not wait for (1: all hidden).
  double hiddenFraction() const noexcept {
    return prefetchMs > 0 ? std::max(0.0, 1.0 - waitMs / prefetchMs) : 1.0;
  }
};

class SeriesPrefetcher {
 public:
  // Two slots: the caller uses one while the other is prepared.
  SeriesPrefetcher(std::unique_ptr<StepSlot> a, std::unique_ptr<StepSlot> b);
  ~SeriesPrefetcher();  // waits for the step in flight, then stops the thread
  SeriesPrefetcher(const SeriesPrefetcher&) = delete;
  SeriesPrefetcher& operator=(const SeriesPrefetcher&) = delete;

  // The slot holding `step`, prepared: at once when it is, after waiting when the prefetch
  // thread is preparing it, else prepared here. Then `next` (when given and not `step`) starts
  // on the prefetch thread in the other slot. An exception from preparing `step` is rethrown
  // here (on either thread); one from preparing a step never acquired is dropped.
  StepSlot& acquire(int64_t step, std::optional<int64_t> next = std::nullopt);
  PrefetchStats stats() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace volcast
