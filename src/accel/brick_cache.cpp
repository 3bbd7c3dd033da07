#include "accel/brick_cache.h"

#include <string>

#include "volcast/error.h"

namespace volcast::accel {

BrickSlotCache::BrickSlotCache(uint32_t slots, uint32_t bricks)
    : brickSlot_(bricks, kNone),
      slotBrick_(slots, kNone),
      lastUse_(slots, 0),
      prev_(slots, kNone),
      next_(slots, kNone) {
  if (slots == 0) throw Error(ErrorKind::Usage, "brick pool: at least one slot is needed");
  for (uint32_t s = 0; s < slots; ++s)
    pushBack(s);
}

void BrickSlotCache::unlink(uint32_t s) {
  const uint32_t p = prev_[s], n = next_[s];
  (p == kNone ? head_ : next_[p]) = n;
  (n == kNone ? tail_ : prev_[n]) = p;
  prev_[s] = next_[s] = kNone;
}

void BrickSlotCache::pushBack(uint32_t s) {
  prev_[s] = tail_;
  next_[s] = kNone;
  (tail_ == kNone ? head_ : next_[tail_]) = s;
  tail_ = s;
}

void BrickSlotCache::touch(uint32_t brick, uint64_t stamp) {
  const uint32_t s = brickSlot_[brick];
  if (s == kNone) {
    throw Error(ErrorKind::Runtime,
                "brick pool: touch of brick " + std::to_string(brick) + ", which is not resident");
  }
  if (stamp > lastUse_[s]) lastUse_[s] = stamp;
  if (s != tail_) {
    unlink(s);
    pushBack(s);
  }
}

std::optional<BrickSlotCache::Placement> BrickSlotCache::place(uint32_t brick, uint64_t stamp,
                                                               uint64_t evictBefore) {
  if (brickSlot_[brick] != kNone) {
    throw Error(ErrorKind::Runtime, "brick pool: brick " + std::to_string(brick) + " placed twice");
  }
  const uint32_t s = head_;
  // Free slots (never used, or freed by clear()) sit at the head with stamp 0.
  if (slotBrick_[s] != kNone && lastUse_[s] >= evictBefore) return std::nullopt;
  Placement p;
  p.slot = s;
  p.evicted = slotBrick_[s];
  p.evictedLastUse = lastUse_[s];
  if (p.evicted != kNone) {
    brickSlot_[p.evicted] = kNone;
  } else {
    ++resident_;
  }
  slotBrick_[s] = brick;
  brickSlot_[brick] = s;
  lastUse_[s] = stamp;
  unlink(s);
  pushBack(s);
  return p;
}

void BrickSlotCache::clear() {
  for (uint32_t s = 0; s < slots(); ++s) {
    if (slotBrick_[s] != kNone) brickSlot_[slotBrick_[s]] = kNone;
    slotBrick_[s] = kNone;
  }
  resident_ = 0;
  // Every slot is free now. lastUse stays: an upload into a slot still waits for the pass that
  // last read it.
  head_ = tail_ = kNone;
  for (uint32_t s = 0; s < slots(); ++s) {
    prev_[s] = next_[s] = kNone;
    pushBack(s);
  }
}

std::vector<uint32_t> BrickSlotCache::lruOrder() const {
  std::vector<uint32_t> out;
  for (uint32_t s = head_; s != kNone; s = next_[s])
    out.push_back(s);
  return out;
}

}  // namespace volcast::accel
