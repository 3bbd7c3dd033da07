// The camera as the kernels see it: an orthonormal frame and the image plane, rays per pixel.
#pragma once

#include "core/ray.h"

namespace volcast::core {

struct CameraFrame {
  Vec3 eye;
  Vec3 right;    // image +x
  Vec3 up;       // image -y (row 0 is the top)
  Vec3 forward;  // viewing direction
  float tanHalfFovY = 0.27f;
  float aspect = 1.0f;        // width / height
  float orthoHalfHeight = 1;  // world units, orthographic only
  int orthographic = 0;
  int width = 1;
  int height = 1;
};

// Ray through the point (px, py) of the image, in pixels: (x + 0.5, y + 0.5) is a pixel centre.
VOLCAST_HDI Ray generateRay(const CameraFrame& c, float px, float py) {
  const float sx = (2.0f * px / float(c.width) - 1.0f) * c.aspect;
  const float sy = 1.0f - 2.0f * py / float(c.height);
  if (c.orthographic) {
    const Vec3 o = c.eye + c.right * (sx * c.orthoHalfHeight) + c.up * (sy * c.orthoHalfHeight);
    return Ray{o, c.forward};
  }
  const Vec3 d = c.forward + c.right * (sx * c.tanHalfFovY) + c.up * (sy * c.tanHalfFovY);
  return Ray{c.eye, normalize(d)};
}

VOLCAST_HDI Ray pixelRay(const CameraFrame& c, int x, int y) {
  return generateRay(c, float(x) + 0.5f, float(y) + 0.5f);
}

// Deterministic per-pixel offset in [0,1) for jittered ray starts (a 32-bit integer hash).
VOLCAST_HDI float pixelJitter(int x, int y, unsigned seed) {
  unsigned h = unsigned(x) * 0x8da6b343u ^ unsigned(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return float(h >> 8) * (1.0f / 16777216.0f);
}

}  // namespace volcast::core
