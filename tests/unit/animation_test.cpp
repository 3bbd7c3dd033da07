// A movie's timeline (volcast/animation.h): turntable angles, time ranges spread over the frames,
// keyframed orbits, TF keys blended exactly, and the JSON script with its bounds.
#include <gtest/gtest.h>

#include "volcast/animation.h"
#include "volcast/json_limits.h"

namespace volcast {
namespace {

TransferFunction windowed(const std::string& preset, float lo, float hi) {
  TransferFunction tf = TransferFunction::preset(preset);
  tf.window = std::pair<float, float>{lo, hi};
  return tf;
}

const OrbitKey kCamera{0, 30, 20, 1.5};

TEST(Animation, TurntableStepsTheAzimuthFromTheCamera) {
  AnimationSpec s;
  s.turntableDegrees = 360;
  s.frames = 8;
  const AnimationPlan p(s, 1, kCamera, windowed("grayscale", 0, 1));
  EXPECT_EQ(p.frames(), 8);
  EXPECT_DOUBLE_EQ(p.camera(0).azimuth, 30);
  EXPECT_DOUBLE_EQ(p.camera(2).azimuth, 120);
  EXPECT_DOUBLE_EQ(p.camera(7).azimuth, 30 + 315);  // a loop: no repeated frame
  EXPECT_DOUBLE_EQ(p.camera(5).elevation, 20);
  EXPECT_DOUBLE_EQ(p.camera(5).distance, 1.5);
  EXPECT_EQ(p.step(7), 0);
  EXPECT_DOUBLE_EQ(p.fps(), 24);
}

TEST(Animation, ASeriesPlaysEveryStepByDefaultAndRangesSpreadOverTheFrames) {
  const TransferFunction tf = windowed("grayscale", 0, 1);
  const AnimationPlan all(AnimationSpec{}, 5, kCamera, tf);
  EXPECT_EQ(all.frames(), 5);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(all.step(i), i);
  AnimationSpec slow;
  slow.timeRange = std::pair<int64_t, int64_t>{1, 3};
  slow.frames = 6;  // two frames per step
  const AnimationPlan p(slow, 5, kCamera, tf);
  const int64_t want[6] = {1, 1, 2, 2, 3, 3};
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(p.step(i), want[i]) << i;
  AnimationSpec back;
  back.timeRange = std::pair<int64_t, int64_t>{4, 0};
  const AnimationPlan b(back, 5, kCamera, tf);
  EXPECT_EQ(b.frames(), 5);
  EXPECT_EQ(b.step(0), 4);
  EXPECT_EQ(b.step(4), 0);
  AnimationSpec beyond;
  beyond.time = 5;
  EXPECT_THROW(AnimationPlan(beyond, 5, kCamera, tf), Error);
  EXPECT_EQ(AnimationPlan(AnimationSpec{}, 1, kCamera, tf).frames(), 60);
  AnimationSpec none;
  none.frames = 0;  // library callers get the flags' checks
  EXPECT_THROW(AnimationPlan(none, 5, kCamera, tf), Error);
}

TEST(Animation, OrbitKeysAreLinearBetweenAndHeldOutside) {
  AnimationSpec s;
  s.frames = 30;
  s.orbit = {{10, 0, 0, 1}, {20, 90, 40, 2}};
  const AnimationPlan p(s, 1, kCamera, windowed("grayscale", 0, 1));
  EXPECT_DOUBLE_EQ(p.camera(0).azimuth, 0);
  EXPECT_DOUBLE_EQ(p.camera(15).azimuth, 45);
  EXPECT_DOUBLE_EQ(p.camera(15).elevation, 20);
  EXPECT_DOUBLE_EQ(p.camera(15).distance, 1.5);
  EXPECT_DOUBLE_EQ(p.camera(29).azimuth, 90);
}

TEST(Animation, TfKeysBlendExactlyAndAreThemselvesAtTheKeys) {
  const TransferFunction a({{0, 0, 0, 0, 0}, {1, 1, 0, 0, 1}}, std::nullopt, "a");
  const TransferFunction b({{0, 0, 0, 0, 0}, {0.5f, 0, 1, 0, 0.5f}, {1, 0, 0, 1, 0}},
                           std::pair<float, float>{100, 300}, "b");
  const TransferFunction mid = blendTransferFunctions(a, b, 0.5, {0, 100});
  ASSERT_EQ(mid.points().size(), 3u);
  const ControlPoint m = mid.evaluate(0.5f);
  EXPECT_FLOAT_EQ(m.r, 0.25f);  // a at 0.5: (0.5, 0, 0, 0.5); b: (0, 1, 0, 0.5)
  EXPECT_FLOAT_EQ(m.g, 0.5f);
  EXPECT_FLOAT_EQ(m.a, 0.5f);
  EXPECT_FLOAT_EQ(mid.window->first, 50);
  EXPECT_FLOAT_EQ(mid.window->second, 200);
  const TransferFunction atA = blendTransferFunctions(a, b, 0, {0, 100});
  EXPECT_EQ(atA.points().size(), 2u);
  EXPECT_EQ(atA.window->second, 100);

  AnimationSpec s;
  s.frames = 11;
  s.tfKeys = {{0, a}, {10, b}};
  const AnimationPlan p(s, 1, kCamera, windowed("grayscale", 0, 100));
  EXPECT_FLOAT_EQ(p.tf(5).evaluate(0.5f).g, 0.5f);
  EXPECT_EQ(p.tf(10).name(), "b");
}

TEST(AnimationScript, ReadsEveryFieldAndFlagsOverrideIt) {
  const AnimationSpec s = parseAnimationScript(R"({"frames": 12, "fps": 29.97, "time": [0, 3],
      "camera": {"keys": [[0, 30, 20], [11, 120, 40, 1.2]]},
      "tf": [{"frame": 0, "tf": "cool-warm", "window": [0, 200]},
             {"frame": 11, "tf": {"points": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 0.5]]}}]})",
                                               "movie.json");
  EXPECT_EQ(*s.frames, 12);
  EXPECT_DOUBLE_EQ(*s.fps, 29.97);
  EXPECT_EQ(s.timeRange->second, 3);
  ASSERT_EQ(s.orbit.size(), 2u);
  EXPECT_DOUBLE_EQ(s.orbit[1].distance, 1.2);
  ASSERT_EQ(s.tfKeys.size(), 2u);
  EXPECT_EQ(s.tfKeys[0].tf.window->second, 200);
  AnimationSpec flags;
  flags.turntableDegrees = 90;
  flags.time = 2;
  const AnimationSpec m = mergeAnimationSpecs(s, flags);
  EXPECT_TRUE(m.orbit.empty());
  EXPECT_FALSE(m.timeRange);
  EXPECT_EQ(*m.time, 2);
  EXPECT_EQ(*m.frames, 12);
}

void expectRefused(const std::string& text, const std::string& part) {
  try {
    parseAnimationScript(text, "movie.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    EXPECT_NE(std::string(e.what()).find("movie.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(AnimationScript, RefusesWhatIsWrongNamingTheField) {
  expectRefused(R"({"frame": 12})", "frame");  // a typo is no silent default
  expectRefused(R"({"frames": 0})", "frames");
  expectRefused(R"({"frames": 2.5})", "frames");
  expectRefused(R"({"fps": -1})", "fps");
  expectRefused(R"({"time": -1})", "time");
  expectRefused(R"({"camera": {"turntable": 90, "keys": [[0, 0, 0]]}})", "camera");
  expectRefused(R"({"camera": {"keys": [[5, 0, 0], [5, 1, 1]]}})", "camera.keys[1].frame");
  expectRefused(R"({"camera": {"keys": [[0, 0, 0, 0]]}})", "distance");
  expectRefused(R"({"tf": [{"frame": 0}]})", "tf[0]");
  expectRefused(R"({"tf": [{"frame": 0, "tf": "no-such-preset"}]})", "tf[0].tf");
  expectRefused(R"({"frames": 1e999})", "1e999");
  expectRefused(std::string(kMaxJsonDepth + 1, '['), "nesting");
  expectRefused("[1, 2]", "an object");
}

}  // namespace
}  // namespace volcast
