// The progress bar (include/volcast/progress.h).
#include "volcast/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace volcast {

namespace {

// "0:07", "12:34", "1:02:03".
std::string clockText(double seconds) {
  const long s = long(std::min(seconds, 359999.0));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

double delayFromEnvironment(double fallback) {
  const char* env = std::getenv("VOLCAST_PROGRESS_DELAY");
  if (!env) return fallback;
  char* end = nullptr;
  const double d = std::strtod(env, &end);
  return end != env && std::isfinite(d) && d >= 0 ? d : fallback;
}

}  // namespace

ProgressBar::ProgressBar(std::string label, uint64_t total, std::FILE* out, bool terminal,
                         double delaySeconds, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      out_(out),
      terminal_(terminal && out != nullptr),
      delay_(delaySeconds),
      start_(Clock::now()),
      lastDraw_(start_) {}

ProgressBar ProgressBar::onStderr(std::string label, uint64_t total, bool enabled,
                                  std::string unit) {
  return ProgressBar(std::move(label), total, stderr, enabled && ::isatty(STDERR_FILENO) == 1,
                     delayFromEnvironment(1.0), std::move(unit));
}

ProgressBar::ProgressBar(ProgressBar&& other) noexcept
    : label_(std::move(other.label_)),
      unit_(std::move(other.unit_)),
      total_(other.total_),
      out_(other.out_),
      terminal_(other.terminal_),
      delay_(other.delay_),
      start_(other.start_),
      lastDraw_(other.lastDraw_),
      drawn_(other.drawn_),
      finished_(other.finished_) {
  other.finished_ = true;  // the moved-from bar never draws or clears
}

ProgressBar::~ProgressBar() {
  finish();
}

std::string ProgressBar::line(uint64_t done, double elapsed) const {
  const double f = total_ ? std::min(1.0, double(done) / double(total_)) : 0.0;
  constexpr int kWidth = 30;
  std::string bar(std::size_t(f * kWidth), '#');
  bar.resize(kWidth, '.');
  char buf[160];
  if (unit_.empty()) {
    std::snprintf(buf, sizeof buf, "%3d%%", int(f * 100));
  } else {
    std::snprintf(buf, sizeof buf, "%llu/%llu %s", (unsigned long long)done,
                  (unsigned long long)total_, unit_.c_str());
  }
  std::string text = label_ + " [" + bar + "] " + buf;
  if (elapsed > 0 && done > 0) {
    const double rate = double(done) / elapsed;
    if (unit_.empty()) {
      std::snprintf(buf, sizeof buf, "  %.1f MB/s", rate / 1e6);
    } else {
      std::snprintf(buf, sizeof buf, "  %.3g %s/s", rate, unit_.c_str());
    }
    text += buf;
    if (done < total_) text += "  ETA " + clockText(double(total_ - done) / rate);
  }
  return text;
}

void ProgressBar::update(uint64_t done) {
  if (!terminal_ || finished_ || total_ == 0) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_) return;
  if (drawn_ && std::chrono::duration<double>(now - lastDraw_).count() < 0.1) return;
  lastDraw_ = now;
  drawn_ = true;
  // \033[K clears what a longer previous line left behind.
  std::fprintf(out_, "\r%s\033[K", line(done, elapsed).c_str());
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (drawn_) {
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
  }
}

}  // namespace volcast
