#include "model/signal_cleanup.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace volcast::detail {

namespace {

constexpr int kSlots = 64;
enum : int { kFree = 0, kWriting = 1, kReady = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
Slot gSlots[kSlots];
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removeTempFilesAndReraise(int sig) {
  for (Slot& s : gSlots) {
    if (s.state.load(std::memory_order_acquire) == kReady) ::unlink(s.path);
  }
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

void installHandlers() {
  for (const int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = removeTempFilesAndReraise;
    sigemptyset(&sa.sa_mask);
    for (const int other : kSignals)
      sigaddset(&sa.sa_mask, other);  // one cleanup at a time
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace

int registerTempFile(const char* path) noexcept {
  static std::once_flag once;
  std::call_once(once, installHandlers);
  if (std::strlen(path) >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (gSlots[i].state.compare_exchange_strong(expected, kWriting)) {
      std::strcpy(gSlots[i].path, path);
      gSlots[i].state.store(kReady, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void unregisterTempFile(int slot) noexcept {
  if (slot >= 0 && slot < kSlots) gSlots[slot].state.store(kFree, std::memory_order_release);
}

}  // namespace volcast::detail
