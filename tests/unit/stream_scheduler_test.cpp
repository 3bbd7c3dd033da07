// The pipeline's producer side (src/stream/pipeline_scheduler.h) with the real stage-1 builder:
// workers fill units into a ring of slots; an asynchronous "device" thread reads each slot some
// time after the consumer queued it (like a cudaMemcpyAsync) and marks it read (like the slot's
// event). If the ring ever handed a slot to a worker before the device had read it, the
// gathered lists would differ from a whole-frame build: they must be equal bit for bit, for unit
// sizes of 1, 3, a size that does not divide the tile count, and every tile.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "accel/worklist_builder.h"
#include "model/frame_setup.h"
#include "stream/pipeline_plan.h"
#include "stream/pipeline_scheduler.h"
#include "stream_test_scene.h"
#include "test_seed.h"
#include "volcast_testing/procedural.h"

namespace volcast::stream {
namespace {

struct TestSlot {
  std::vector<uint32_t> begin;
  std::vector<core::RaySegment> segments;
  int unit = -1;
  bool inFlight = false;  // queued for the device and not read yet
};

// Reads queued slots after a random delay, in queue order, into the frame's gathered lists.
class FakeCopyEngine {
 public:
  FakeCopyEngine(std::vector<TestSlot>& slots, uint32_t seed)
      : slots_(slots), rng_(seed), thread_([this] { loop(); }) {}
  ~FakeCopyEngine() {
    {
      std::lock_guard<std::mutex> l(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void queue(int slot) {
    std::lock_guard<std::mutex> l(m_);
    slots_[size_t(slot)].inFlight = true;
    q_.push_back(slot);
    cv_.notify_all();
  }
  void waitRead(int slot) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return !slots_[size_t(slot)].inFlight; });
  }
  bool inFlight(int slot) {
    std::lock_guard<std::mutex> l(m_);
    return slots_[size_t(slot)].inFlight;
  }
  void drain() {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return q_.empty() && !busy_; });
  }
  // unit -> (per-region lists) as read by the device
  std::vector<std::vector<std::vector<core::RaySegment>>> perUnit;

 private:
  void loop() {
    for (;;) {
      int s;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [&] { return quit_ || !q_.empty(); });
        if (quit_ && q_.empty()) return;
        s = q_.front();
        q_.pop_front();
        busy_ = true;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(rng_() % 300));
      TestSlot& sl = slots_[size_t(s)];
      std::vector<std::vector<core::RaySegment>> lists;
      for (size_t r = 0; r + 1 < sl.begin.size(); ++r) {
        lists.emplace_back(sl.segments.begin() + sl.begin[r],
                           sl.segments.begin() + sl.begin[r + 1]);
      }
      {
        std::lock_guard<std::mutex> l(m_);
        if (perUnit.size() <= size_t(sl.unit)) perUnit.resize(size_t(sl.unit) + 1);
        perUnit[size_t(sl.unit)] = std::move(lists);
        sl.inFlight = false;
        busy_ = false;
      }
      cv_.notify_all();
    }
  }
  std::vector<TestSlot>& slots_;
  std::mt19937 rng_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<int> q_;
  bool quit_ = false, busy_ = false;
  std::thread thread_;
};

using Scene = StreamScene;

void runAndCompare(const Scene& s, int unitTiles, int workers, int slotCount, EssMode mode,
                   uint32_t seed) {
  const core::TileGeometry& g = s.frame.tiles;
  const int tiles = g.tileCount(), rpt = g.regionsPerTile();
  accel::WorklistBuildOptions wo;
  wo.mode = mode;
  wo.threads = 1;
  accel::Worklist whole;
  accel::WorklistBuilder(s.tree).build(s.frame, s.ranges, 0, tiles, wo, whole);

  std::vector<TestSlot> slots(static_cast<size_t>(slotCount));
  std::vector<std::unique_ptr<accel::WorklistBuilder>> builders;
  std::vector<accel::Worklist> lists(static_cast<size_t>(workers));
  for (int w = 0; w < workers; ++w)
    builders.push_back(std::make_unique<accel::WorklistBuilder>(s.tree));
  FakeCopyEngine engine(slots, seed);
  UnitScheduler sched(workers);
  const int units = unitCount(tiles, unitTiles);
  std::vector<int> consumed(size_t(units), 0);
  std::mutex checkMutex;
  int writesWhileInFlight = 0;

  for (int frame = 0; frame < 2; ++frame) {  // the scheduler is reused across frames
    std::fill(consumed.begin(), consumed.end(), 0);
    engine.perUnit.clear();
    sched.run(
        units, slotCount,
        [&](int w, int u, int slot) {
          TestSlot& sl = slots[size_t(slot)];
          if (engine.inFlight(slot)) {
            std::lock_guard<std::mutex> l(checkMutex);
            ++writesWhileInFlight;
          }
          const UnitRange r = unitRange(u, tiles, unitTiles);
          builders[size_t(w)]->build(s.frame, s.ranges, r.tileBegin, r.tileEnd, wo,
                                     lists[size_t(w)]);
          sl.begin = lists[size_t(w)].regionBegin;
          sl.segments = lists[size_t(w)].segments;
          sl.unit = u;
        },
        [&](int slot) { engine.waitRead(slot); },
        [&](int u, int slot) {
          ++consumed[size_t(u)];
          engine.queue(slot);
        });
    engine.drain();
    for (int u = 0; u < units; ++u)
      ASSERT_EQ(consumed[size_t(u)], 1) << "unit " << u;
    ASSERT_EQ(writesWhileInFlight, 0) << "a slot was rewritten before the device read it";
    // Gathered, unit by unit, the lists are the whole frame's.
    ASSERT_EQ(engine.perUnit.size(), size_t(units));
    int region = 0;
    for (int u = 0; u < units; ++u) {
      const UnitRange r = unitRange(u, tiles, unitTiles);
      ASSERT_EQ(engine.perUnit[size_t(u)].size(), size_t(r.tiles() * rpt)) << "unit " << u;
      for (const auto& l : engine.perUnit[size_t(u)]) {
        const uint32_t b = whole.regionBegin[size_t(region)],
                       e = whole.regionBegin[size_t(region) + 1];
        ASSERT_EQ(l.size(), size_t(e - b)) << "region " << region << " unit " << u;
        if (!l.empty()) {
          ASSERT_EQ(std::memcmp(l.data(), whole.segments.data() + b, l.size() * sizeof l[0]), 0)
              << "region " << region;
        }
        ++region;
      }
    }
    EXPECT_EQ(region, tiles * rpt);
  }
}

TEST(StreamScheduler, GatheredUnitsEqualTheWholeFrameForEveryUnitSize) {
  const uint32_t seed = volcast::testing::testSeed();
  const Scene s(83, 61, seed);  // odd size: 3 x 16 tiles of 32 x 4, the last ones clipped
  const int tiles = s.frame.tiles.tileCount();
  for (int n : {1, 3, 7, tiles}) {
    SCOPED_TRACE("unit tiles " + std::to_string(n) + " seed " + std::to_string(seed));
    ASSERT_NE(tiles % 7, 0) << "7 must not divide the tile count for this test";
    runAndCompare(s, n, 3, 2, EssMode::Conservative, seed);
    runAndCompare(s, n, 2, 5, EssMode::Corners, seed + 1);
  }
}

TEST(StreamScheduler, OneSlotManyWorkersAndOneByOneImage) {
  const uint32_t seed = volcast::testing::testSeed();
  const Scene s(64, 40, seed);
  runAndCompare(s, 2, 6, 1, EssMode::Conservative, seed);  // workers wait for the only slot
  const Scene tiny(1, 1, seed);
  runAndCompare(tiny, 1, 2, 2, EssMode::Conservative, seed);
}

TEST(StreamScheduler, AFailingBuildIsRethrownAndTheSchedulerStaysUsable) {
  UnitScheduler sched(4);
  std::atomic<int> built{0};
  auto build = [&](int, int u, int) {
    if (u == 5) throw std::runtime_error("unit 5 failed");
    ++built;
  };
  EXPECT_THROW(sched.run(
                   40, 3, build, [](int) {}, [](int, int) {}),
               std::runtime_error);
  // A consumer failure too.
  EXPECT_THROW(sched.run(
                   10, 2, [](int, int, int) {}, [](int) {},
                   [](int u, int) {
                     if (u == 3) throw std::logic_error("consumer failed");
                   }),
               std::logic_error);
  // And then a clean frame: every unit exactly once.
  std::vector<int> seen(100, 0);
  std::mutex m;
  sched.run(
      100, 4, [](int, int, int) {}, [](int) {},
      [&](int u, int) {
        std::lock_guard<std::mutex> l(m);
        ++seen[size_t(u)];
      });
  for (int c : seen)
    EXPECT_EQ(c, 1);
  sched.run(
      0, 4, [](int, int, int) {}, [](int) {}, [](int, int) {});  // nothing to do
}

}  // namespace
}  // namespace volcast::stream
