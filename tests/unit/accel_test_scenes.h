// Random transfer functions, cameras and options for the empty-space-skipping tests.
#pragma once

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "volcast/camera.h"
#include "volcast/render_options.h"
#include "volcast/transfer_function.h"
#include "volcast/volume.h"

namespace volcast::testing {

// 2..6 control points; about a third of them fully transparent, so the TF has empty bands
// inside as well as at the ends.
inline TransferFunction randomTf(std::mt19937& rng, bool withWindow, const Volume& v) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = 2 + int(rng() % 5);
  std::vector<float> xs;
  for (int i = 0; i < n; ++i)
    xs.push_back(u(rng));
  std::sort(xs.begin(), xs.end());
  xs.front() = 0.0f;
  std::vector<ControlPoint> pts;
  for (float x : xs) {
    if (!pts.empty() && x <= pts.back().x + 1e-3f) continue;
    const bool clear = u(rng) < 0.35f;
    pts.push_back({x, u(rng), u(rng), u(rng), clear ? 0.0f : 0.02f + 0.6f * u(rng)});
  }
  std::optional<std::pair<float, float>> window;
  if (withWindow) {
    const ValueRange r = v.valueRange();
    const float w = float(r.max - r.min) + 1.0f;
    const float lo = float(r.min) + w * (u(rng) * 0.6f - 0.2f);
    window = std::pair<float, float>{lo, lo + w * (0.2f + 0.8f * u(rng))};
  }
  return TransferFunction(pts, window, "random");
}

// Orbit cameras at random angles and distances (some close enough to put the eye inside the
// bounding sphere), perspective or orthographic.
inline Camera randomOrbitCamera(std::mt19937& rng, const Volume& v) {
  std::uniform_real_distribution<float> az(-180.0f, 180.0f), el(-85.0f, 85.0f), dist(0.35f, 1.6f),
      fov(10.0f, 70.0f);
  const bool ortho = rng() % 4 == 0;
  return Camera::orbit(v, az(rng), el(rng), dist(rng),
                       ortho ? Projection::Orthographic : Projection::Perspective, fov(rng));
}

// The eye inside the volume looking in a random direction.
inline Camera insideCamera(std::mt19937& rng, const Volume& v) {
  const WorldBox b = worldBox(v);
  std::uniform_real_distribution<float> u(0.2f, 0.8f), d(-1.0f, 1.0f);
  std::array<float, 3> eye, target;
  for (int a = 0; a < 3; ++a) {
    eye[a] = b.lo[a] + u(rng) * (b.hi[a] - b.lo[a]);
    target[a] = eye[a] + d(rng);
  }
  Camera c = Camera::lookAt(eye, target, {0, 0, 1}, 60.0f);
  return c;
}

// Orthographic view along +y whose pixel rays run exactly through voxel columns x = 0..nx-1,
// z = 0..nz-1: the outermost rays graze the faces x = 0, x = nx - 1, z = 0, z = nz - 1.
// Needs an image of nx x nz pixels and cubic spacing 1.
inline Camera grazingOrthoCamera(const Volume& v) {
  const Dims d = v.dims();
  Camera c;
  c.projection = Projection::Orthographic;
  c.eye = {0.5f * float(d.x - 1), -5.0f, 0.5f * float(d.z - 1)};
  c.target = {c.eye[0], 0.0f, c.eye[2]};
  c.up = {0, 0, 1};
  c.orthoHeight = float(d.z);
  return c;
}

// Perspective eye on the plane of the top face z = nz - 1, looking along it: the middle image
// row grazes the face.
inline Camera grazingPerspectiveCamera(const Volume& v) {
  const WorldBox b = worldBox(v);
  Camera c;
  c.eye = {0.5f * (b.lo[0] + b.hi[0]), b.lo[1] - 0.7f * (b.hi[1] - b.lo[1]), b.hi[2]};
  c.target = {c.eye[0], b.hi[1], b.hi[2]};
  c.up = {0, 0, 1};
  c.fovYDegrees = 50.0f;
  return c;
}

inline RenderMode randomMode(std::mt19937& rng) {
  const int m = int(rng() % 3);
  return m == 0 ? RenderMode::Dvr : (m == 1 ? RenderMode::Mip : RenderMode::Iso);
}

}  // namespace volcast::testing
