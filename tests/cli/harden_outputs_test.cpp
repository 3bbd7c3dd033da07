// Issue 18, item 8: outputs are chosen by extension (an unknown one is refused, never silently
// PNG), an empty path is a usage error that says so, and every output path is checked before
// the volume is loaded or rendered.
#include "harden_support.h"

namespace volcast::harden {
namespace {

const std::vector<std::string> kRender = {"render", "--demo-size", "16", "--size", "8"};

harden::Run render(const TempDir& dir, std::vector<std::string> extra) {
  std::vector<std::string> args = kRender;
  args.insert(args.end(), extra.begin(), extra.end());
  return harden::volcast(args, dir);
}

TEST(HardenOutputs, AnUnknownImageExtensionIsRefused) {
  TempDir dir;
  for (const char* name : {"x.jpg", "x.tiff", "x", "x.png.bak"}) {
    SCOPED_TRACE(name);
    const auto r = render(dir, {"-o", dir.file(name)});
    EXPECT_EQ(r.code, 1) << describe(r);
    EXPECT_TRUE(contains(r.err, "-o: expected a .png or .exr path")) << r.err;
    EXPECT_FALSE(fs::exists(dir.file(name)));
  }
  const auto upper = render(dir, {"-o", dir.file("X.PNG")});
  EXPECT_EQ(upper.code, 0) << "extensions are case-blind: " << describe(upper);
}

TEST(HardenOutputs, AnEmptyPathIsAUsageErrorThatSaysSo) {
  TempDir dir;
  const auto image = render(dir, {"-o", ""});
  EXPECT_EQ(image.code, 1) << describe(image);
  EXPECT_TRUE(contains(image.err, "-o: expected an image path, found ''")) << image.err;
  const auto timeline = render(dir, {"-o", dir.file("a.png"), "--timeline", ""});
  EXPECT_EQ(timeline.code, 0) << "an empty --timeline is no timeline: " << describe(timeline);
  iotest::writeBytes(dir.file("r.raw"), std::string(8, '\0'));
  const auto convert =
      harden::volcast({"convert", dir.file("r.raw"), "--dims", "2,2,2", "--type", "u8", ""}, dir);
  EXPECT_EQ(convert.code, 1) << describe(convert);
  EXPECT_TRUE(contains(convert.err, "OUTPUT: expected a .nrrd or .nhdr path, found ''"))
      << convert.err;
}

TEST(HardenOutputs, EveryOutputIsCheckedBeforeRendering) {
  TempDir dir;
  const auto missingDir =
      render(dir, {"-o", dir.file("a.png"), "--timeline", dir.file("nowhere/t.json")});
  EXPECT_EQ(missingDir.code, 3) << describe(missingDir);
  EXPECT_TRUE(contains(missingDir.err, "--timeline: cannot write")) << missingDir.err;
  EXPECT_FALSE(fs::exists(dir.file("a.png"))) << "failed before the image was written";
  const auto badExt = render(dir, {"-o", dir.file("a.png"), "--timeline", dir.file("t.txt")});
  EXPECT_EQ(badExt.code, 1) << describe(badExt);
  EXPECT_FALSE(fs::exists(dir.file("a.png")));
  fs::create_directories(dir.file("folder.png"));
  const auto folder = render(dir, {"-o", dir.file("folder.png")});
  EXPECT_EQ(folder.code, 3) << describe(folder);
  EXPECT_TRUE(contains(folder.err, "it is a folder")) << folder.err;
  iotest::writeBytes(dir.file("r.raw"), std::string(8, '\0'));
  const auto convertDir = harden::volcast(
      {"convert", dir.file("r.raw"), "--dims", "2,2,2", "--type", "u8", dir.file("nowhere/v.nrrd")},
      dir);
  EXPECT_EQ(convertDir.code, 3) << describe(convertDir);
  EXPECT_LT(convertDir.seconds, 2.0) << "before loading";
}

}  // namespace
}  // namespace volcast::harden
