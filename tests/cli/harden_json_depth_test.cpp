// Issue 18, item 4: deeply nested JSON (100 000 levels of '[') in a TF file, a raw sidecar or a
// vtk.js index.json is exit 2 naming the file, not a stack overflow. Balanced nesting is the
// dangerous kind: it parses, and then a recursive dump (of the offending "points" for the
// message) overflowed the stack (SIGSEGV before the fix).
#include "harden_support.h"

namespace volcast::harden {
namespace {

// levels of open brackets, closed again when balanced.
std::string nested(std::size_t levels, char open = '[', bool balanced = true) {
  return std::string(levels, open) + std::string(balanced ? levels : 0, open == '[' ? ']' : '}');
}

TEST(HardenJsonDepth, DeeplyNestedTfIsExit2) {
  TempDir dir;
  for (const std::string& text :
       {"{\"points\": " + nested(100000) + "}", nested(100000), nested(100000, '[', false),
        "{\"a\":" + nested(100000, '{', false)}) {
    iotest::writeBytes(dir.file("deep.json"), text);
    const auto r = harden::volcast({"render", "--demo-size", "16", "--size", "8", "--tf",
                                    dir.file("deep.json"), "-o", dir.file("x.png")},
                                   dir);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "deep.json: JSON: expected nesting at most 64")) << r.err;
  }
}

TEST(HardenJsonDepth, ServeRefusesADeeplyNestedTfFile) {
  TempDir dir;
  if (!contains(harden::volcast({"--help"}, dir).out, "serve")) {
    GTEST_SKIP() << "built without the viewer (serve)";
  }
  iotest::writeBytes(dir.file("deep.json"), nested(100000));
  harden::RunLimits limits;
  limits.timeoutSeconds = 30;  // a serve that took the file would listen until killed
  const auto r = harden::volcast(
      {"serve", "--demo-size", "16", "--port", "0", "--tf", dir.file("deep.json")}, dir, limits);
  EXPECT_EQ(r.code, 2) << describe(r);
  EXPECT_TRUE(contains(r.err, "expected nesting at most 64")) << r.err;
}

TEST(HardenJsonDepth, DeeplyNestedSidecarAndIndexJsonAreExit2) {
  TempDir dir;
  iotest::writeBytes(dir.file("v.raw"), std::string(8, '\0'));
  iotest::writeBytes(dir.file("v.raw.json"), "{\"dims\": " + nested(100000));
  const auto sidecar = harden::volcast({"info", dir.file("v.raw")}, dir);
  EXPECT_EQ(sidecar.code, 2) << describe(sidecar);
  EXPECT_TRUE(contains(sidecar.err, "v.raw.json: JSON: expected nesting")) << sidecar.err;
  std::filesystem::create_directories(dir.file("js"));
  iotest::writeBytes(dir.file("js/index.json"), nested(100000, '{'));
  const auto index = harden::volcast({"info", dir.file("js")}, dir);
  EXPECT_EQ(index.code, 2) << describe(index);
  EXPECT_TRUE(contains(index.err, "index.json: JSON: expected nesting")) << index.err;
}

}  // namespace
}  // namespace volcast::harden
