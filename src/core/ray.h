// A ray in world space and its image in the volume's index space.
#pragma once

#include "core/vec.h"

namespace volcast::core {

// dir is unit length in world space, so t measures world distance from the origin.
struct Ray {
  Vec3 origin;
  Vec3 dir;
};

VOLCAST_HDI Vec3 pointAt(const Ray& r, float t) {
  return r.origin + r.dir * t;
}

// Index space: voxel centres at integer coordinates, world = volumeOrigin + index * spacing.
// The same t parameter holds in both spaces, because the map is affine.
VOLCAST_HDI Ray toIndexSpace(const Ray& world, Vec3 volumeOrigin, Vec3 invSpacing) {
  return Ray{(world.origin - volumeOrigin) * invSpacing, world.dir * invSpacing};
}

}  // namespace volcast::core
