// Recycled pixel storage for Image. A renderer returns a new Image every frame, and an
// allocation above glibc's mmap threshold is fresh pages that the kernel zeroes on first touch
// (2048^2: 16 k page faults a frame, bench/cpu/NOTES.md, 18). Blocks of 1 MiB or more go back
// to a small cache when an Image dies and are handed out again for the same size; at most
// kKept blocks are held (a few frames' worth), the rest are freed.
#include <array>
#include <cstddef>
#include <mutex>
#include <new>
#include <utility>

#include "volcast/image.h"

namespace volcast::detail {

namespace {

constexpr std::size_t kMinBytes = std::size_t(1) << 20;
constexpr int kKept = 4;

struct Block {
  void* p = nullptr;
  std::size_t bytes = 0;
};

struct Cache {
  std::mutex mutex;
  std::array<Block, kKept> blocks;
};

Cache& cache() {
  static auto* c = new Cache;  // never destroyed: Images may die during static destruction
  return *c;
}

}  // namespace

void* allocateImageBytes(std::size_t bytes) {
  if (bytes >= kMinBytes) {
    Cache& c = cache();
    std::lock_guard lock(c.mutex);
    for (Block& b : c.blocks) {
      if (b.p && b.bytes == bytes) return std::exchange(b.p, nullptr);
    }
  }
  return ::operator new(bytes);
}

void releaseImageBytes(void* p, std::size_t bytes) noexcept {
  if (p && bytes >= kMinBytes) {
    Cache& c = cache();
    std::lock_guard lock(c.mutex);
    for (Block& b : c.blocks) {
      if (!b.p) {
        b = Block{p, bytes};
        return;
      }
    }
  }
  ::operator delete(p);
}

}  // namespace volcast::detail
