// Reconstruction: trilinear interpolation and the central-difference gradient.
// Index space: voxel centres at integer coordinates; reads outside clamp to the edge (as the
// texture unit's clamp addressing does), so CPU and GPU see the same field everywhere.
#pragma once

#include <cstdint>

#include "core/vec.h"

namespace volcast::core {

VOLCAST_HDI int clampi(int v, int lo, int hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// A dense x-fastest grid of voxels of type T, read as float(voxel) * scale. The scale is the one
// the texture unit applies in normalised-float read mode (u8: 1/255, u16: 1/65535, i16: 1/32767,
// f32: 1), so that values in "sample units" agree between the backends.
template <class T>
struct DenseGrid {
  const T* data = nullptr;
  Int3 dims;
  float scale = 1.0f;

  VOLCAST_HDI float fetch(int x, int y, int z) const {
    x = clampi(x, 0, dims.x - 1);
    y = clampi(y, 0, dims.y - 1);
    z = clampi(z, 0, dims.z - 1);
    const int64_t i = (int64_t(z) * dims.y + y) * int64_t(dims.x) + x;
    return float(data[i]) * scale;
  }

  // Trilinear interpolation with float weights (the strict reference path). The eight corners
  // are clamped per axis once (clamp-to-edge), then read through three row offsets.
  VOLCAST_HDI float sample(Vec3 p) const {
    const float fx = floorf(p.x), fy = floorf(p.y), fz = floorf(p.z);
    const int x = int(fx), y = int(fy), z = int(fz);
    const float wx = p.x - fx, wy = p.y - fy, wz = p.z - fz;
    const int64_t x0 = clampi(x, 0, dims.x - 1), x1 = clampi(x + 1, 0, dims.x - 1);
    const int64_t y0 = clampi(y, 0, dims.y - 1), y1 = clampi(y + 1, 0, dims.y - 1);
    const int64_t z0 = clampi(z, 0, dims.z - 1), z1 = clampi(z + 1, 0, dims.z - 1);
    const int64_t sx = dims.x, sxy = int64_t(dims.x) * dims.y;
    const T* r00 = data + z0 * sxy + y0 * sx;  // rows (y0, z0), (y1, z0), (y0, z1), (y1, z1)
    const T* r10 = data + z0 * sxy + y1 * sx;
    const T* r01 = data + z1 * sxy + y0 * sx;
    const T* r11 = data + z1 * sxy + y1 * sx;
    const float c000 = float(r00[x0]) * scale, c100 = float(r00[x1]) * scale;
    const float c010 = float(r10[x0]) * scale, c110 = float(r10[x1]) * scale;
    const float c001 = float(r01[x0]) * scale, c101 = float(r01[x1]) * scale;
    const float c011 = float(r11[x0]) * scale, c111 = float(r11[x1]) * scale;
    const float c00 = lerpf(c000, c100, wx), c10 = lerpf(c010, c110, wx);
    const float c01 = lerpf(c001, c101, wx), c11 = lerpf(c011, c111, wx);
    return lerpf(lerpf(c00, c10, wy), lerpf(c01, c11, wy), wz);
  }
};

// Gradient of the reconstructed field in world units: central differences one voxel apart in
// index space, divided by the spacing of each axis (anisotropic volumes shade correctly).
template <class Sampler>
VOLCAST_HDI Vec3 centralGradient(const Sampler& s, Vec3 p, Vec3 invSpacing) {
  const float gx = s.sample(make3(p.x + 1, p.y, p.z)) - s.sample(make3(p.x - 1, p.y, p.z));
  const float gy = s.sample(make3(p.x, p.y + 1, p.z)) - s.sample(make3(p.x, p.y - 1, p.z));
  const float gz = s.sample(make3(p.x, p.y, p.z + 1)) - s.sample(make3(p.x, p.y, p.z - 1));
  return make3(gx, gy, gz) * invSpacing * 0.5f;
}

}  // namespace volcast::core
