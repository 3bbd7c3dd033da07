#include "io/mapping_guard.h"

#include <limits.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

#include "volcast/error.h"
#include "volcast/mapped_volume.h"

namespace volcast {

namespace io {

namespace {

constexpr int kSlots = 16;
enum : int { kFree = 0, kSetting = 1, kActive = 2 };

struct Guarded {
  std::atomic<int> state{kFree};
  std::atomic<bool> faulted{false};
  uintptr_t base = 0;
  std::size_t size = 0;
  char path[PATH_MAX];
};
Guarded gSlots[kSlots];
struct sigaction gPrevious {};
uintptr_t gPageSize = 4096;  // read once at install: sysconf is no call for a signal handler

extern "C" void onSigbus(int sig, siginfo_t* info, void* context) {
  const auto addr = reinterpret_cast<uintptr_t>(info->si_addr);
  for (Guarded& g : gSlots) {
    if (g.state.load(std::memory_order_acquire) != kActive) continue;
    if (addr < g.base || addr >= g.base + g.size) continue;
    const uintptr_t from = addr & ~(gPageSize - 1);
    // The rest of the mapping reads as zeros from now on: one fault per mapping, not per page.
    // (mmap is a plain system call on Linux, safe here though POSIX does not list it.)
    void* p = ::mmap(reinterpret_cast<void*>(from), g.base + g.size - from, PROT_READ,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
    if (p != MAP_FAILED) {
      g.faulted.store(true, std::memory_order_release);
      return;  // the faulting read runs again, on zeros
    }
  }
  // Not ours: as if this handler had never been installed.
  if (gPrevious.sa_flags & SA_SIGINFO) {
    gPrevious.sa_sigaction(sig, info, context);
    return;
  }
  if (gPrevious.sa_handler != SIG_DFL && gPrevious.sa_handler != SIG_IGN) {
    gPrevious.sa_handler(sig);
    return;
  }
  ::signal(sig, SIG_DFL);  // the instruction faults again and the default action ends it
}

void install() {
  gPageSize = uintptr_t(::sysconf(_SC_PAGESIZE));
  struct sigaction sa {};
  sa.sa_sigaction = onSigbus;
  sa.sa_flags = SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGBUS, &sa, &gPrevious);
}

}  // namespace

int guardMapping(const void* base, std::size_t size, const std::string& path) {
  static std::once_flag once;
  std::call_once(once, install);
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!gSlots[i].state.compare_exchange_strong(expected, kSetting)) continue;
    Guarded& g = gSlots[i];
    g.base = reinterpret_cast<uintptr_t>(base);
    g.size = size;
    g.faulted.store(false);
    std::snprintf(g.path, sizeof g.path, "%s", path.c_str());
    g.state.store(kActive, std::memory_order_release);
    return i;
  }
  return -1;
}

void unguardMapping(int slot) noexcept {
  if (slot >= 0 && slot < kSlots) gSlots[slot].state.store(kFree, std::memory_order_release);
}

}  // namespace io

void checkMappedFilesIntact() {
  for (const io::Guarded& g : io::gSlots) {
    if (g.state.load(std::memory_order_acquire) != io::kActive || !g.faulted.load()) continue;
    struct stat st {};
    const std::string now =
        ::stat(g.path, &st) == 0 ? std::to_string(st.st_size) + " bytes" : "no file";
    throwBadInput(g.path, "file size", std::to_string(g.size) + " bytes (as mapped)",
                  now + ": the file shrank while being read (--mmap); no image was written");
  }
}

}  // namespace volcast
