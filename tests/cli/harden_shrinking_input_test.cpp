// Issue 18, item 3: an input truncated by another process while volcast renders it. Loaded
// normally the file is read, not mapped: the render cannot fault (a truncation during the load
// is exit 2 naming the file). With --mmap the pages lost by the truncation read as zeros
// instead of raising SIGBUS, and the command fails with exit 2 naming the file, no image written.
#include <fstream>
#include <thread>

#include "harden_support.h"

namespace volcast::harden {
namespace {

// Whether process pid has path memory-mapped (it is past mapping the volume).
bool maps(pid_t pid, const std::string& path) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(in, line))
    if (line.find(path) != std::string::npos) return true;
  return false;
}

const std::vector<std::string> kSlowRender = {"--dims", "96,96,96", "--type", "u8",    "--step",
                                              "0.05",   "--size",   "192",    "--ess", "none"};

std::string writeVolume(const TempDir& dir) {
  auto rng = harden::seededRng();
  const std::string raw = dir.file("v.raw");
  iotest::writeBytes(raw, harden::randomBytes(rng, 96 * 96 * 96));
  return raw;
}

TEST(HardenShrinkingInput, TruncatedWhileRenderingWithoutMmapNeverCrashes) {
  TempDir dir;
  const std::string raw = writeVolume(dir);
  std::vector<std::string> args{"render", raw, "-o", dir.file("a.png")};
  args.insert(args.end(), kSlowRender.begin(), kSlowRender.end());
  harden::Child child(args, dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  fs::resize_file(raw, 0);
  const auto r = child.wait();
  EXPECT_EQ(r.signal, 0) << describe(r);
  if (r.code == 2) {  // truncated during the load
    EXPECT_TRUE(contains(r.err, "v.raw")) << r.err;
  } else {
    EXPECT_EQ(r.code, 0) << describe(r);  // read before the truncation: a complete image
  }
}

TEST(HardenShrinkingInput, TruncatedWhileRenderingWithMmapIsExit2NamingTheFile) {
  TempDir dir;
  const std::string raw = writeVolume(dir);
  // The reference path samples the mapped volume itself for the whole render; the fast path
  // reads it only while copying it into its padded layout, which can end before the truncation.
  std::vector<std::string> args{"render",    raw,  "--mmap",         "--cpu-path",
                                "reference", "-o", dir.file("a.png")};
  args.insert(args.end(), kSlowRender.begin(), kSlowRender.end());
  harden::Child child(args, dir);
  while (child.running() && !maps(child.pid(), raw))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  fs::resize_file(raw, 0);
  const auto r = child.wait();
  EXPECT_EQ(r.signal, 0) << "no SIGBUS: " << describe(r);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, raw)) << r.err;
  EXPECT_TRUE(contains(r.err, "shrank")) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("a.png"))) << "no image from a half-read volume";
}

}  // namespace
}  // namespace volcast::harden
