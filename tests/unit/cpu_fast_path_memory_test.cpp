// The fast path renders frame after frame without the process growing (a server renders
// millions): an arena per frame once grew `volcast serve` by ~7 KB a frame (oneTBB#967).
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>

#include "sanitizer_build.h"
#include "volcast/renderer.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

long residentKiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(CpuFastPathMemory, ThousandsOfFramesOnTwoThreadsKeepTheProcessFlat) {
  if (testing::kSanitized)
    GTEST_SKIP() << "RSS is not a measure of leaks under ASan (LSan checks those)";
  auto volume = std::make_shared<Volume>(testing::sparseBlobs(24, 6, 7));
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(volume);
  const TransferFunction tf = TransferFunction::preset("ct-soft-bone");
  RenderOptions o;
  o.width = o.height = 32;
  o.threads = 2;
  auto frames = [&](int n) {
    for (int i = 0; i < n; ++i)
      r->render(Camera::orbit(*volume, float(i), 20), tf, o, nullptr);
  };
  frames(300);  // warm-up: pools, thread stacks, caches
  const long before = residentKiB();
  frames(3000);
  const long grown = residentKiB() - before;
  std::printf("RSS %ld KiB before, grew %ld KiB over 3000 frames\n", before, grown);
  // The arena leak grew ~7 KB a frame (~20 MB here); allocator noise stays under 2 MiB.
  EXPECT_LT(grown, 2048) << "the CPU fast path keeps memory per frame";
}

}  // namespace
}  // namespace volcast
