// A progress bar for slow loads: drawn on a terminal only, and only once a load has run for
// more than a delay (1 s), so quick loads and redirected output stay quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace volcast::io {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;
  // out: where to draw; terminal: whether it is one (the bar is never drawn otherwise).
  Progress(std::string label, uint64_t total, std::FILE* out, bool terminal,
           double delaySeconds = 1.0);
  // The bar for a load: stderr, drawn when enabled and stderr is a terminal.
  static Progress forLoad(std::string label, uint64_t total, bool enabled);
  ~Progress();
  Progress(Progress&& other) noexcept;
  Progress& operator=(Progress&&) = delete;

  void update(uint64_t done);
  void finish();  // clears the bar's line (when one was drawn)
  bool drawn() const noexcept { return drawn_; }

 private:
  std::string label_;
  uint64_t total_;
  std::FILE* out_;
  bool terminal_;
  double delay_;
  Clock::time_point start_, lastDraw_;
  bool drawn_ = false, finished_ = false;
};

}  // namespace volcast::io
