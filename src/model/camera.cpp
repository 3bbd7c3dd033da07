#include "volcast/camera.h"

#include <cmath>

namespace volcast {

WorldBox worldBox(const Volume& v) {
  const Dims d = v.dims();
  const int64_t n[3] = {d.x, d.y, d.z};
  WorldBox b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = v.origin[a];
    b.hi[a] = v.origin[a] + float(std::max<int64_t>(n[a] - 1, 0)) * v.spacing[a];
  }
  return b;
}

Camera Camera::lookAt(std::array<float, 3> eye, std::array<float, 3> target,
                      std::array<float, 3> up, float fovYDegrees) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.up = up;
  c.fovYDegrees = fovYDegrees;
  return c;
}

Camera Camera::orbit(const Volume& v, float azimuthDegrees, float elevationDegrees, float distance,
                     Projection projection, float fovYDegrees) {
  const WorldBox b = worldBox(v);
  float centre[3], radius2 = 0;
  for (int a = 0; a < 3; ++a) {
    centre[a] = 0.5f * (b.lo[a] + b.hi[a]);
    const float h = 0.5f * (b.hi[a] - b.lo[a]);
    radius2 += h * h;
  }
  const float radius = std::max(std::sqrt(radius2), 1e-6f);
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  const float az = azimuthDegrees * kDeg, el = elevationDegrees * kDeg;
  const float halfFov = 0.5f * fovYDegrees * kDeg;
  // The distance at which the bounding sphere just fits the vertical field of view.
  const float fit = radius / std::sin(halfFov);
  const float r = fit * distance;
  const float dir[3] = {std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)};
  Camera c;
  c.target = {centre[0], centre[1], centre[2]};
  c.eye = {centre[0] + r * dir[0], centre[1] + r * dir[1], centre[2] + r * dir[2]};
  // Near the poles z-up degenerates: use the azimuth's forward direction as up instead.
  c.up = std::fabs(std::sin(el)) > 0.999f ? std::array<float, 3>{-std::sin(az), std::cos(az), 0.0f}
                                          : std::array<float, 3>{0.0f, 0.0f, 1.0f};
  c.fovYDegrees = fovYDegrees;
  c.projection = projection;
  c.orthoHeight = 2.0f * radius * distance;
  return c;
}

}  // namespace volcast
