#include "server/view_state.h"

#include <algorithm>
#include <cmath>

#include "volcast/error.h"

namespace volcast::web {

namespace {
std::array<float, 3> sub(std::array<float, 3> a, std::array<float, 3> b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
std::array<float, 3> cross(std::array<float, 3> a, std::array<float, 3> b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::array<float, 3> normalized(std::array<float, 3> a) {
  const float n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return n > 0 ? std::array<float, 3>{a[0] / n, a[1] / n, a[2] / n} : a;
}
}  // namespace

void applyUpdate(ViewState& state, const StateUpdate& u) {
  ViewState s = state;
  if (u.azimuth) s.azimuth = *u.azimuth;
  if (u.elevation) s.elevation = *u.elevation;
  if (u.distance) s.distance = *u.distance;
  if (u.pan) s.pan = *u.pan;
  if (u.projection) s.projection = *u.projection;
  if (u.fov) s.fov = *u.fov;
  if (u.size) {
    s.width = (*u.size)[0];
    s.height = (*u.size)[1];
  }
  if (u.mode) s.mode = *u.mode;
  if (u.step) s.step = *u.step;
  if (u.iso) s.iso = *u.iso;
  if (u.shading) s.shading = *u.shading;
  if (u.clipMin) s.clipMin = *u.clipMin;
  if (u.clipMax) s.clipMax = *u.clipMax;
  if (u.tf) s.tf = u.tf;
  if (u.time) s.time = *u.time;
  for (int i = 0; i < 3; ++i) {
    if (!(s.clipMin[i] < s.clipMax[i])) {
      throw Error(ErrorKind::Usage,
                  std::string("clip: ") + "xyz"[i] + ": expected min < max, found min " +
                      std::to_string(s.clipMin[i]) + ", max " + std::to_string(s.clipMax[i]));
    }
  }
  state = std::move(s);
}

Camera makeCamera(const Volume& volume, const ViewState& s) {
  Camera c = Camera::orbit(volume, s.azimuth, s.elevation, s.distance, s.projection, s.fov);
  if (s.pan[0] != 0 || s.pan[1] != 0) {
    const WorldBox b = worldBox(volume);
    const auto e = sub(b.hi, b.lo);
    const float radius = std::max(0.5f * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), 1e-6f);
    const auto forward = normalized(sub(c.target, c.eye));
    auto right = cross(forward, c.up);
    if (std::sqrt(right[0] * right[0] + right[1] * right[1] + right[2] * right[2]) < 1e-6f) {
      right = {1, 0, 0};
    }
    right = normalized(right);
    const auto up = cross(right, forward);
    for (int a = 0; a < 3; ++a) {
      const float d = radius * (s.pan[0] * right[a] + s.pan[1] * up[a]);
      c.eye[a] += d;
      c.target[a] += d;
    }
  }
  return c;
}

RenderOptions makeOptions(const Volume& volume, const ViewState& s, int scale, float stepFactor) {
  RenderOptions o;
  scale = std::max(scale, 1);
  o.width = std::max(1, (s.width + scale - 1) / scale);
  o.height = std::max(1, (s.height + scale - 1) / scale);
  o.stepVoxels = std::min(s.step * stepFactor, 8.0f);
  o.mode = s.mode;
  o.shading = s.shading;
  o.clipMin = s.clipMin;
  o.clipMax = s.clipMax;
  if (s.mode == RenderMode::Iso) {
    if (s.iso) {
      o.isoValue = *s.iso;
    } else {
      const auto [lo, hi] =
          s.tf ? s.tf->resolveWindow(volume) : TransferFunction().resolveWindow(volume);
      o.isoValue = 0.5f * (lo + hi);
    }
  }
  return o;
}

}  // namespace volcast::web
