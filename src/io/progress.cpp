#include "io/progress.h"

#include <unistd.h>

#include <algorithm>

namespace volcast::io {

Progress::Progress(std::string label, uint64_t total, std::FILE* out, bool terminal,
                   double delaySeconds)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      terminal_(terminal && out != nullptr),
      delay_(delaySeconds),
      start_(Clock::now()),
      lastDraw_(start_) {}

Progress Progress::forLoad(std::string label, uint64_t total, bool enabled) {
  return Progress(std::move(label), total, stderr, enabled && ::isatty(STDERR_FILENO) == 1);
}

Progress::Progress(Progress&& other) noexcept
    : label_(std::move(other.label_)),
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

Progress::~Progress() {
  finish();
}

void Progress::update(uint64_t done) {
  if (!terminal_ || finished_ || total_ == 0) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < delay_) return;
  if (drawn_ && std::chrono::duration<double>(now - lastDraw_).count() < 0.1) return;
  lastDraw_ = now;
  drawn_ = true;
  const double f = std::min(1.0, double(done) / double(total_));
  constexpr int kWidth = 30;
  const int filled = int(f * kWidth);
  std::string bar(std::size_t(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(out_, "\r%s [%s] %3d%%", label_.c_str(), bar.c_str(), int(f * 100));
  std::fflush(out_);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (drawn_) {
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
  }
}

}  // namespace volcast::io
