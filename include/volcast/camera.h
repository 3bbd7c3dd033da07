// Perspective or orthographic camera in world space.
#pragma once

#include <array>

#include "volcast/volume.h"

namespace volcast {

enum class Projection { Perspective, Orthographic };

struct Camera {
  std::array<float, 3> eye{0, -3, 0};
  std::array<float, 3> target{0, 0, 0};
  std::array<float, 3> up{0, 0, 1};
  float fovYDegrees = 30.0f;  // perspective
  float orthoHeight = 2.0f;   // orthographic: world height of the view
  Projection projection = Projection::Perspective;

  static Camera lookAt(std::array<float, 3> eye, std::array<float, 3> target,
                       std::array<float, 3> up = {0, 0, 1}, float fovYDegrees = 30.0f);

  // Orbit about the volume's centre, z up. azimuth 0 looks along +y (eye on the -y side),
  // 90 looks along -x; elevation lifts the eye towards +z. distance 1 frames the volume's
  // bounding sphere exactly; larger is farther.
  static Camera orbit(const Volume& v, float azimuthDegrees, float elevationDegrees,
                      float distance = 1.0f, Projection projection = Projection::Perspective,
                      float fovYDegrees = 30.0f);
};

// World-space bounding box of the sampled domain (voxel centres 0..n-1).
struct WorldBox {
  std::array<float, 3> lo, hi;
};
WorldBox worldBox(const Volume& v);

}  // namespace volcast
