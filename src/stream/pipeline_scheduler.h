// The producer side of the streaming pipeline, free of CUDA (the CPU tests drive it with the
// real stage-1 builder): persistent worker threads take unit numbers in order, each waits for a
// free slot of the ring, fills it (stage 1) and hands it to the consumer; the consumer (the
// thread that called run) takes filled slots in the order they complete, queues their copy and
// launch, and returns the slot to the ring at once. Before a worker writes a slot again it calls
// waitSlot(slot), which blocks until the device has finished reading it (a CUDA event), so the
// consumer never blocks on the device and the CPU builds unit i+1 while the GPU renders unit i.
//
// Units are independent (disjoint tiles), so they may be consumed in any order.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace volcast::stream {

class UnitScheduler {
 public:
  // build(worker, unit, slot): fill ring slot `slot` with unit `unit` (worker thread).
  using BuildFn = std::function<void(int worker, int unit, int slot)>;
  // waitSlot(slot): block until the device no longer reads the slot (worker thread).
  using WaitSlotFn = std::function<void(int slot)>;
  // consume(unit, slot): queue the unit's copy and launch (the calling thread).
  using ConsumeFn = std::function<void(int unit, int slot)>;

  explicit UnitScheduler(int workers) {
    for (int w = 0; w < std::max(1, workers); ++w)
      threads_.emplace_back([this, w] { workerLoop(w); });
  }
  UnitScheduler(const UnitScheduler&) = delete;
  UnitScheduler& operator=(const UnitScheduler&) = delete;
  ~UnitScheduler() {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_)
      t.join();
  }

  int workers() const noexcept { return int(threads_.size()); }

  // Runs one frame of `units` units through `slots` ring slots (>= 1). Returns when every unit
  // was consumed and every worker is idle again; rethrows the first exception a build or the
  // consumer threw (the remaining units are then abandoned).
  void run(int units, int slots, const BuildFn& build, const WaitSlotFn& waitSlot,
           const ConsumeFn& consume) {
    if (units <= 0) return;
    {
      std::lock_guard<std::mutex> lock(m_);
      build_ = &build;
      waitSlot_ = &waitSlot;
      units_ = units;
      nextUnit_ = 0;
      free_.clear();
      for (int s = 0; s < std::max(1, slots); ++s)
        free_.push_back(s);
      ready_.clear();
      error_ = nullptr;
      abort_ = false;
      busy_ = int(threads_.size());
      ++generation_;
    }
    wake_.notify_all();

    std::exception_ptr consumerError;
    for (int done = 0; done < units; ++done) {
      std::pair<int, int> item;
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [&] { return !ready_.empty() || abort_; });
        if (abort_) break;
        item = ready_.front();
        ready_.pop_front();
      }
      try {
        consume(item.first, item.second);
      } catch (...) {
        consumerError = std::current_exception();
        std::lock_guard<std::mutex> lock(m_);
        abort_ = true;
      }
      {
        std::lock_guard<std::mutex> lock(m_);
        free_.push_back(item.second);
      }
      cv_.notify_all();
      if (consumerError) break;
    }
    // Wait for every worker to leave the frame (they reference build and waitSlot).
    {
      std::unique_lock<std::mutex> lock(m_);
      if (consumerError) abort_ = true;
      cv_.notify_all();
      idle_.wait(lock, [&] { return busy_ == 0; });
      build_ = nullptr;
      waitSlot_ = nullptr;
    }
    if (consumerError) std::rethrow_exception(consumerError);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void workerLoop(int w) {
    unsigned seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
        if (quit_) return;
        seen = generation_;
      }
      for (;;) {
        int unit = -1, slot = -1;
        {
          std::unique_lock<std::mutex> lock(m_);
          if (abort_ || nextUnit_ >= units_) break;
          unit = nextUnit_++;
          cv_.wait(lock, [&] { return !free_.empty() || abort_; });
          if (abort_) break;
          slot = free_.front();
          free_.pop_front();
        }
        try {
          (*waitSlot_)(slot);
          (*build_)(w, unit, slot);
        } catch (...) {
          std::lock_guard<std::mutex> lock(m_);
          if (!error_) error_ = std::current_exception();
          abort_ = true;
          cv_.notify_all();
          break;
        }
        {
          std::lock_guard<std::mutex> lock(m_);
          ready_.emplace_back(unit, slot);
        }
        cv_.notify_all();
      }
      {
        std::lock_guard<std::mutex> lock(m_);
        --busy_;
      }
      idle_.notify_all();
    }
  }

  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable wake_, cv_, idle_;
  bool quit_ = false;
  unsigned generation_ = 0;
  const BuildFn* build_ = nullptr;
  const WaitSlotFn* waitSlot_ = nullptr;
  int units_ = 0, nextUnit_ = 0, busy_ = 0;
  std::deque<int> free_;
  std::deque<std::pair<int, int>> ready_;  // (unit, slot)
  std::exception_ptr error_;
  bool abort_ = false;
};

}  // namespace volcast::stream
