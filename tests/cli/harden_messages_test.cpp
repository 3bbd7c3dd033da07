// Issue 18, item 9: numbers and messages that were wrong. info --json counts the NaN/Inf voxels
// it warned about; percentiles are exact even with +-3.4e38 outliers; a folder or a symlink loop
// given as a file says so (exit 2); parse errors carry the "volcast: error:" prefix.
#include <algorithm>
#include <cmath>

#include "harden_support.h"

namespace volcast::harden {
namespace {

std::string floats(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

double jsonNumber(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? std::nan("") : std::atof(json.c_str() + at + key.size() + 4);
}

TEST(HardenMessages, InfoJsonCountsTheNonFiniteVoxelsItWarnedAbout) {
  TempDir dir;
  auto rng = harden::seededRng();
  std::vector<float> v(16 * 16 * 16);
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = float(i % 100);
  const std::size_t bad = 1 + rng() % 500;
  for (std::size_t i = 0; i < bad; ++i)
    v[i * 7] =
        i % 2 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  iotest::writeBytes(dir.file("f.raw"), floats(v));
  const auto r = harden::volcast(
      {"info", "--json", dir.file("f.raw"), "--dims", "16,16,16", "--type", "f32"}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_EQ(jsonNumber(r.out, "non_finite"), double(bad)) << r.out;
  EXPECT_TRUE(contains(r.err, std::to_string(bad) + " NaN/Inf voxels")) << r.err;
}

TEST(HardenMessages, PercentilesAreExactWithHugeOutliers) {
  TempDir dir;
  auto rng = harden::seededRng();
  std::vector<float> v(20 * 20 * 20);
  for (float& x : v)
    x = float(rng() % 1000) / 10.0f;
  v[rng() % v.size()] = 3.4e38f;
  v[rng() % v.size()] = -3.4e38f;
  iotest::writeBytes(dir.file("o.raw"), floats(v));
  const auto r = harden::volcast(
      {"info", "--json", dir.file("o.raw"), "--dims", "20,20,20", "--type", "f32"}, dir);
  ASSERT_EQ(r.code, 0) << describe(r);
  std::vector<float> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const std::pair<const char*, double> want[] = {
      {"1", 0.01}, {"25", 0.25}, {"50", 0.5}, {"75", 0.75}, {"99", 0.99}};
  for (const auto& [key, p] : want) {
    const std::size_t rank = std::size_t(std::ceil(p * double(v.size()))) - 1;  // nearest rank
    EXPECT_FLOAT_EQ(float(jsonNumber(r.out, key)), sorted[rank]) << key << "%: " << r.out;
  }
}

TEST(HardenMessages, AFolderOrASymlinkLoopAsAFileSaysSo) {
  TempDir dir;
  fs::create_directories(dir.file("tf.json"));
  const auto folderTf = harden::volcast({"render", "--demo-size", "16", "--size", "8", "--tf",
                                         dir.file("tf.json"), "-o", dir.file("x.png")},
                                        dir);
  EXPECT_EQ(folderTf.code, 2) << describe(folderTf);
  EXPECT_TRUE(contains(folderTf.err, "expected a regular file, found a directory")) << folderTf.err;
  fs::create_symlink(dir.file("b.nrrd"), dir.file("a.nrrd"));
  fs::create_symlink(dir.file("a.nrrd"), dir.file("b.nrrd"));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", dir.file("a.nrrd")},
        std::vector<std::string>{"render", "--demo-size", "16", "--size", "8", "--tf",
                                 dir.file("a.nrrd"), "-o", dir.file("x.png")}}) {
    const auto r = harden::volcast(args, dir);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "symlink loop")) << r.err;
  }
}

TEST(HardenMessages, ParseErrorsCarryThePrefix) {
  TempDir dir;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"render", "--bogus"}, std::vector<std::string>{},
        std::vector<std::string>{"info", "--bins", "0"},
        std::vector<std::string>{"render", "--size"}}) {
    const auto r = harden::volcast(args, dir);
    EXPECT_EQ(r.code, 1) << describe(r);
    EXPECT_EQ(r.err.rfind("volcast: error: ", 0), 0u) << r.err;
  }
}

}  // namespace
}  // namespace volcast::harden
