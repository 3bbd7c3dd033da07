// The prefetch thread (volcast/series_prefetcher.h): the next step is prepared on another thread
// while the caller holds the current one, a slot is never prepared while the caller holds it,
// a failure reaches the caller that asks for that step, and a step asked for out of order is
// prepared in line.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "volcast/series_prefetcher.h"

namespace volcast {
namespace {

struct Record {
  std::atomic<int> inUse{-1};  // the slot the test holds
  std::atomic<bool> overlap{false};
};

class FakeSlot final : public StepSlot {
 public:
  FakeSlot(int id, Record& r, int64_t failAt = -1) : id_(id), record_(r), failAt_(failAt) {}
  void prepare(int64_t t) override {
    if (record_.inUse == id_) record_.overlap = true;  // prepared while the caller held it
    thread = std::this_thread::get_id();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (t == failAt_) throw std::runtime_error("step " + std::to_string(t) + " is broken");
    step = t;
  }
  int64_t step = -1;
  std::thread::id thread;

 private:
  int id_;
  Record& record_;
  int64_t failAt_;
};

TEST(SeriesPrefetcher, TheNextStepIsPreparedOnItsOwnThread) {
  Record rec;
  auto a = std::make_unique<FakeSlot>(0, rec), b = std::make_unique<FakeSlot>(1, rec);
  FakeSlot *pa = a.get(), *pb = b.get();
  SeriesPrefetcher p(std::move(a), std::move(b));
  for (int64_t t = 0; t < 6; ++t) {
    auto& slot = static_cast<FakeSlot&>(
        p.acquire(t, t + 1 < 6 ? std::optional<int64_t>(t + 1) : std::nullopt));
    rec.inUse = &slot == pa ? 0 : 1;
    EXPECT_EQ(slot.step, t);
    if (t > 0) {
      EXPECT_NE(slot.thread, std::this_thread::get_id()) << "step " << t;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // "rendering" step t
  }
  rec.inUse = -1;
  EXPECT_FALSE(rec.overlap) << "a slot was prepared while the caller held it";
  const PrefetchStats s = p.stats();
  EXPECT_EQ(s.misses, 1);  // step 0
  EXPECT_EQ(s.hits, 5);
  EXPECT_GT(s.hiddenFraction(), 0.5);
  (void)pb;
}

TEST(SeriesPrefetcher, RepeatedAndOutOfOrderStepsAreServed) {
  Record rec;
  SeriesPrefetcher p(std::make_unique<FakeSlot>(0, rec), std::make_unique<FakeSlot>(1, rec));
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(3, 4)).step, 3);
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(3, 4)).step, 3);  // the same frame's step again
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(7, 8)).step, 7);  // not prefetched: in line
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(8)).step, 8);
  EXPECT_EQ(p.stats().misses, 2);
}

TEST(SeriesPrefetcher, AFailureReachesTheCallerOfThatStep) {
  Record rec;
  SeriesPrefetcher p(std::make_unique<FakeSlot>(0, rec, 1), std::make_unique<FakeSlot>(1, rec, 1));
  p.acquire(0, 1);  // step 1 fails on the prefetch thread
  try {
    p.acquire(1, 2);
    ADD_FAILURE() << "expected the prefetch thread's error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "step 1 is broken");
  }
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(2)).step, 2);  // and it goes on
  SeriesPrefetcher q(std::make_unique<FakeSlot>(0, rec, 5), std::make_unique<FakeSlot>(1, rec, 5));
  EXPECT_THROW(q.acquire(5), std::runtime_error);  // in line
}

}  // namespace
}  // namespace volcast
