// The brick pool's least-recently-used policy: free slots first, then the coldest slot; touches
// reorder; slots used at or after the protection stamp are never given up; clear() frees all.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "accel/brick_cache.h"
#include "volcast/error.h"

namespace volcast {
namespace {

using accel::BrickSlotCache;

TEST(OocLru, FreeSlotsFirstThenTheLeastRecentlyUsed) {
  BrickSlotCache c(3, 10);
  for (uint32_t b = 0; b < 3; ++b) {
    const auto p = c.place(b, 1 + b, 100);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->evicted, BrickSlotCache::kNone);
    EXPECT_EQ(p->evictedLastUse, 0u);
  }
  EXPECT_EQ(c.residentCount(), 3u);
  c.touch(0, 10);  // brick 0 becomes the most recent; brick 1 the coldest
  const auto p = c.place(7, 11, 100);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->evicted, 1u);
  EXPECT_EQ(p->evictedLastUse, 2u);
  EXPECT_EQ(c.slotOf(1), BrickSlotCache::kNone);
  EXPECT_EQ(c.slotOf(7), p->slot);
  EXPECT_EQ(c.brickIn(p->slot), 7u);
  const auto q = c.place(8, 12, 100);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->evicted, 2u);
  EXPECT_EQ(c.residentCount(), 3u);
}

TEST(OocLru, SlotsUsedAtOrAfterTheProtectionStampStay) {
  BrickSlotCache c(2, 8);
  ASSERT_TRUE(c.place(0, 5, 5));
  ASSERT_TRUE(c.place(1, 6, 5));
  EXPECT_FALSE(c.place(2, 7, 5));  // both slots used at >= 5
  EXPECT_EQ(c.slotOf(2), BrickSlotCache::kNone);
  const auto p = c.place(2, 7, 6);  // brick 0 (used at 5) may go
  ASSERT_TRUE(p);
  EXPECT_EQ(p->evicted, 0u);
  EXPECT_EQ(p->evictedLastUse, 5u);
}

TEST(OocLru, ClearFreesEverySlotButRemembersLastUse) {
  BrickSlotCache c(2, 4);
  ASSERT_TRUE(c.place(0, 3, 3));
  ASSERT_TRUE(c.place(1, 4, 3));
  c.clear();
  EXPECT_EQ(c.residentCount(), 0u);
  EXPECT_EQ(c.slotOf(0), BrickSlotCache::kNone);
  const auto p = c.place(2, 9, 1);  // free slots are taken whatever their stamp
  ASSERT_TRUE(p);
  EXPECT_EQ(p->evicted, BrickSlotCache::kNone);
  EXPECT_GE(p->evictedLastUse, 3u);  // an upload into it still waits for the last reader
}

TEST(OocLru, MisuseIsReported) {
  EXPECT_THROW(BrickSlotCache(0, 4), Error);
  BrickSlotCache c(2, 4);
  EXPECT_THROW(c.touch(1, 1), Error);
  ASSERT_TRUE(c.place(1, 1, 1));
  EXPECT_THROW((void)c.place(1, 2, 2), Error);
}

// Against a brute-force model: a list of (brick, lastUse) where the evicted slot is the one with
// the smallest lastUse (ties: earliest placed/touched), over random operations.
TEST(OocLru, MatchesABruteForceModelOverRandomOperations) {
  std::mt19937 rng(7);
  const uint32_t slots = 6, bricks = 20;
  BrickSlotCache c(slots, bricks);
  struct Entry {
    uint32_t brick;
    uint64_t lastUse;
    uint64_t order;  // when it became most recent
  };
  std::vector<Entry> model;
  uint64_t stamp = 0, order = 0;
  for (int step = 0; step < 4000; ++step) {
    ++stamp;
    const uint32_t b = rng() % bricks;
    const uint64_t protect = stamp - (rng() % 4);
    auto it =
        std::find_if(model.begin(), model.end(), [&](const Entry& e) { return e.brick == b; });
    if (it != model.end()) {
      c.touch(b, stamp);
      it->lastUse = stamp;
      it->order = ++order;
      continue;
    }
    const auto p = c.place(b, stamp, protect);
    if (model.size() < slots) {
      ASSERT_TRUE(p);
      EXPECT_EQ(p->evicted, BrickSlotCache::kNone);
      model.push_back({b, stamp, ++order});
      continue;
    }
    auto cold = std::min_element(model.begin(), model.end(),
                                 [](const Entry& a, const Entry& e) { return a.order < e.order; });
    if (cold->lastUse >= protect) {
      EXPECT_FALSE(p) << "step " << step;
      continue;
    }
    ASSERT_TRUE(p) << "step " << step;
    EXPECT_EQ(p->evicted, cold->brick) << "step " << step;
    *cold = Entry{b, stamp, ++order};
  }
  std::set<uint32_t> resident;
  for (uint32_t s = 0; s < slots; ++s)
    resident.insert(c.brickIn(s));
  std::set<uint32_t> want;
  for (const Entry& e : model)
    want.insert(e.brick);
  EXPECT_EQ(resident, want);
}

}  // namespace
}  // namespace volcast
