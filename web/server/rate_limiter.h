// A token bucket: a client may send `rate` messages per second on average and `burst` at once.
#pragma once

#include <chrono>

namespace volcast::web {

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  RateLimiter(double ratePerSecond, double burst, Clock::time_point now = Clock::now())
      : rate_(ratePerSecond), burst_(burst), tokens_(burst), last_(now) {}

  // True when a message arriving at `now` is within the budget (and spends one token).
  bool admit(Clock::time_point now = Clock::now());

 private:
  double rate_, burst_, tokens_;
  Clock::time_point last_;
};

}  // namespace volcast::web
