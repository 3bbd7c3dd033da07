#include "accel/brick_scheduler.h"

#include <algorithm>
#include <string>

#include "volcast/error.h"

namespace volcast::accel {

BrickScheduler::BrickScheduler(uint32_t slots, uint32_t bricks, BrickSchedulerOptions options)
    : cache_(slots, bricks), options_(options) {}

void BrickScheduler::placeAll(std::span<const uint32_t> bricks, uint64_t stamp,
                              uint64_t evictBefore, std::vector<BrickUpload>& uploads,
                              uint64_t& waitPass, BrickFrameStats& stats,
                              std::vector<uint8_t>* seen) {
  for (const uint32_t b : bricks) {
    const bool first = seen && !(*seen)[b];
    if (seen) (*seen)[b] = 1;
    if (cache_.slotOf(b) != BrickSlotCache::kNone) {
      if (first) ++stats.cacheHits;
      cache_.touch(b, stamp);
      continue;
    }
    const auto p = cache_.place(b, stamp, evictBefore);
    if (!p) {
      throw Error(ErrorKind::Runtime, "brick pool: no slot left for brick " + std::to_string(b) +
                                          " (" + std::to_string(cache_.slots()) +
                                          " slots, all needed by passes in flight)");
    }
    uploads.push_back({b, p->slot});
    ++stats.uploaded;
    if (p->evicted != BrickSlotCache::kNone) ++stats.evicted;
    waitPass = std::max(waitPass, p->evictedLastUse);
  }
}

void BrickScheduler::entriesFor(const BrickNeeds& needs, std::span<const uint32_t> resident) {
  entries_ = needs.baseEntries;
  for (const uint32_t b : resident)
    entries_[b] = cache_.slotOf(b);
}

BrickFrameStats BrickScheduler::renderFrame(BrickPassTarget& target, const BrickNeeds& needs) {
  const std::vector<uint32_t>& n = needs.needed;
  if (needs.baseEntries.size() != cache_.bricks()) {
    throw Error(ErrorKind::Runtime, "brick scheduler: the frame's table has " +
                                        std::to_string(needs.baseEntries.size()) + " entries for " +
                                        std::to_string(cache_.bricks()) + " bricks");
  }
  BrickFrameStats st;
  st.needed = uint32_t(n.size());
  std::vector<uint8_t> seen(cache_.bricks(), 0);
  const uint32_t slots = cache_.slots();
  std::vector<BrickUpload> uploads;
  uint64_t wait = 0;
  PassOutcome outcome;

  if (n.size() <= slots) {
    st.chunks = 1;
    std::vector<uint32_t> hits;
    size_t misses = 0;
    for (const uint32_t b : n) {
      if (cache_.slotOf(b) != BrickSlotCache::kNone) {
        hits.push_back(b);
      } else {
        ++misses;
      }
    }
    const uint64_t frameFirst = passTicket_ + 1;
    if (misses > 0 && options_.overlap && !hits.empty()) {
      // Render with what is resident while the rest is uploaded.
      const uint64_t p0 = ++passTicket_;
      for (const uint32_t b : hits)
        cache_.touch(b, p0);
      entriesFor(needs, hits);
      target.launchPass(p0, entries_);
      ++st.passes;
    }
    const uint64_t p = ++passTicket_;
    placeAll(n, p, frameFirst, uploads, wait, st, &seen);
    if (!uploads.empty()) target.upload(++uploadTicket_, uploads, wait);
    entriesFor(needs, n);
    target.launchPass(p, entries_);
    ++st.passes;
    outcome = target.finishPass(p);
  } else {
    st.multiPass = true;
    const bool overlap = options_.overlap && slots >= 2;
    const size_t chunk = overlap ? slots / 2 : slots;
    st.chunks = int((n.size() + chunk - 1) / chunk);
    uint64_t prev = 0;
    bool prevFinished = true;
    for (size_t c0 = 0; c0 < n.size(); c0 += chunk) {
      const std::span<const uint32_t> c(n.data() + c0, std::min(chunk, n.size() - c0));
      const uint64_t p = ++passTicket_;
      // With overlap the pass in flight keeps its slots; chunk i - 2's are given up.
      const uint64_t evictBefore = overlap && prev ? prev : p;
      uploads.clear();
      wait = 0;
      placeAll(c, p, evictBefore, uploads, wait, st, &seen);
      if (!uploads.empty()) target.upload(++uploadTicket_, uploads, wait);
      if (!prevFinished) {
        outcome = target.finishPass(prev);
        prevFinished = true;
        if (outcome.unfinished == 0) {
          st.stoppedEarly = true;
          break;
        }
      }
      entriesFor(needs, c);
      target.launchPass(p, entries_);
      ++st.passes;
      prev = p;
      prevFinished = false;
      if (!overlap) {
        outcome = target.finishPass(p);
        prevFinished = true;
        if (outcome.unfinished == 0) {
          st.stoppedEarly = c0 + chunk < n.size();
          break;
        }
      }
    }
    if (!prevFinished) outcome = target.finishPass(prev);
  }
  cleanup(target, needs, std::move(outcome), st, seen);
  return st;
}

PassOutcome BrickScheduler::cleanup(BrickPassTarget& target, const BrickNeeds& needs,
                                    PassOutcome outcome, BrickFrameStats& st,
                                    std::vector<uint8_t>& seen) {
  const uint64_t limit = 64 + 4 * uint64_t(cache_.bricks());
  std::vector<BrickUpload> uploads;
  std::vector<uint32_t> resident;
  while (outcome.unfinished > 0) {
    if (outcome.requested.empty()) {
      throw Error(ErrorKind::Runtime, "brick scheduler: " + std::to_string(outcome.unfinished) +
                                          " rays are unfinished but name no brick");
    }
    if (uint64_t(st.cleanupPasses) >= limit) {
      throw Error(ErrorKind::Runtime, "brick scheduler: no progress after " +
                                          std::to_string(st.cleanupPasses) + " clean-up passes");
    }
    std::vector<uint32_t> r = std::move(outcome.requested);
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    if (r.size() > cache_.slots()) r.resize(cache_.slots());
    const uint64_t p = ++passTicket_;
    uploads.clear();
    uint64_t wait = 0;
    placeAll(r, p, p, uploads, wait, st, &seen);
    if (!uploads.empty()) target.upload(++uploadTicket_, uploads, wait);
    // Nothing else is in flight: every resident brick may be named.
    resident.clear();
    for (uint32_t s = 0; s < cache_.slots(); ++s) {
      const uint32_t b = cache_.brickIn(s);
      if (b != BrickSlotCache::kNone) resident.push_back(b);
    }
    for (const uint32_t b : resident)
      cache_.touch(b, p);
    entriesFor(needs, resident);
    target.launchPass(p, entries_);
    ++st.passes;
    ++st.cleanupPasses;
    outcome = target.finishPass(p);
  }
  return outcome;
}

}  // namespace volcast::accel
