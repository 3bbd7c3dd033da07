#include "cpu/box_footprint.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace volcast::cpu {

namespace {

using D3 = std::array<double, 3>;

D3 d3(core::Vec3 v) {
  return {v.x, v.y, v.z};
}
double det(const D3& a, const D3& b, const D3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

// v = l forward + m right + n up (Cramer's rule): generateRay's rays are forward + right a +
// up b (perspective: a point is on the ray of (a, b) = (m, n) / l; orthographic: of (m, n)).
bool solve(const core::CameraFrame& c, const D3& v, double& l, double& m, double& n) {
  const D3 f = d3(c.forward), r = d3(c.right), u = d3(c.up);
  const double d = det(f, r, u);
  if (!(std::abs(d) > 1e-12)) return false;
  l = det(v, r, u) / d;
  m = det(f, v, u) / d;
  n = det(f, r, v) / d;
  return true;
}

}  // namespace

core::PixelRect boxFootprint(const core::FrameParams& f) {
  const core::CameraFrame& c = f.camera;
  const core::PixelRect whole{0, 0, c.width, c.height};
  const double scale = c.orthographic ? double(c.orthoHalfHeight) : double(c.tanHalfFovY);
  if (!(scale > 0) || !(c.aspect > 0)) return whole;
  const core::Aabb& b = f.march.box;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const double ix = corner & 1 ? b.hi.x : b.lo.x, iy = corner & 2 ? b.hi.y : b.lo.y,
                 iz = corner & 4 ? b.hi.z : b.lo.z;
    // Index space to world: the inverse of toIndexSpace's (p - origin) * invSpacing.
    const D3 v{f.volumeOrigin.x + ix / f.invSpacing.x - c.eye.x,
               f.volumeOrigin.y + iy / f.invSpacing.y - c.eye.y,
               f.volumeOrigin.z + iz / f.invSpacing.z - c.eye.z};
    double l, m, n;
    if (!solve(c, v, l, m, n)) return whole;
    if (!c.orthographic) {
      if (!(l > 1e-6 * std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))) return whole;
      m /= l;
      n /= l;
    }
    // generateRay: sx = (2 px / width - 1) aspect, sy = 1 - 2 py / height, px = x + 0.5.
    const double px = (m / scale / c.aspect + 1) * 0.5 * c.width - 0.5;
    const double py = (1 - n / scale) * 0.5 * c.height - 0.5;
    if (!std::isfinite(px) || !std::isfinite(py)) return whole;
    x0 = std::min(x0, px);
    x1 = std::max(x1, px);
    y0 = std::min(y0, py);
    y1 = std::max(y1, py);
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
