// A progress bar on one updating line of a terminal: label, bar, percent, rate and ETA, e.g.
//   loading ct.nrrd [############..................]  40%  212 MB/s  ETA 0:03
//   animate [#####.........................]  12/72 frames  3.1 frames/s  ETA 0:19
// Drawn only when its stream is a terminal and only once the work has run longer than a delay
// (1 s), so quick work and redirected output stay quiet. The one bar of loads, conversions,
// benchmarks and movies; updated from one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace volcast {

class ProgressBar {
 public:
  using Clock = std::chrono::steady_clock;
  // out: where to draw; terminal: whether it is one (the bar is never drawn otherwise).
  // unit: what is counted ("frames", "steps"); empty counts bytes (shown as MB/s).
  ProgressBar(std::string label, uint64_t total, std::FILE* out, bool terminal,
              double delaySeconds = 1.0, std::string unit = "");
  // A bar on stderr, drawn when enabled and stderr is a terminal. VOLCAST_PROGRESS_DELAY
  // (seconds) overrides the delay (tests draw at once with 0).
  static ProgressBar onStderr(std::string label, uint64_t total, bool enabled,
                              std::string unit = "");
  ~ProgressBar();
  ProgressBar(ProgressBar&& other) noexcept;
  ProgressBar& operator=(ProgressBar&&) = delete;

  void update(uint64_t done);
  void finish();  // clears the bar's line (when one was drawn)
  bool drawn() const noexcept { return drawn_; }
  // The line update(done) would draw after `elapsed` seconds (without the leading \r).
  std::string line(uint64_t done, double elapsedSeconds) const;

 private:
  std::string label_, unit_;
  uint64_t total_;
  std::FILE* out_;
  bool terminal_;
  double delay_;
  Clock::time_point start_, lastDraw_;
  bool drawn_ = false, finished_ = false;
};

}  // namespace volcast
