// The camera as OpenGL-style matrices, for IceT to find the pixels a brick can cover
// (icetBoundingBox + the projection) and for the CPU fast path's box footprint: column-major, world
// -> eye -> clip space, with the image's row 0 at the top (y flipped), so that IceT's viewport rows
// are volcast's rows. MPI-free.
#pragma once

#include <array>

#include "core/camera_frame.h"

namespace volcast {

struct ScreenProjection {
  std::array<double, 16> modelview{}, projection{};
  double nearPlane = 0, farPlane = 0;
};

// Near and far enclose everything within `reach` (world units) of the eye.
ScreenProjection screenProjection(const core::CameraFrame& camera, double reach);

// The eight corners of the world box [lo, hi] (corner i takes hi on axis a where bit a is set),
// and the farthest of them from the eye: the reach a projection of the box needs.
using BoxCorners = std::array<std::array<double, 3>, 8>;
BoxCorners boxCorners(const std::array<double, 3>& lo, const std::array<double, 3>& hi);
double reachOf(const core::CameraFrame& camera, const BoxCorners& corners);

// Where a world point lands in the image, in pixels (x right, y down from the top; a pixel's
// centre is at +0.5), through the matrices; false behind the near plane.
bool projectToPixel(const ScreenProjection& p, const std::array<double, 3>& world, double& px,
                    double& py, int width, int height);

}  // namespace volcast
