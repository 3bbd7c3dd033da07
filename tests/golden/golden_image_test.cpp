// A few small golden images (64 x 64 PNG under tests/golden/images), one per mode. They catch
// changes that the closed-form tests cannot see (shading, presets, framing). Compared as the
// 8-bit sRGB codes a PNG stores, with named tolerances; on failure the rendered image and an
// amplified diff go to the build's test-output folder and their paths are printed.
// To accept an intended change: VOLCAST_UPDATE_GOLDEN=1 ./volcast_tests --gtest_filter='Golden*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "test_support.h"
#include "unit/cpu_fast_path_support.h"
#include "volcast/io.h"
#include "volcast/renderer.h"
#include "volcast_testing/image_metrics.h"
#include "volcast_testing/procedural.h"

namespace volcast {
namespace {

// Same compiler, same flags: the images match exactly. Other compilers or libms may move a
// channel by a few codes at silhouettes and surface crossings; anything larger is a change.
struct GoldenTolerance {
  int maxCodeDiff;           // largest difference of one channel, in 8-bit codes
  double maxFractionAbove2;  // share of channel values off by more than 2 codes
  double maxMeanCodeDiff;    // mean difference over all channels
};
constexpr GoldenTolerance kGoldenTolerance{24, 0.005, 0.25};

// Straight-alpha sRGB 8-bit codes, as writePng stores them.
std::vector<int> pngCodes(const Image& img) {
  std::vector<int> out;
  out.reserve(img.floatCount());
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const auto px = img.at(x, y);
      for (int c = 0; c < 4; ++c) {
        float v = px[c];
        if (c < 3) v = linearToSrgb(px[3] > 0 ? v / px[3] : 0.0f);
        out.push_back(int(std::lround(std::fmin(std::fmax(v, 0.0f), 1.0f) * 255.0f)));
      }
    }
  }
  return out;
}

struct GoldenScene {
  const char* name;
  std::function<Image(CpuPath)> render;
};

Image renderScene(std::shared_ptr<Volume> vol, const Camera& cam, const TransferFunction& tf,
                  RenderOptions o, CpuPath path) {
  o.width = o.height = 64;
  o.cpuPath = path;
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(std::move(vol));
  return r->render(cam, tf, o, nullptr);
}

std::vector<GoldenScene> scenes() {
  return {
      {"phantom_dvr_shaded",
       [](CpuPath path) {
         auto v = std::make_shared<Volume>(testing::sheppLogan(64));
         return renderScene(v, Camera::orbit(*v, 30, 20, 0.8f), TransferFunction::preset("phantom"),
                            RenderOptions{}, path);
       }},
      {"marschner_lobb_dvr_unshaded",
       [](CpuPath path) {
         auto v = std::make_shared<Volume>(testing::marschnerLobb(41));
         RenderOptions o;
         o.shading = false;
         o.background = {1, 1, 1, 1};
         return renderScene(v, Camera::orbit(*v, 20, 35), TransferFunction::preset("cool-warm"), o,
                            path);
       }},
      {"sparse_blobs_mip",
       [](CpuPath path) {
         auto v = std::make_shared<Volume>(testing::sparseBlobs(48, 8, 7));
         RenderOptions o;
         o.mode = RenderMode::Mip;
         const TransferFunction ramp({{0, 0, 0, 0, 1}, {1, 1, 1, 1, 1}});
         return renderScene(v, Camera::orbit(*v, 30, 20, 0.8f), ramp, o, path);
       }},
      {"marschner_lobb_iso",
       [](CpuPath path) {
         auto v = std::make_shared<Volume>(testing::marschnerLobb(41));
         RenderOptions o;
         o.mode = RenderMode::Iso;
         o.isoValue = 0.5f;
         return renderScene(v, Camera::orbit(*v, 40, 30, 0.75f),
                            TransferFunction::preset("ct-bone"), o, path);
       }},
  };
}

class Golden : public ::testing::TestWithParam<int> {};

TEST_P(Golden, MatchesTheStoredImage) {
  const GoldenScene scene = scenes()[size_t(GetParam())];
  const Image actual = scene.render(CpuPath::Fast);  // the default path
  const std::string golden = std::string(VOLCAST_GOLDEN_DIR) + "/" + scene.name + ".png";
  const char* update = std::getenv("VOLCAST_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(VOLCAST_GOLDEN_DIR);
    writePng(golden, actual, 8);
    GTEST_SKIP() << "updated " << golden;
  }
  ASSERT_TRUE(std::filesystem::exists(golden))
      << golden << " is missing (VOLCAST_UPDATE_GOLDEN=1 writes it)";
  const Image expected = readPng(golden);
  ASSERT_EQ(expected.width(), actual.width());
  ASSERT_EQ(expected.height(), actual.height());
  const std::vector<int> a = pngCodes(actual), e = pngCodes(expected);
  int maxDiff = 0;
  long above2 = 0;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const int d = std::abs(a[i] - e[i]);
    maxDiff = std::max(maxDiff, d);
    above2 += d > 2 ? 1 : 0;
    sum += d;
  }
  const double fractionAbove2 = double(above2) / double(a.size());
  const double mean = sum / double(a.size());
  const GoldenTolerance& tol = kGoldenTolerance;
  const bool ok = maxDiff <= tol.maxCodeDiff && fractionAbove2 <= tol.maxFractionAbove2 &&
                  mean <= tol.maxMeanCodeDiff;
  if (!ok) {
    const std::string actualPath = testing::testOutputPath(std::string(scene.name) + ".actual.png");
    const std::string diffPath = testing::testOutputPath(std::string(scene.name) + ".diff.png");
    writePng(actualPath, actual, 8);
    testing::writeDiffImage(diffPath, actual, expected);
    ADD_FAILURE() << scene.name << " differs from " << golden << ": max " << maxDiff
                  << " codes (limit " << tol.maxCodeDiff << "), " << 100 * fractionAbove2
                  << "% off by more than 2 (limit " << 100 * tol.maxFractionAbove2 << "%), mean "
                  << mean << " (limit " << tol.maxMeanCodeDiff << ")\n  rendered: " << actualPath
                  << "\n  diff:     " << diffPath;
  }
  // The scene shows something: not one flat colour.
  EXPECT_GT(*std::max_element(a.begin(), a.end()) - *std::min_element(a.begin(), a.end()), 64);
}

// The fast path against the reference on each golden scene (cpu_fast_path_test.cpp: the rule).
TEST_P(Golden, FastPathMatchesTheReference) {
  const GoldenScene scene = scenes()[size_t(GetParam())];
  const Image fast = scene.render(CpuPath::Fast), ref = scene.render(CpuPath::Reference);
  double worst = 0;
  for (size_t i = 0; i < fast.floatCount(); ++i)
    worst = std::max(worst, std::fabs(double(fast.data()[i]) - double(ref.data()[i])));
  EXPECT_LE(worst, 1.0 / 255.0) << scene.name;
  RecordProperty("max_abs_diff", testing::formatDiff(worst));
}

INSTANTIATE_TEST_SUITE_P(Images, Golden, ::testing::Range(0, int(scenes().size())),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(scenes()[size_t(param.param)].name);
                         });

}  // namespace
}  // namespace volcast
