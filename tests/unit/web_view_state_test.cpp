// A client's view state: updates merge or are refused whole; the camera's pan moves eye and
// target together across the view; coarse options scale the image and the step.
#include <gtest/gtest.h>

#include <cmath>

#include "server/view_state.h"
#include "volcast/error.h"
#include "volcast_testing/procedural.h"

namespace volcast::web {
namespace {

TEST(WebViewState, UpdatesMergeAndRefusalsChangeNothing) {
  ViewState s;
  StateUpdate u;
  u.azimuth = 80;
  u.clipMax = std::array<float, 3>{1, 1, 0.4f};
  applyUpdate(s, u);
  EXPECT_EQ(s.azimuth, 80);
  EXPECT_EQ(s.elevation, ViewState{}.elevation);
  EXPECT_EQ(s.clipMax[2], 0.4f);
  StateUpdate bad;
  bad.elevation = 10;
  bad.clipMin = std::array<float, 3>{0, 0, 0.4f};  // equal to the max set before
  EXPECT_THROW(applyUpdate(s, bad), Error);
  EXPECT_EQ(s.elevation, ViewState{}.elevation) << "a refused update was half applied";
  EXPECT_EQ(s.clipMin[2], 0.0f);
}

float length(std::array<float, 3> a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

TEST(WebViewState, PanShiftsEyeAndTargetAcrossTheView) {
  Volume v = testing::constantBox({20, 30, 10}, VoxelType::U8, 1);
  v.spacing = {1, 0.5f, 2};
  ViewState s;
  s.azimuth = 35;
  s.elevation = 25;
  s.distance = 1.3f;
  const Camera plain = Camera::orbit(v, 35, 25, 1.3f);
  const Camera same = makeCamera(v, s);
  EXPECT_EQ(same.eye, plain.eye);
  EXPECT_EQ(same.target, plain.target);
  s.pan = {0.5f, -0.25f};
  const Camera panned = makeCamera(v, s);
  std::array<float, 3> dEye{}, dTarget{}, forward{};
  for (int a = 0; a < 3; ++a) {
    dEye[a] = panned.eye[a] - plain.eye[a];
    dTarget[a] = panned.target[a] - plain.target[a];
    forward[a] = plain.target[a] - plain.eye[a];
  }
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(dEye[a], dTarget[a], 1e-4f);
  const float dot = dEye[0] * forward[0] + dEye[1] * forward[1] + dEye[2] * forward[2];
  EXPECT_NEAR(dot / (length(dEye) * length(forward)), 0.0f, 1e-5f) << "pan is not across the view";
  // Radius of the box (19 x 14.5 x 18 world units) times |pan|.
  const float radius = 0.5f * std::sqrt(19.f * 19.f + 14.5f * 14.5f + 18.f * 18.f);
  EXPECT_NEAR(length(dEye), radius * std::sqrt(0.25f + 0.0625f), 1e-3f);
}

TEST(WebViewState, CoarseOptionsDivideTheSizeAndScaleTheStep) {
  const Volume v = testing::sheppLogan(16);
  ViewState s;
  s.width = 512;
  s.height = 301;
  s.step = 0.5f;
  s.clipMin = {0.25f, 0, 0};
  const RenderOptions full = makeOptions(v, s);
  EXPECT_EQ(full.width, 512);
  EXPECT_EQ(full.height, 301);
  EXPECT_EQ(full.stepVoxels, 0.5f);
  EXPECT_EQ(full.clipMin[0], 0.25f);
  const RenderOptions coarse = makeOptions(v, s, 3, 2.0f);
  EXPECT_EQ(coarse.width, 171);  // rounded up
  EXPECT_EQ(coarse.height, 101);
  EXPECT_EQ(coarse.stepVoxels, 1.0f);
  EXPECT_NO_THROW(coarse.validate());
}

TEST(WebViewState, IsoDefaultsToTheMiddleOfTheWindow) {
  const Volume v = testing::randomVolume({8, 8, 8}, VoxelType::U8, 5, 20, 220);
  const ValueRange r = v.valueRange();
  ViewState s;
  s.mode = RenderMode::Iso;
  EXPECT_NEAR(makeOptions(v, s).isoValue, 0.5 * (r.min + r.max), 1e-4f);
  s.tf = std::make_shared<const TransferFunction>(
      TransferFunction({{0, 1, 1, 1, 1}}, std::pair{100.f, 200.f}));
  EXPECT_NEAR(makeOptions(v, s).isoValue, 150.0f, 1e-4f);
  s.iso = 60;
  EXPECT_EQ(makeOptions(v, s).isoValue, 60.0f);
}

}  // namespace
}  // namespace volcast::web
