#include "model/frame_setup.h"

#include <algorithm>
#include <cmath>

#include "volcast/error.h"

namespace volcast {

using core::make3;
using core::Vec3;

namespace {
Vec3 v3(const std::array<float, 3>& a) {
  return make3(a[0], a[1], a[2]);
}
}  // namespace

core::CameraFrame makeCameraFrame(const Camera& camera, int width, int height) {
  core::CameraFrame f;
  f.eye = v3(camera.eye);
  const Vec3 fwd = v3(camera.target) - f.eye;
  if (!(core::length(fwd) > 0.0f)) {
    throw Error(ErrorKind::Usage, "camera: eye and target coincide");
  }
  f.forward = core::normalize(fwd);
  Vec3 right = core::cross(f.forward, v3(camera.up));
  if (!(core::length(right) > 1e-6f)) {
    // Up parallel to the view: pick any perpendicular so the frame stays orthonormal.
    right = core::cross(f.forward, std::fabs(f.forward.z) < 0.9f ? make3(0, 0, 1) : make3(0, 1, 0));
  }
  f.right = core::normalize(right);
  f.up = core::cross(f.right, f.forward);
  if (!(camera.fovYDegrees > 0.0f && camera.fovYDegrees < 179.0f)) {
    throw Error(ErrorKind::Usage, "camera: field of view: expected (0, 179) degrees, found " +
                                      std::to_string(camera.fovYDegrees));
  }
  f.tanHalfFovY = std::tan(0.5f * camera.fovYDegrees * 3.14159265358979f / 180.0f);
  f.aspect = float(width) / float(height);
  f.orthographic = camera.projection == Projection::Orthographic;
  f.orthoHalfHeight = 0.5f * camera.orthoHeight;
  f.width = width;
  f.height = height;
  return f;
}

core::FrameParams makeFrameParams(const Volume& volume, const Camera& camera,
                                  const TransferFunction& tf, const RenderOptions& o) {
  o.validate();
  if (volume.empty()) throw Error(ErrorKind::Usage, "render: no volume was set");
  core::FrameParams f;
  f.camera = makeCameraFrame(camera, o.width, o.height);
  const Dims d = volume.dims();
  f.dims = {int(d.x), int(d.y), int(d.z)};
  f.volumeOrigin = v3(volume.origin);
  for (float s : volume.spacing) {
    if (!(s > 0.0f) || !std::isfinite(s)) {
      throwBadInput(volume.source, "spacing", "positive finite values", std::to_string(s));
    }
  }
  f.invSpacing =
      make3(1.0f / volume.spacing[0], 1.0f / volume.spacing[1], 1.0f / volume.spacing[2]);

  core::MarchParams& m = f.march;
  m.mode = o.mode == RenderMode::Dvr   ? core::Mode::Dvr
           : o.mode == RenderMode::Mip ? core::Mode::Mip
                                       : core::Mode::Iso;
  const float minSpacing = *std::min_element(volume.spacing.begin(), volume.spacing.end());
  m.dt = o.stepVoxels * minSpacing;
  m.termination = o.terminationAlpha;
  const float scale = sampleScale(volume.type());
  const auto [lo, hi] = tf.resolveWindow(volume);
  m.windowLo = lo * scale;
  m.windowInvWidth = 1.0f / ((hi - lo) * scale);
  m.isoValue = o.isoValue * scale;
  m.shading.enabled = o.shading && o.mode != RenderMode::Mip;
  m.shading.ambient = o.ambient;
  m.shading.diffuse = o.diffuse;
  m.shading.specular = o.specular;
  m.shading.shininess = o.shininess;
  m.headlight = o.lightDirection ? 0 : 1;
  if (o.lightDirection) m.lightDir = core::normalize(v3(*o.lightDirection));
  m.invSpacing = f.invSpacing;
  // The clipping box narrows the sampled box, so both backends and every skipping mode honour it.
  const Vec3 last = make3(float(d.x - 1), float(d.y - 1), float(d.z - 1));
  m.box = {make3(o.clipMin[0] * last.x, o.clipMin[1] * last.y, o.clipMin[2] * last.z),
           make3(o.clipMax[0] * last.x, o.clipMax[1] * last.y, o.clipMax[2] * last.z)};

  f.tiles = makeTileGeometry(o);
  const auto& bg = o.background;
  f.background = core::make4(bg[0] * bg[3], bg[1] * bg[3], bg[2] * bg[3], bg[3]);
  f.jitter = o.jitter ? 1 : 0;
  f.jitterSeed = o.jitterSeed;
  if (o.part) {
    // A part of a larger volume: its voxels sit at the whole volume's lattice offset; the box is
    // the part volume's and half a voxel (the exact cut is f.part's, on the whole volume's rays).
    // Rays are the whole volume's (latticeOrigin); sample points move by the integral offset.
    f.part = makeLatticePart(volume, tf, o);
    const auto& off = o.part->offset;
    f.volumeOrigin = f.part.wholeOrigin + make3(float(off[0]) * volume.spacing[0],
                                                float(off[1]) * volume.spacing[1],
                                                float(off[2]) * volume.spacing[2]);
    m.box = {make3(-0.5f, -0.5f, -0.5f), last + make3(0.5f, 0.5f, 0.5f)};
    m.latticeShift = make3(float(off[0]), float(off[1]), float(off[2]));
  }
  return f;
}

core::TileGeometry makeTileGeometry(const RenderOptions& o) {
  return core::TileGeometry{o.tileWidth, o.tileHeight, o.regionSize, o.width, o.height};
}

std::vector<core::Vec4> bakeTransferTable(const TransferFunction& tf, const RenderOptions& o) {
  const int n = o.tableSize;
  std::vector<core::Vec4> table(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const ControlPoint p = tf.evaluate(float(i) / float(n - 1));
    float a = p.a;
    if (o.mode == RenderMode::Dvr) a = core::correctOpacity(a, o.stepVoxels);
    if (o.mode == RenderMode::Iso) a = 1.0f;
    table[size_t(i)] = core::make4(p.r * a, p.g * a, p.b * a, a);
  }
  return table;
}

}  // namespace volcast
