// Transfer functions: JSON round trips, presets, the baked table, and malformed input refused
// with a message that names the source, the field, the expected and the found value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include "model/frame_setup.h"
#include "test_seed.h"
#include "test_support.h"
#include "volcast/error.h"
#include "volcast/transfer_function.h"

namespace volcast {
namespace {

TransferFunction randomTf(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<float> xs;
  const int n = 2 + int(rng() % 7);
  for (int i = 0; i < n; ++i)
    xs.push_back(u(rng));
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<ControlPoint> pts;
  for (float x : xs)
    pts.push_back({x, u(rng), u(rng), u(rng), u(rng)});
  return TransferFunction(pts, std::pair{-100.0f * u(rng), 1000.0f * u(rng) + 1.0f}, "random");
}

void expectSame(const TransferFunction& a, const TransferFunction& b) {
  ASSERT_EQ(a.points().size(), b.points().size());
  for (size_t i = 0; i < a.points().size(); ++i) {
    const ControlPoint &p = a.points()[i], &q = b.points()[i];
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.r, q.r);
    EXPECT_EQ(p.g, q.g);
    EXPECT_EQ(p.b, q.b);
    EXPECT_EQ(p.a, q.a);
  }
  ASSERT_EQ(a.window.has_value(), b.window.has_value());
  if (a.window) {
    EXPECT_EQ(a.window->first, b.window->first);
    EXPECT_EQ(a.window->second, b.window->second);
  }
  EXPECT_EQ(a.name(), b.name());
}

TEST(TfJson, RandomTransferFunctionsRoundTripExactly) {
  std::mt19937 rng(volcast::testing::testSeed());
  for (int i = 0; i < 50; ++i) {
    const TransferFunction tf = randomTf(rng);
    expectSame(tf, TransferFunction::fromJson(tf.toJson()));
  }
}

TEST(TfJson, SaveAndLoadThroughAFile) {
  std::mt19937 rng(volcast::testing::testSeed());
  const TransferFunction tf = randomTf(rng);
  const std::string path = testing::testOutputPath("tf_round_trip.json");
  tf.save(path);
  expectSame(tf, TransferFunction::load(path));
  expectSame(tf, TransferFunction::fromSpec(path));
}

TEST(TfJson, ParsesTheDocumentedFormat) {
  const TransferFunction tf = TransferFunction::fromJson(R"({
    "name": "bone", "window": [100, 2000],
    "points": [[0, 0, 0, 0, 0], [0.5, 1, 0.5, 0.25, 0.2], [1, 1, 1, 1, 0.8]]})");
  EXPECT_EQ(tf.name(), "bone");
  ASSERT_TRUE(tf.window);
  EXPECT_EQ(tf.window->first, 100.0f);
  EXPECT_EQ(tf.window->second, 2000.0f);
  const ControlPoint mid = tf.evaluate(0.75f);  // halfway between the last two points
  EXPECT_FLOAT_EQ(mid.g, 0.75f);
  EXPECT_FLOAT_EQ(mid.b, 0.625f);
  EXPECT_FLOAT_EQ(mid.a, 0.5f);
  EXPECT_FLOAT_EQ(tf.evaluate(-1.0f).a, 0.0f);  // clamps outside [0, 1]
  EXPECT_FLOAT_EQ(tf.evaluate(2.0f).a, 0.8f);
  // Without a window, the volume's value range is used.
  const TransferFunction nowin = TransferFunction::fromJson(R"({"points": [[0,0,0,0,0]]})");
  EXPECT_FALSE(nowin.window);
  EXPECT_EQ(nowin.name(), "custom");
}

TEST(TfPresets, AllPresetsAreValidDistinctAndEmptyAtTheBottom) {
  const std::vector<std::string> names = TransferFunction::presetNames();
  for (const char* wanted : {"grayscale", "ct-bone", "ct-soft-bone", "mri", "cool-warm"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), wanted), names.end()) << wanted;
  }
  std::set<std::string> jsons;
  for (const std::string& n : names) {
    const TransferFunction tf = TransferFunction::preset(n);
    EXPECT_EQ(tf.name(), n);
    EXPECT_GE(tf.points().size(), 2u);
    // Empty at the bottom of the window: background and NaN-replaced voxels stay invisible.
    EXPECT_EQ(tf.evaluate(0.0f).a, 0.0f) << n;
    EXPECT_GT(tf.evaluate(1.0f).a, 0.0f) << n;
    expectSame(tf, TransferFunction::fromJson(tf.toJson()));
    expectSame(tf, TransferFunction::fromSpec(n));
    jsons.insert(tf.toJson());
  }
  EXPECT_EQ(jsons.size(), names.size());
}

TEST(TfPresets, UnknownNamesListTheChoices) {
  try {
    TransferFunction::preset("bonez");
    FAIL() << "unknown preset accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("ct-bone"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'bonez'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TransferFunction::fromSpec("no-such-preset"), Error);
  try {
    TransferFunction::fromSpec("/no/such/dir/tf.json");
    FAIL() << "missing file accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/tf.json"), std::string::npos);
  }
}

// Each malformed document is refused as bad input with these words in the message.
struct Malformed {
  const char* json;
  std::vector<std::string> words;
};

TEST(TfJson, MalformedDocumentsAreRefusedWithClearMessages) {
  const std::vector<Malformed> cases = {
      {R"({"points": [[0.5,0,0,0,0], [0.2,1,1,1,1]]})",
       {"src.json", "points[1].x", "strictly greater", "0.5", "found 0.2"}},
      {R"({"points": [[0.5,0,0,0,0], [0.5,1,1,1,1]]})", {"points[1].x", "no duplicates"}},
      {R"({"points": [[0,0,0,0,0], [1.2,1,1,1,1]]})", {"points[1]", "within [0, 1]", "1.2"}},
      {R"({"points": [[0,0,0,0,-0.1]]})", {"points[0]", "within [0, 1]", "-0.1"}},
      {R"({"points": [[0,0,0,0,0], [1,1,7,1,1]]})", {"points[1]", "7"}},
      {R"({"points": [[0,0,0,0]]})", {"points[0]", "five numbers", "[0,0,0,0]"}},
      {R"({"points": [[0,0,0,0,"a"]]})", {"points[0]", "numbers"}},
      {R"({"points": [5]})", {"points[0]", "five numbers"}},
      {R"({"points": {"x": 1}})", {"points", "an array", "object"}},
      {R"({"name": "x"})", {"points", "nothing"}},
      {R"({"points": []})", {"points", "at least one"}},
      {R"({"window": [5], "points": [[0,0,0,0,0]]})", {"window", "two numbers", "[5]"}},
      {R"({"window": [5, 5], "points": [[0,0,0,0,0]]})", {"window", "hi > lo"}},
      {R"({"window": [9, 2], "points": [[0,0,0,0,0]]})", {"window", "[9, 2]"}},
      {R"([1, 2])", {"document", "a JSON object", "array"}},
      {R"({"points": [[0,0,0,0,NaN]]})", {"src.json", "valid JSON"}},
      {R"({"points": [[0,0,0,0,0])", {"src.json", "valid JSON"}},
      {R"({"points": [[0,0,0,0,1e999]]})", {"src.json"}},
      // found by fuzz_tf (nlohmann's type_error escaped as exit 3)
      {R"({"points": [[0.5,0,0,0,0]], "name": 5})", {"src.json", "name", "a string", "5"}},
      {R"({"points": [[0.5,0,0,0,0]], "name": ["x"]})", {"name", "a string", "[\"x\"]"}},
  };
  for (const Malformed& c : cases) {
    try {
      TransferFunction::fromJson(c.json, "src.json");
      ADD_FAILURE() << "accepted: " << c.json;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput) << c.json;
      const std::string msg = e.what();
      for (const std::string& w : c.words) {
        EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
      }
    }
  }
}

TEST(TfJson, ANullNameIsTheDefault) {
  const auto tf = TransferFunction::fromJson(R"({"points": [[0.5,0,0,0,0]], "name": null})", "s");
  EXPECT_EQ(tf.name(), "custom");
}

TEST(TfJson, NonFiniteValuesInCodeAreRefused) {
  const float nan = std::nanf("");
  EXPECT_THROW(TransferFunction({{0, 0, 0, 0, nan}}), Error);
  EXPECT_THROW(TransferFunction({{nan, 0, 0, 0, 0}}), Error);
  EXPECT_THROW(TransferFunction({{0, 0, 0, 0, 0}}, std::pair{0.0f, INFINITY}), Error);
  EXPECT_THROW(TransferFunction({{0, 0, 0, 0, 0}}, std::pair{nan, 1.0f}), Error);
}

TEST(TfBake, TableIsPremultipliedAndCorrectedForTheStepInDvrOnly) {
  const TransferFunction tf({{0, 0.5f, 0.25f, 1.0f, 0.0f}, {1, 0.5f, 0.25f, 1.0f, 0.6f}});
  RenderOptions o;
  o.tableSize = 101;
  o.stepVoxels = 0.5f;
  o.mode = RenderMode::Dvr;
  const auto dvr = bakeTransferTable(tf, o);
  ASSERT_EQ(dvr.size(), 101u);
  for (int i : {0, 37, 100}) {
    const float a = 0.6f * float(i) / 100.0f, ac = 1.0f - std::pow(1.0f - a, 0.5f);
    EXPECT_NEAR(dvr[size_t(i)].w, ac, 1e-5f);
    EXPECT_NEAR(dvr[size_t(i)].x, 0.5f * ac, 1e-5f);
    EXPECT_NEAR(dvr[size_t(i)].z, 1.0f * ac, 1e-5f);
  }
  o.mode = RenderMode::Mip;
  const auto mip = bakeTransferTable(tf, o);
  EXPECT_NEAR(mip[100].w, 0.6f, 1e-6f);
  EXPECT_NEAR(mip[100].y, 0.25f * 0.6f, 1e-6f);
  o.mode = RenderMode::Iso;
  const auto iso = bakeTransferTable(tf, o);
  EXPECT_EQ(iso[0].w, 1.0f);
  EXPECT_NEAR(iso[0].x, 0.5f, 1e-6f);
}

}  // namespace
}  // namespace volcast
