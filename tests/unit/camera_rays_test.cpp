// Camera rays: the centre ray hits the target, edge and corner rays leave at the field-of-view
// angles, orthographic rays are parallel, the orbit frames the volume's bounding sphere.
#include <gtest/gtest.h>

#include <cmath>

#include "core/camera_frame.h"
#include "model/frame_setup.h"
#include "volcast/camera.h"
#include "volcast/error.h"

namespace volcast {
namespace {

using core::make3;
using core::Vec3;

constexpr float kDeg = 3.14159265358979f / 180.0f;

Vec3 v3(const std::array<float, 3>& a) {
  return make3(a[0], a[1], a[2]);
}

float angleBetween(Vec3 a, Vec3 b) {
  return std::acos(std::clamp(core::dot(core::normalize(a), core::normalize(b)), -1.0f, 1.0f));
}

// Distance from point p to the line of ray r.
float distanceToRay(const core::Ray& r, Vec3 p) {
  const Vec3 d = p - r.origin;
  return core::length(d - r.dir * core::dot(d, r.dir));
}

TEST(CameraRays, CentreRayHitsTheTargetAndEdgeRaysLeaveAtTheFieldOfView) {
  const Camera cam = Camera::lookAt({3, -7, 2}, {0.5f, 1, -1}, {0, 0, 1}, 40.0f);
  const int w = 320, h = 200;
  const core::CameraFrame f = makeCameraFrame(cam, w, h);
  const Vec3 forward = v3(cam.target) - v3(cam.eye);
  const core::Ray centre = core::generateRay(f, w / 2.0f, h / 2.0f);
  EXPECT_LT(distanceToRay(centre, v3(cam.target)), 1e-5f);
  EXPECT_NEAR(core::length(centre.dir), 1.0f, 1e-6f);
  const float half = 20.0f * kDeg, aspect = float(w) / h;
  // Top and bottom edge centres: half the vertical field of view.
  EXPECT_NEAR(angleBetween(core::generateRay(f, w / 2.0f, 0).dir, forward), half, 1e-5f);
  EXPECT_NEAR(angleBetween(core::generateRay(f, w / 2.0f, float(h)).dir, forward), half, 1e-5f);
  // Left edge: the horizontal half angle follows from the aspect ratio.
  const float halfX = std::atan(aspect * std::tan(half));
  EXPECT_NEAR(angleBetween(core::generateRay(f, 0, h / 2.0f).dir, forward), halfX, 1e-5f);
  // Corners.
  const float halfDiag = std::atan(std::sqrt(1 + aspect * aspect) * std::tan(half));
  for (auto [px, py] : {std::pair{0.0f, 0.0f}, {float(w), 0.0f}, {0.0f, float(h)}}) {
    EXPECT_NEAR(angleBetween(core::generateRay(f, px, py).dir, forward), halfDiag, 1e-5f);
  }
}

TEST(CameraRays, ImageAxesFollowUpAndRight) {
  const Camera cam = Camera::lookAt({0, -5, 0}, {0, 0, 0}, {0, 0, 1});
  const core::CameraFrame f = makeCameraFrame(cam, 64, 64);
  // Row 0 is the top: its rays lean towards +z (up); column 0 leans towards -x (left).
  EXPECT_GT(core::generateRay(f, 32, 0).dir.z, 0.1f);
  EXPECT_LT(core::generateRay(f, 0, 32).dir.x, -0.1f);
  EXPECT_NEAR(core::dot(f.right, f.up), 0.0f, 1e-6f);
  EXPECT_NEAR(core::dot(f.right, f.forward), 0.0f, 1e-6f);
  EXPECT_NEAR(core::dot(f.up, f.forward), 0.0f, 1e-6f);
}

TEST(CameraRays, OrthographicRaysAreParallelAndSpanTheViewHeight) {
  Camera cam = Camera::lookAt({1, 2, 10}, {1, 2, 0}, {0, 1, 0});
  cam.projection = Projection::Orthographic;
  cam.orthoHeight = 6.0f;
  const int w = 90, h = 60;
  const core::CameraFrame f = makeCameraFrame(cam, w, h);
  const core::Ray top = core::generateRay(f, w / 2.0f, 0);
  const core::Ray bottom = core::generateRay(f, w / 2.0f, float(h));
  const core::Ray left = core::generateRay(f, 0, h / 2.0f);
  for (const core::Ray& r : {top, bottom, left, core::pixelRay(f, 17, 41)}) {
    EXPECT_NEAR(r.dir.x, 0.0f, 1e-6f);
    EXPECT_NEAR(r.dir.y, 0.0f, 1e-6f);
    EXPECT_NEAR(r.dir.z, -1.0f, 1e-6f);
  }
  EXPECT_NEAR(core::length(top.origin - bottom.origin), 6.0f, 1e-5f);
  EXPECT_NEAR(core::length(left.origin - v3(cam.eye)), 0.5f * 6.0f * w / h, 1e-5f);
  EXPECT_LT(distanceToRay(core::generateRay(f, w / 2.0f, h / 2.0f), v3(cam.target)), 1e-5f);
}

TEST(CameraRays, OrbitCirclesTheVolumeCentreAndFramesItsBoundingSphere) {
  Volume v = Volume::allocate({65, 33, 17}, VoxelType::U8);
  v.spacing = {1.0f, 2.0f, 3.0f};
  v.origin = {-10, 5, 2};
  const Vec3 centre = make3(-10 + 32, 5 + 32, 2 + 24);
  const float radius = std::sqrt(32.0f * 32 + 32.0f * 32 + 24.0f * 24);
  const float fov = 30.0f;
  for (float az : {0.0f, 90.0f, 200.0f}) {
    for (float el : {-40.0f, 0.0f, 35.0f, 90.0f}) {
      const Camera cam = Camera::orbit(v, az, el, 1.0f, Projection::Perspective, fov);
      EXPECT_LT(core::length(v3(cam.target) - centre), 1e-4f);
      const float dist = core::length(v3(cam.eye) - centre);
      EXPECT_NEAR(dist, radius / std::sin(0.5f * fov * kDeg), 1e-2f);
      EXPECT_NEAR(std::asin((cam.eye[2] - centre.z) / dist), el * kDeg, 1e-4f);
      // Distance 1: the top edge ray just touches the bounding sphere.
      const core::CameraFrame f = makeCameraFrame(cam, 100, 100);
      EXPECT_NEAR(distanceToRay(core::generateRay(f, 50, 0), centre), radius, 1e-2f);
    }
  }
  // Azimuth 0 looks along +y (eye on the -y side); 90 looks along -x.
  EXPECT_LT(Camera::orbit(v, 0, 0).eye[1], centre.y - 1);
  EXPECT_GT(Camera::orbit(v, 90, 0).eye[0], centre.x + 1);
  // Distance scales the eye distance; orthographic views get the sphere's diameter as height.
  const Camera far = Camera::orbit(v, 10, 10, 2.0f, Projection::Orthographic);
  EXPECT_NEAR(core::length(v3(far.eye) - centre), 2 * radius / std::sin(15 * kDeg), 2e-2f);
  EXPECT_NEAR(far.orthoHeight, 2 * 2 * radius, 1e-3f);
}

TEST(CameraRays, BadCamerasAreRefusedWithAMessage) {
  EXPECT_THROW(makeCameraFrame(Camera::lookAt({1, 1, 1}, {1, 1, 1}), 8, 8), Error);
  try {
    makeCameraFrame(Camera::lookAt({0, -1, 0}, {0, 0, 0}, {0, 0, 1}, 190.0f), 8, 8);
    FAIL() << "a 190 degree field of view was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field of view"), std::string::npos) << e.what();
  }
  // Up parallel to the view direction still gives an orthonormal frame.
  const core::CameraFrame f =
      makeCameraFrame(Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 0, 1}), 8, 8);
  EXPECT_NEAR(core::length(f.right), 1.0f, 1e-6f);
  EXPECT_NEAR(core::dot(f.right, f.forward), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace volcast
