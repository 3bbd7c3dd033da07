// Issue 18, item 5: inputs that never end or never start. /dev/zero and /dev/urandom (as a
// volume, a --tf, through a symlink, as an MHD ElementDataFile) and FIFOs (which would block)
// are refused at once with exit 2 saying what they are; nothing reads more than a file holds.
#include <sys/stat.h>

#include "harden_support.h"

namespace volcast::harden {
namespace {

// Generous for a refusal, far too little for reading /dev/zero until memory runs out.
harden::RunLimits bounded() {
  harden::RunLimits l;
  l.addressSpaceBytes = uint64_t(4) << 30;
  l.timeoutSeconds = 30;
  return l;
}

void expectRefused(const harden::Run& r, const std::string& path, const std::string& what) {
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_FALSE(r.timedOut);
  EXPECT_TRUE(contains(r.err, path)) << r.err;
  EXPECT_TRUE(contains(r.err, "expected a regular file, found " + what)) << r.err;
  EXPECT_LT(r.maxRssKb, memoryBudgetKb(512 * 1024)) << "read no more than it needed";
}

TEST(HardenUnboundedReads, DevicesAsAVolumeOrTfAreRefused) {
  TempDir dir;
  fs::create_symlink("/dev/zero", dir.file("zero.json"));
  for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
    SCOPED_TRACE(dev);
    expectRefused(
        harden::volcast({"info", dev, "--format", "raw", "--dims", "8,8,8", "--type", "u8"}, dir,
                        bounded()),
        dev, "a character device");
    expectRefused(harden::volcast({"render", "--demo-size", "16", "--size", "8", "--tf", dev, "-o",
                                   dir.file("x.png")},
                                  dir, bounded()),
                  dev, "a character device");
  }
  expectRefused(harden::volcast({"render", "--demo-size", "16", "--size", "8", "--tf",
                                 dir.file("zero.json"), "-o", dir.file("x.png")},
                                dir, bounded()),
                "zero.json", "a character device");
}

TEST(HardenUnboundedReads, AnMhdDataFileThatIsADeviceIsRefused) {
  TempDir dir;
  iotest::writeBytes(dir.file("z.mhd"),
                     "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n"
                     "ElementDataFile = /dev/zero\n");
  const auto r = harden::volcast({"info", dir.file("z.mhd")}, dir, bounded());
  expectRefused(r, "/dev/zero", "a character device");
  EXPECT_TRUE(contains(r.err, "z.mhd: ElementDataFile")) << "names the header's field: " << r.err;
}

TEST(HardenUnboundedReads, FifosNeverBlock) {
  TempDir dir;
  const std::string fifo = dir.file("pipe.raw");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectRefused(harden::volcast({"info", fifo, "--dims", "8,8,8", "--type", "u8"}, dir, bounded()),
                fifo, "a FIFO");
  expectRefused(harden::volcast({"render", "--demo-size", "16", "--size", "8", "--tf", fifo, "-o",
                                 dir.file("x.png")},
                                dir, bounded()),
                fifo, "a FIFO");
  expectRefused(harden::volcast({"render", fifo, "--dims", "8,8,8", "--type", "u8", "--mmap", "-o",
                                 dir.file("x.png")},
                                dir, bounded()),
                fifo, "a FIFO");
}

}  // namespace
}  // namespace volcast::harden
