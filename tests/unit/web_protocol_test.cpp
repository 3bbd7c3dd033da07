// The viewer's client messages: every field parsed, every bad one refused by name, and random
// junk refused with volcast::Error only (never another exception, never a crash).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "server/protocol.h"
#include "test_seed.h"
#include "volcast/error.h"
#include "volcast/json_limits.h"
#include "volcast_testing/procedural.h"

namespace volcast::web {
namespace {

std::string refusal(const std::string& text, const Limits& limits = {}) {
  try {
    parseClientMessage(text, limits);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

TEST(WebProtocol, ParsesEveryField) {
  const ClientMessage m = parseClientMessage(R"({"type": "update", "seq": 7, "interactive": true,
      "camera": {"azimuth": 45, "elevation": -30, "distance": 1.5, "pan": [0.25, -0.5],
                 "projection": "orthographic", "fov": 40},
      "size": [320, 200],
      "render": {"mode": "mip", "step": 0.75, "iso": 99.5, "shading": false},
      "clip": {"min": [0.1, 0.2, 0.3], "max": [0.9, 0.8, 0.7]},
      "tf": {"name": "t", "window": [10, 200], "points": [[0, 0, 0, 0, 0], [1, 1, 0.5, 0.25, 0.8]]}})",
                                             Limits{});
  EXPECT_EQ(m.seq, 7u);
  EXPECT_TRUE(m.interactive);
  const StateUpdate& u = m.update;
  EXPECT_EQ(*u.azimuth, 45.0f);
  EXPECT_EQ(*u.elevation, -30.0f);
  EXPECT_EQ(*u.distance, 1.5f);
  EXPECT_EQ(*u.pan, (std::array<float, 2>{0.25f, -0.5f}));
  EXPECT_EQ(*u.projection, Projection::Orthographic);
  EXPECT_EQ(*u.fov, 40.0f);
  EXPECT_EQ(*u.size, (std::array<int, 2>{320, 200}));
  EXPECT_EQ(*u.mode, RenderMode::Mip);
  EXPECT_EQ(*u.step, 0.75f);
  EXPECT_EQ(*u.iso, 99.5f);
  EXPECT_FALSE(*u.shading);
  EXPECT_EQ(*u.clipMin, (std::array<float, 3>{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(*u.clipMax, (std::array<float, 3>{0.9f, 0.8f, 0.7f}));
  ASSERT_TRUE(u.tf);
  EXPECT_EQ(u.tf->points().size(), 2u);
  EXPECT_EQ(*u.tf->window, (std::pair<float, float>{10, 200}));
}

TEST(WebProtocol, AbsentFieldsStayAbsent) {
  const ClientMessage m = parseClientMessage(R"({"type":"update","camera":{"azimuth":10}})", {});
  EXPECT_EQ(m.seq, 0u);
  EXPECT_FALSE(m.interactive);
  EXPECT_TRUE(m.update.azimuth);
  EXPECT_FALSE(m.update.elevation || m.update.distance || m.update.pan || m.update.size ||
               m.update.mode || m.update.step || m.update.clipMin || m.update.tf);
}

TEST(WebProtocol, AzimuthWrapsIntoOneTurn) {
  for (auto [in, out] : {std::pair{370.0, 10.0}, std::pair{-190.0, 170.0}, std::pair{720.0, 0.0},
                         std::pair{-45.0, -45.0}}) {
    const std::string text = R"({"type":"update","camera":{"azimuth":)" + std::to_string(in) + "}}";
    EXPECT_NEAR(*parseClientMessage(text, {}).update.azimuth, out, 1e-4) << in;
  }
}

TEST(WebProtocol, RefusesBadMessagesNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"not json", "JSON"},
      {"[1, 2]", "a JSON object"},
      {R"({"camera": {}})", "type"},
      {R"({"type": "render"})", "type"},
      {R"({"type": "update", "extra": 1})", "extra"},
      {R"({"type": "update", "camera": {"zoom": 2}})", "camera.zoom"},
      {R"({"type": "update", "camera": 5})", "camera"},
      {R"({"type": "update", "camera": {"elevation": 91}})", "camera.elevation"},
      {R"({"type": "update", "camera": {"distance": 0}})", "camera.distance"},
      {R"({"type": "update", "camera": {"azimuth": 1e400}})", "JSON"},  // overflows: junk
      {R"({"type": "update", "camera": {"azimuth": "east"}})", "camera.azimuth"},
      {R"({"type": "update", "camera": {"pan": [1]}})", "camera.pan"},
      {R"({"type": "update", "camera": {"projection": "fisheye"}})", "camera.projection"},
      {R"({"type": "update", "size": [15, 100]})", "size"},
      {R"({"type": "update", "size": [100, 1025]})", "size"},
      {R"({"type": "update", "size": [100.5, 100]})", "size"},
      {R"({"type": "update", "size": [100, 100, 3]})", "size"},
      {R"({"type": "update", "render": {"mode": "xray"}})", "render.mode"},
      {R"({"type": "update", "render": {"step": 0.01}})", "render.step"},
      {R"({"type": "update", "render": {"shading": 1}})", "render.shading"},
      {R"({"type": "update", "clip": {"min": [0, 0, 1.5]}})", "clip.min[2]"},
      {R"({"type": "update", "clip": {"box": []}})", "clip.box"},
      {R"({"type": "update", "seq": -1})", "seq"},
      {R"({"type": "update", "seq": 1.5})", "seq"},
      {R"({"type": "update", "interactive": "yes"})", "interactive"},
      {R"({"type": "update", "tf": {"points": [[0.5, 0, 0, 0, 0], [0.2, 1, 1, 1, 1]]}})",
       "points[1].x"},
      {R"({"type": "update", "tf": {"points": [[0, 0, 0, 0, 2]]}})", "points[0]"},
      {R"({"type": "update", "tf": {"window": [5, 5], "points": [[0, 0, 0, 0, 0]]}})", "window"},
      {R"({"type": "update", "tf": {"points": "many"}})", "points"},
      // a library type_error once escaped here and past the session's handler (fuzz_tf)
      {R"({"type": "update", "tf": {"name": 5, "points": [[0.5, 0, 0, 0, 0]]}})", "name"},
  };
  for (const auto& [text, field] : cases) {
    const std::string why = refusal(text);
    EXPECT_NE(why.find(field), std::string::npos) << text << " -> " << why;
  }
}

TEST(WebProtocol, RefusesOversizedDeepAndOverlongInput) {
  Limits limits;
  limits.maxMessageBytes = 100;
  EXPECT_NE(refusal(R"({"type":"update","camera":{"azimuth":1}})" + std::string(100, ' '), limits)
                .find("size"),
            std::string::npos);
  const std::string deep =
      R"({"type":"update","tf":{"points":)" + std::string(20, '[') + std::string(20, ']') + "}}";
  EXPECT_NE(refusal(deep).find("nesting"), std::string::npos);
  std::string many = R"({"type":"update","tf":{"points":[)";
  for (int i = 0; i <= Limits{}.maxTfPoints; ++i) {
    if (i) many += ',';
    many += '[';
    many += std::to_string(double(i) / 1000.0);
    many += ",0,0,0,0]";
  }
  many += "]}}";
  EXPECT_NE(refusal(many).find("tf.points"), std::string::npos);
}

TEST(WebProtocol, NestingDepthIgnoresBracketsInStrings) {
  EXPECT_EQ(jsonNestingDepth(R"({"a": "[[[[{{{{", "b": [1, {"c": []}]})"), 4);
  EXPECT_EQ(jsonNestingDepth(R"({"a": "\"[[[["})"), 1);
  EXPECT_EQ(jsonNestingDepth("plain"), 0);
}

TEST(WebProtocol, RandomJunkAndMutationsAreRefusedCleanly) {
  const unsigned seed = volcast::testing::testSeed();
  std::mt19937 rng(seed);
  const std::string valid = R"({"type":"update","seq":3,"interactive":true,"camera":{"azimuth":10,)"
                            R"("elevation":5,"distance":1.2,"pan":[0.1,0.2]},"size":[64,48],)"
                            R"("render":{"mode":"iso","step":0.5,"iso":100},"clip":{"min":[0,0,0],)"
                            R"("max":[1,1,0.5]},"tf":{"points":[[0,0,0,0,0],[1,1,1,1,1]]}})";
  ASSERT_NO_THROW(parseClientMessage(valid, {}));
  const std::string alphabet = "{}[]\",:0123456789.-eE truefalsnul\\\x01\xff\xc3";
  int accepted = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string s = valid;
    const int edits = 1 + int(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const size_t at = rng() % s.size();
      switch (rng() % 3) {
        case 0:
          s[at] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          s.erase(at, 1 + rng() % 8);
          break;
        default:
          s.insert(at, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    if (i % 3 == 0) {  // pure junk too
      s.resize(rng() % 200);
      for (char& c : s)
        c = char(rng() & 0xff);
    }
    try {
      parseClientMessage(s, {});
      ++accepted;
    } catch (const Error&) {
    } catch (const std::exception& e) {
      FAIL() << "seed " << seed << ": a non-volcast exception for input " << s << ": " << e.what();
    }
  }
  // Most mutations break something; some (a digit changed) are still valid messages.
  EXPECT_LT(accepted, 2500) << "seed " << seed;
}

TEST(WebProtocol, StateJsonRoundTripsThroughTheParser) {
  ViewState s;
  s.azimuth = -120;
  s.elevation = 33;
  s.distance = 2.5f;
  s.pan = {0.5f, -1};
  s.projection = Projection::Orthographic;
  s.width = 300;
  s.height = 200;
  s.mode = RenderMode::Iso;
  s.step = 1.25f;
  s.iso = 42;
  s.shading = false;
  s.clipMin = {0.1f, 0, 0.2f};
  s.clipMax = {1, 0.6f, 0.9f};
  s.tf = std::make_shared<const TransferFunction>(TransferFunction::preset("mri"));
  ViewState back;
  applyUpdate(back, parseClientMessage(stateJson(s), {}).update);
  EXPECT_EQ(back.azimuth, s.azimuth);
  EXPECT_EQ(back.elevation, s.elevation);
  EXPECT_EQ(back.distance, s.distance);
  EXPECT_EQ(back.pan, s.pan);
  EXPECT_EQ(back.projection, s.projection);
  EXPECT_EQ(back.width, s.width);
  EXPECT_EQ(back.height, s.height);
  EXPECT_EQ(back.mode, s.mode);
  EXPECT_EQ(back.step, s.step);
  EXPECT_EQ(back.iso, s.iso);
  EXPECT_EQ(back.shading, s.shading);
  EXPECT_EQ(back.clipMin, s.clipMin);
  EXPECT_EQ(back.clipMax, s.clipMax);
  ASSERT_TRUE(back.tf);
  EXPECT_EQ(back.tf->toJson(), s.tf->toJson());
}

TEST(WebProtocol, HelloCarriesVolumeHistogramPresetsAndLimits) {
  const Volume v = testing::sheppLogan(16);
  const Histogram h = computeHistogram(v, 32);
  ViewState s;
  HelloInfo info;
  info.volume = &v;
  info.volumeName = "phantom";
  info.histogram = &h;
  info.state = &s;
  info.backend = "cpu";
  const auto j = nlohmann::json::parse(helloJson(info));
  EXPECT_EQ(j["type"], "hello");
  EXPECT_EQ(j["volume"]["dims"], nlohmann::json({16, 16, 16}));
  EXPECT_EQ(j["histogram"]["counts"].size(), 32u);
  uint64_t total = 0;
  for (const auto& c : j["histogram"]["counts"])
    total += c.get<uint64_t>();
  EXPECT_EQ(total, v.voxelCount());
  EXPECT_EQ(j["presets"].size(), TransferFunction::presetNames().size());
  EXPECT_EQ(j["limits"]["maxSide"], Limits{}.maxSide);
  EXPECT_EQ(j["state"]["type"], "update");
}

TEST(WebProtocol, FramesPackAndUnpack) {
  FrameInfo f;
  f.frame = 9;
  f.inputSeq = 41;
  f.format = "jpeg";
  f.width = 20;
  f.height = 10;
  const std::vector<unsigned char> image = {1, 2, 3, 0, 255};
  const std::string m = packFrame(f, image);
  const UnpackedFrame u = unpackFrame(m);
  const auto h = nlohmann::json::parse(u.header);
  EXPECT_EQ(h["inputSeq"], 41);
  EXPECT_EQ(h["bytes"], 5);
  EXPECT_EQ(u.image, std::string("\x01\x02\x03\x00\xff", 5));
  EXPECT_THROW(unpackFrame("ab"), Error);
  EXPECT_THROW(unpackFrame(std::string("\xff\x00\x00\x00{}", 6)), Error);
}

TEST(WebProtocol, ErrorJsonSurvivesBytesThatAreNotUtf8) {
  const auto j = nlohmann::json::parse(errorJson("bad \xff\xfe text", 3));
  EXPECT_EQ(j["type"], "error");
  EXPECT_EQ(j["seq"], 3);
}

}  // namespace
}  // namespace volcast::web

namespace volcast::web {
namespace {

TEST(WebProtocol, TimeIsAStepOfTheServedSeries) {
  Limits series;
  series.timeSteps = 4;
  EXPECT_EQ(*parseClientMessage(R"({"type": "update", "time": 3})", series).update.time, 3);
  EXPECT_FALSE(parseClientMessage(R"({"type": "update"})", series).update.time);
  for (const char* bad :
       {R"({"type": "update", "time": 4})", R"({"type": "update", "time": -1})",
        R"({"type": "update", "time": 1.5})", R"({"type": "update", "time": "2"})"}) {
    try {
      parseClientMessage(bad, series);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("time: expected a step 0 .. 3"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(parseClientMessage(R"({"type": "update", "time": 1})", Limits{}), Error)
      << "one volume: only step 0";
  ViewState s;
  s.time = 2;
  ViewState back;
  applyUpdate(back, parseClientMessage(stateJson(s), series).update);
  EXPECT_EQ(back.time, 2);
}

}  // namespace
}  // namespace volcast::web
