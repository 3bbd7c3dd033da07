#include "cpu/box_footprint.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/screen_projection.h"

namespace volcast::cpu {

core::PixelRect boxFootprint(const core::FrameParams& f) {
  const core::CameraFrame& c = f.camera;
  const core::PixelRect whole{0, 0, c.width, c.height};
  const core::Aabb& b = f.march.box;
  // Index space to world: the inverse of toIndexSpace's (p - origin) * invSpacing.
  auto world = [&](core::Vec3 p) {
    return std::array<double, 3>{f.volumeOrigin.x + p.x / double(f.invSpacing.x),
                                 f.volumeOrigin.y + p.y / double(f.invSpacing.y),
                                 f.volumeOrigin.z + p.z / double(f.invSpacing.z)};
  };
  const BoxCorners corners = boxCorners(world(b.lo), world(b.hi));
  const ScreenProjection sp = screenProjection(c, reachOf(c, corners));
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& w : corners) {
    double px, py;  // generateRay's image coordinates: pixel x's centre is at x + 0.5
    if (!projectToPixel(sp, w, px, py, c.width, c.height)) return whole;  // behind the eye
    if (!std::isfinite(px) || !std::isfinite(py)) return whole;
    x0 = std::min(x0, px - 0.5);
    x1 = std::max(x1, px - 0.5);
    y0 = std::min(y0, py - 0.5);
    y1 = std::max(y1, py - 0.5);
  }
  constexpr double kMargin = 1.0;  // pixels; float rounding of the rays is ~1e-4 pixel
  auto lo = [](double v, int n) {
    return int(std::clamp(std::floor(v - kMargin), 0.0, double(n)));
  };
  auto hi = [](double v, int n) {
    return int(std::clamp(std::ceil(v + kMargin) + 1, 0.0, double(n)));
  };
  return core::PixelRect{lo(x0, c.width), lo(y0, c.height), hi(x1, c.width), hi(y1, c.height)};
}

}  // namespace volcast::cpu
