// Issue 18, item 1: no output may overwrite a file being read, whatever the route: the same path,
// a symlink, a hard link, or a detached data file (the output's .raw being the input's). Each is
// exit 2 naming both files, and the input is left byte for byte as it was.
#include "harden_support.h"
#include "test_support.h"

namespace volcast::harden {
namespace {

void expectRefusedAndIntact(const harden::Run& r, const std::string& input,
                            const std::string& before, const std::string& outputName) {
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, outputName)) << "names the output: " << r.err;
  EXPECT_TRUE(contains(r.err, fs::path(input).filename().string())) << "names the input: " << r.err;
  EXPECT_TRUE(contains(r.err, "not one of the inputs")) << r.err;
  EXPECT_EQ(harden::slurp(input), before) << input << " was changed";
}

TEST(HardenDataLoss, ConvertRefusesAnOutputWhoseDataFileIsTheInputs) {
  VOLCAST_REQUIRE_DATASET(mhd, "vtk-data/HeadMRVolume.mhd");
  TempDir dir;
  for (const char* ext : {".mhd", ".raw"}) {
    fs::copy_file(fs::path(mhd).replace_extension(ext),
                  dir.file(std::string("HeadMRVolume") + ext));
    fs::permissions(dir.file(std::string("HeadMRVolume") + ext), fs::perms::owner_write,
                    fs::perm_options::add);
  }
  const std::string raw = dir.file("HeadMRVolume.raw"), before = harden::slurp(raw);
  const auto r = harden::volcast(
      {"convert", dir.file("HeadMRVolume.mhd"), "--encoding", "raw", dir.file("HeadMRVolume.nhdr")},
      dir);
  expectRefusedAndIntact(r, raw, before, "HeadMRVolume.raw");
  EXPECT_FALSE(fs::exists(dir.file("HeadMRVolume.nhdr"))) << "nothing written at all";
}

TEST(HardenDataLoss, ConvertRefusesTheSameFileThroughAPathASymlinkAndAHardLink) {
  VOLCAST_REQUIRE_DATASET(src, "vtk-data/ironProt.vtk");
  TempDir dir;
  const std::string f = dir.file("F.nrrd");
  ASSERT_EQ(harden::volcast({"convert", src, f}, dir).code, 0);
  const std::string before = harden::slurp(f);
  fs::create_symlink(f, dir.file("link.nrrd"));
  fs::create_hard_link(f, dir.file("hard.nrrd"));
  fs::create_directories(dir.file("sub"));
  for (const std::string& out :
       {f, dir.file("link.nrrd"), dir.file("hard.nrrd"), dir.file("sub/../F.nrrd")}) {
    SCOPED_TRACE(out);
    const auto r = harden::volcast({"convert", f, out, "--encoding", "raw"}, dir);
    expectRefusedAndIntact(r, f, before, fs::path(out).filename().string());
  }
}

TEST(HardenDataLoss, RenderRefusesAnImageOrTimelineOverTheVolumeWithAndWithoutMmap) {
  TempDir dir;
  auto rng = harden::seededRng();
  const std::string raw = dir.file("v.raw"), bytes = harden::randomBytes(rng, 24 * 24 * 24);
  iotest::writeBytes(raw, bytes);
  fs::create_symlink(raw, dir.file("v.png"));   // -o through a link that names an image
  fs::create_symlink(raw, dir.file("t.json"));  // --timeline the same way
  const std::vector<std::string> base{"render", raw,  "--dims", "24,24,24",
                                      "--type", "u8", "--size", "16"};
  for (const bool mmap : {false, true}) {
    SCOPED_TRACE(mmap ? "--mmap" : "loaded");
    auto image = base, timeline = base;
    image.insert(image.end(), {"-o", dir.file("v.png")});
    timeline.insert(timeline.end(), {"-o", dir.file("ok.png"), "--timeline", dir.file("t.json")});
    if (mmap) image.push_back("--mmap"), timeline.push_back("--mmap");
    expectRefusedAndIntact(harden::volcast(image, dir), raw, bytes, "v.png");
    expectRefusedAndIntact(harden::volcast(timeline, dir), raw, bytes, "t.json");
    EXPECT_FALSE(fs::exists(dir.file("ok.png"))) << "refused before rendering";
  }
}

TEST(HardenDataLoss, ATransferFunctionFileIsAnInputToo) {
  TempDir dir;
  const std::string tf = dir.file("tf.png");  // a TF file named like an image, on purpose
  const std::string text = R"({"points": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]})";
  iotest::writeBytes(tf, text);
  const auto r =
      harden::volcast({"render", "--demo-size", "16", "--size", "8", "--tf", tf, "-o", tf}, dir);
  expectRefusedAndIntact(r, tf, text, "tf.png");
}

}  // namespace
}  // namespace volcast::harden
