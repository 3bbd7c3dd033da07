// Issue 18, item 2: no partial files. A write that fails (here: the file-size limit, as a full
// disk would) or a SIGTERM/SIGINT mid-write leaves neither a truncated output nor the temporary
// file beside it, and a file that was already there keeps its old content.
#include <thread>

#include "harden_support.h"
#include "test_support.h"

namespace volcast::harden {
namespace {

TEST(HardenPartialFiles, AFailingNrrdWriteLeavesNothingAndKeepsTheOldFile) {
  VOLCAST_REQUIRE_DATASET(src, "vtk-data/ironProt.vtk");
  TempDir dir;
  harden::RunLimits small;
  small.fileSizeBytes = 64 * 1024;  // the volume is 314 KB raw: the write fails part-way
  const auto r =
      harden::volcast({"convert", src, dir.file("a.nrrd"), "--encoding", "raw"}, dir, small);
  EXPECT_EQ(r.code, 3) << describe(r);
  EXPECT_TRUE(contains(r.err, "a.nrrd: write failed")) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("a.nrrd")));
  EXPECT_TRUE(harden::filesContaining(dir, "volcast-tmp").empty());
  iotest::writeBytes(dir.file("old.nrrd"), "previous content");
  const auto again =
      harden::volcast({"convert", src, dir.file("old.nrrd"), "--encoding", "raw"}, dir, small);
  EXPECT_EQ(again.code, 3) << describe(again);
  EXPECT_EQ(harden::slurp(dir.file("old.nrrd")), "previous content");
  // A detached pair: neither the header nor its data file.
  const auto pair =
      harden::volcast({"convert", src, dir.file("p.nhdr"), "--encoding", "raw"}, dir, small);
  EXPECT_EQ(pair.code, 3) << describe(pair);
  EXPECT_FALSE(fs::exists(dir.file("p.nhdr")));
  EXPECT_FALSE(fs::exists(dir.file("p.raw")));
  EXPECT_TRUE(harden::filesContaining(dir, "volcast-tmp").empty());
}

TEST(HardenPartialFiles, AFailingImageWriteLeavesNothing) {
  TempDir dir;
  harden::RunLimits small;
  small.fileSizeBytes = 4096;  // a 256x256 PNG of the phantom is far larger
  for (const char* name : {"i.png", "i.exr"}) {
    SCOPED_TRACE(name);
    if (std::string(name) == "i.exr" && !exrAvailable()) continue;
    const auto r = harden::volcast(
        {"render", "--demo-size", "32", "--size", "256", "--step", "2", "-o", dir.file(name)}, dir,
        small);
    EXPECT_EQ(r.code, 3) << describe(r);
    EXPECT_FALSE(fs::exists(dir.file(name)));
    EXPECT_TRUE(harden::filesContaining(dir, "volcast-tmp").empty());
  }
}

// Waits until the command has its temporary output open, then signals it: the signal lands
// mid-write, deterministically.
void signalMidWrite(int sig) {
  VOLCAST_REQUIRE_DATASET(src, "VolumeRenderingData/OpenSciVis/heptane.nii.gz");
  TempDir dir;
  harden::Child child({"convert", src, dir.file("h.nrrd")}, dir);  // 27 MB of gzip to write
  bool sawTemp = false;
  while (child.running() && !sawTemp) {
    sawTemp = !harden::filesContaining(dir, "volcast-tmp").empty();
    if (!sawTemp) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(sawTemp) << "the conversion ended before it was seen writing";
  ::kill(child.pid(), sig);
  const auto r = child.wait();
  EXPECT_EQ(r.signal, sig) << "the signal ends it as before (re-raised): " << describe(r);
  EXPECT_FALSE(fs::exists(dir.file("h.nrrd")));
  EXPECT_TRUE(harden::filesContaining(dir, "volcast-tmp").empty()) << "temporary file removed";
}

TEST(HardenPartialFiles, SigtermMidWriteLeavesNothing) {
  signalMidWrite(SIGTERM);
}

TEST(HardenPartialFiles, SigintMidWriteLeavesNothing) {
  signalMidWrite(SIGINT);
}

TEST(HardenPartialFiles, ASuccessfulWriteKeepsThePermissionsOfTheFileItReplaces) {
  TempDir dir;
  const std::string out = dir.file("p.png");
  iotest::writeBytes(out, "old");
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const auto r = harden::volcast({"render", "--demo-size", "16", "--size", "8", "-o", out}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_NE(harden::slurp(out), "old");
}

}  // namespace
}  // namespace volcast::harden
