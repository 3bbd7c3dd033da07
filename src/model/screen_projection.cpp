#include "model/screen_projection.h"

#include <algorithm>
#include <cmath>

namespace volcast {

namespace {

// Column-major element (row r, column c).
double& at(std::array<double, 16>& m, int r, int c) {
  return m[size_t(c * 4 + r)];
}

}  // namespace

ScreenProjection screenProjection(const core::CameraFrame& c, double reach) {
  ScreenProjection p;
  const core::Vec3 rows[3] = {c.right, c.up, -c.forward};
  for (int r = 0; r < 3; ++r) {
    const core::Vec3 v = rows[r];
    at(p.modelview, r, 0) = v.x;
    at(p.modelview, r, 1) = v.y;
    at(p.modelview, r, 2) = v.z;
    at(p.modelview, r, 3) =
        -(double(v.x) * c.eye.x + double(v.y) * c.eye.y + double(v.z) * c.eye.z);
  }
  at(p.modelview, 3, 3) = 1;
  const double far = 2.0 * reach + 1.0;
  if (c.orthographic) {
    // Rays start on the eye plane: a sliver behind it is kept too.
    const double near = -1e-3 * far, h = c.orthoHalfHeight;
    at(p.projection, 0, 0) = 1.0 / (h * c.aspect);
    at(p.projection, 1, 1) = -1.0 / h;
    at(p.projection, 2, 2) = -2.0 / (far - near);
    at(p.projection, 2, 3) = -(far + near) / (far - near);
    at(p.projection, 3, 3) = 1;
    p.nearPlane = near;
  } else {
    const double near = 1e-6 * far, f = 1.0 / c.tanHalfFovY;
    at(p.projection, 0, 0) = f / c.aspect;
    at(p.projection, 1, 1) = -f;
    at(p.projection, 2, 2) = (far + near) / (near - far);
    at(p.projection, 2, 3) = 2.0 * far * near / (near - far);
    at(p.projection, 3, 2) = -1;
    p.nearPlane = near;
  }
  p.farPlane = far;
  return p;
}

bool projectToPixel(const ScreenProjection& p, const std::array<double, 3>& w, double& px,
                    double& py, int width, int height) {
  double eye[4], clip[4];
  for (int r = 0; r < 4; ++r) {
    eye[r] = p.modelview[size_t(r)] * w[0] + p.modelview[size_t(4 + r)] * w[1] +
             p.modelview[size_t(8 + r)] * w[2] + p.modelview[size_t(12 + r)];
  }
  for (int r = 0; r < 4; ++r) {
    clip[r] = p.projection[size_t(r)] * eye[0] + p.projection[size_t(4 + r)] * eye[1] +
              p.projection[size_t(8 + r)] * eye[2] + p.projection[size_t(12 + r)] * eye[3];
  }
  if (clip[2] + clip[3] < 0) return false;  // IceT's test: in front of the near plane
  px = (clip[0] / clip[3] + 1.0) * 0.5 * width;
  py = (clip[1] / clip[3] + 1.0) * 0.5 * height;
  return true;
}

BoxCorners boxCorners(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  BoxCorners c;
  for (int i = 0; i < 8; ++i)
    for (int a = 0; a < 3; ++a)
      c[size_t(i)][size_t(a)] = (i >> a) & 1 ? hi[size_t(a)] : lo[size_t(a)];
  return c;
}

double reachOf(const core::CameraFrame& camera, const BoxCorners& corners) {
  const double eye[3] = {camera.eye.x, camera.eye.y, camera.eye.z};
  double reach = 0;
  for (const auto& w : corners) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a)
      d2 += (w[size_t(a)] - eye[a]) * (w[size_t(a)] - eye[a]);
    reach = std::max(reach, std::sqrt(d2));
  }
  return reach;
}

}  // namespace volcast
