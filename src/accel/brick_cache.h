// Which brick sits in which slot of the fixed-size brick pool, and which slot to give up next:
// least-recently-used replacement over the slots, O(1) per operation (an intrusive list ordered
// by last use; free slots sit at the cold end).
//
// "Use" is a stamp: the ticket of the render pass whose indirection table names the brick. The
// scheduler only evicts slots last used before a given stamp, so a slot that a pass still in
// flight reads is never overwritten by an upload.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace volcast::accel {

class BrickSlotCache {
 public:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;

  BrickSlotCache() = default;
  BrickSlotCache(uint32_t slots, uint32_t bricks);

  uint32_t slots() const noexcept { return uint32_t(slotBrick_.size()); }
  uint32_t bricks() const noexcept { return uint32_t(brickSlot_.size()); }
  uint32_t residentCount() const noexcept { return resident_; }
  uint32_t slotOf(uint32_t brick) const noexcept { return brickSlot_[brick]; }
  uint32_t brickIn(uint32_t slot) const noexcept { return slotBrick_[slot]; }
  uint64_t lastUse(uint32_t slot) const noexcept { return lastUse_[slot]; }

  // A resident brick was used at `stamp` (it becomes the most recently used).
  void touch(uint32_t brick, uint64_t stamp);

  struct Placement {
    uint32_t slot = kNone;
    uint32_t evicted = kNone;     // the brick that had the slot, or kNone for a free slot
    uint64_t evictedLastUse = 0;  // the stamp the slot was last used at (0: never)
  };
  // Makes a non-resident brick resident for use at `stamp`, in a free slot or else in the least
  // recently used slot whose last use is before `evictBefore`. None when every slot was used at
  // or after evictBefore (the pool is full of bricks still needed).
  std::optional<Placement> place(uint32_t brick, uint64_t stamp, uint64_t evictBefore);

  // Forgets every brick (the pool's contents became invalid).
  void clear();

  // Slots from least to most recently used (tests).
  std::vector<uint32_t> lruOrder() const;

 private:
  void unlink(uint32_t s);
  void pushBack(uint32_t s);

  std::vector<uint32_t> brickSlot_;  // per brick: its slot or kNone
  std::vector<uint32_t> slotBrick_;  // per slot: its brick or kNone
  std::vector<uint64_t> lastUse_;
  std::vector<uint32_t> prev_, next_;
  uint32_t head_ = kNone, tail_ = kNone;  // head: least recently used
  uint32_t resident_ = 0;
};

}  // namespace volcast::accel
