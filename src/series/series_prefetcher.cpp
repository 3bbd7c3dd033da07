// The prefetch thread (volcast/series_prefetcher.h): one job at a time, two slots.
#include "volcast/series_prefetcher.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "model/stopwatch.h"

namespace volcast {

struct SeriesPrefetcher::State {
  enum class Job { Idle, Queued, Running };
  std::unique_ptr<StepSlot> slots[2];
  int64_t held[2] = {-1, -1};  // the step prepared in each slot (-1: none)
  int64_t failedStep[2] = {-1, -1};
  std::exception_ptr failure[2];  // why preparing failedStep failed (prefetch thread)
  int current = -1;               // the slot the caller holds
  Job job = Job::Idle;
  int jobSlot = 0;
  int64_t jobStep = -1;
  bool stop = false;
  PrefetchStats stats;
  mutable std::mutex mutex;
  std::condition_variable changed;
  std::thread worker;

  void run() {
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait(lock, [&] { return stop || job == Job::Queued; });
      if (stop) return;
      job = Job::Running;
      const int s = jobSlot;
      const int64_t step = jobStep;
      lock.unlock();
      const auto start = Clock::now();
      std::exception_ptr error;
      try {
        slots[s]->prepare(step);
      } catch (...) {
        error = std::current_exception();
      }
      const double ms = msSince(start);
      lock.lock();
      stats.prefetchMs += ms;
      held[s] = error ? -1 : step;
      failedStep[s] = error ? step : -1;
      failure[s] = error;
      job = Job::Idle;
      changed.notify_all();
    }
  }
};

SeriesPrefetcher::SeriesPrefetcher(std::unique_ptr<StepSlot> a, std::unique_ptr<StepSlot> b)
    : state_(std::make_unique<State>()) {
  state_->slots[0] = std::move(a);
  state_->slots[1] = std::move(b);
  state_->worker = std::thread([s = state_.get()] { s->run(); });
}

SeriesPrefetcher::~SeriesPrefetcher() {
  {
    const std::lock_guard lock(state_->mutex);
    state_->stop = true;
  }
  state_->changed.notify_all();
  state_->worker.join();
}

StepSlot& SeriesPrefetcher::acquire(int64_t step, std::optional<int64_t> next) {
  State& st = *state_;
  std::unique_lock lock(st.mutex);
  const auto start = Clock::now();
  // One job at a time: a step in flight (wanted or not) is waited for.
  st.changed.wait(lock, [&] { return st.job == State::Job::Idle; });
  const double waited = msSince(start);
  int s = st.held[0] == step ? 0 : st.held[1] == step ? 1 : -1;
  for (int k = 0; k < 2 && s < 0; ++k) {
    if (st.failedStep[k] == step && st.failure[k]) {
      const std::exception_ptr error = st.failure[k];
      st.failure[k] = nullptr;
      st.failedStep[k] = -1;
      std::rethrow_exception(error);
    }
  }
  if (s >= 0) {
    if (s != st.current) ++st.stats.hits;
  } else {
    s = st.current == 0 ? 1 : 0;  // never the slot the caller may still be using
    st.held[s] = -1;
    lock.unlock();
    const auto prepStart = Clock::now();
    st.slots[s]->prepare(step);  // throws to the caller; the slot then holds nothing
    const double ms = msSince(prepStart);
    lock.lock();
    st.held[s] = step;
    ++st.stats.misses;
    st.stats.inlineMs += ms;
  }
  st.stats.waitMs += waited;
  st.current = s;
  const int other = 1 - s;
  if (next && *next != step && st.held[other] != *next) {
    st.held[other] = -1;
    st.failure[other] = nullptr;
    st.failedStep[other] = -1;
    st.jobSlot = other;
    st.jobStep = *next;
    st.job = State::Job::Queued;
    st.changed.notify_all();
  }
  return *st.slots[s];
}

PrefetchStats SeriesPrefetcher::stats() const {
  const std::lock_guard lock(state_->mutex);
  return state_->stats;
}

}  // namespace volcast
