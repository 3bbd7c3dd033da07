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
  std::atomic<bool> overlap{false};  // a slot was prepared while the test rendered with it
};

class FakeSlot final : public StepSlot {
 public:
  FakeSlot(Record& r, int64_t failAt = -1) : record_(r), failAt_(failAt) {}
  void prepare(int64_t t) override {
    if (rendering) record_.overlap = true;
    thread = std::this_thread::get_id();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (t == failAt_) throw std::runtime_error("step " + std::to_string(t) + " is broken");
    step = t;
  }
  int64_t step = -1;
  std::thread::id thread;
  std::atomic<bool> rendering{false};  // set by the test while it uses the slot

 private:
  Record& record_;
  int64_t failAt_;
};

TEST(SeriesPrefetcher, TheNextStepIsPreparedOnItsOwnThread) {
  Record rec;
  SeriesPrefetcher p(std::make_unique<FakeSlot>(rec), std::make_unique<FakeSlot>(rec));
  for (int64_t t = 0; t < 6; ++t) {
    auto& slot = static_cast<FakeSlot&>(
        p.acquire(t, t + 1 < 6 ? std::optional<int64_t>(t + 1) : std::nullopt));
    slot.rendering = true;
    EXPECT_EQ(slot.step, t);
    if (t > 0) {
      EXPECT_NE(slot.thread, std::this_thread::get_id()) << "step " << t;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // "rendering" step t
    slot.rendering = false;
  }
  EXPECT_FALSE(rec.overlap) << "a slot was prepared while the caller held it";
  const PrefetchStats s = p.stats();
  EXPECT_EQ(s.misses, 1);  // step 0
  EXPECT_EQ(s.hits, 5);
  EXPECT_GE(s.prefetchMs, 5 * 5.0);  // five steps of 5 ms on the prefetch thread
}

TEST(SeriesPrefetcher, RepeatedAndOutOfOrderStepsAreServed) {
  Record rec;
  SeriesPrefetcher p(std::make_unique<FakeSlot>(rec), std::make_unique<FakeSlot>(rec));
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(3, 4)).step, 3);
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(3, 4)).step, 3);  // the same frame's step again
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(7, 8)).step, 7);  // not prefetched: in line
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(8)).step, 8);
  EXPECT_EQ(p.stats().misses, 2);
}

TEST(SeriesPrefetcher, AFailureReachesTheCallerOfThatStep) {
  Record rec;
  SeriesPrefetcher p(std::make_unique<FakeSlot>(rec, 1), std::make_unique<FakeSlot>(rec, 1));
  p.acquire(0, 1);  // step 1 fails on the prefetch thread
  try {
    p.acquire(1, 2);
    ADD_FAILURE() << "expected the prefetch thread's error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "step 1 is broken");
  }
  EXPECT_EQ(static_cast<FakeSlot&>(p.acquire(2)).step, 2);  // and it goes on
  SeriesPrefetcher q(std::make_unique<FakeSlot>(rec, 5), std::make_unique<FakeSlot>(rec, 5));
  EXPECT_THROW(q.acquire(5), std::runtime_error);  // in line
}

}  // namespace
}  // namespace volcast
