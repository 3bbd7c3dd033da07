#include "volcast/phantom.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "volcast/error.h"
#include "volcast/voxel_visit.h"

namespace volcast {

namespace {
template <class F>
Volume fill(Dims d, VoxelType type, const std::string& name, const F& valueAt) {
  Volume v = Volume::allocate(d, type, name);
  std::byte* raw = v.mutableData();
#pragma omp parallel for schedule(static)
  for (int64_t z = 0; z < d.z; ++z) {
    for (int64_t y = 0; y < d.y; ++y) {
      for (int64_t x = 0; x < d.x; ++x) {
        const double val = valueAt(x, y, z);
        const uint64_t i = uint64_t((z * d.y + y) * d.x + x);
        visitVoxelType(type, [&](auto tag) {
          using T = decltype(tag);
          if constexpr (std::is_floating_point_v<T>) {
            reinterpret_cast<T*>(raw)[i] = T(val);
          } else {
            const long lo = std::numeric_limits<T>::lowest(), hi = std::numeric_limits<T>::max();
            reinterpret_cast<T*>(raw)[i] = T(std::clamp(std::lround(val), lo, hi));
          }
        });
      }
    }
  }
  return v;
}

struct Ellipsoid {
  double A, a, b, c, x0, y0, z0, phiDeg;
};
// Modified Shepp-Logan intensities (Toft) on the 3D ellipsoids of Kak & Slaney.
constexpr Ellipsoid kSheppLogan[] = {
    {1.0, .6900, .920, .810, 0, 0, 0, 0},     {-.8, .6624, .874, .780, 0, -.0184, 0, 0},
    {-.2, .1100, .310, .220, .22, 0, 0, -18}, {-.2, .1600, .410, .280, -.22, 0, 0, 18},
    {.1, .2100, .250, .410, 0, .35, -.15, 0}, {.1, .0460, .046, .050, 0, .1, .25, 0},
    {.1, .0460, .046, .050, 0, -.1, .25, 0},  {.1, .0460, .023, .050, -.08, -.605, 0, 0},
    {.1, .0230, .023, .020, 0, -.606, 0, 0},  {.1, .0230, .046, .020, .06, -.605, 0, 0},
};
}  // namespace

Volume sheppLogan(int n, VoxelType type) {
  const double h = 2.0 / n;  // world size of a voxel in the phantom's [-1,1] cube
  const double scale = type == VoxelType::F32 ? 1.0 : (type == VoxelType::U8 ? 255.0 : 4000.0);
  Volume v = fill({n, n, n}, type, "shepp-logan phantom", [&](int64_t x, int64_t y, int64_t z) {
    // Image y points down the rows; put the phantom's nose (+y) towards -y of the volume.
    const double px = (x + 0.5) * h - 1, py = 1 - (y + 0.5) * h, pz = (z + 0.5) * h - 1;
    double val = 0;
    for (const Ellipsoid& e : kSheppLogan) {
      const double phi = e.phiDeg * M_PI / 180.0, cp = std::cos(phi), sp = std::sin(phi);
      const double dx = px - e.x0, dy = py - e.y0, dz = pz - e.z0;
      const double u = (cp * dx + sp * dy) / e.a, w = (-sp * dx + cp * dy) / e.b, s = dz / e.c;
      const double r = std::sqrt(u * u + w * w + s * s);
      // Signed distance to the surface in voxels, approximately; coverage over one voxel.
      const double dist = (r - 1.0) * std::min({e.a, e.b, e.c}) / h;
      const double cover = std::clamp(0.5 - dist, 0.0, 1.0);
      val += e.A * cover;
    }
    return std::clamp(val, 0.0, 1.0) * scale;
  });
  return v;
}

Volume sparseBlobs(int n, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.1 * n, 0.9 * n), rad(0.02 * n, 0.06 * n);
  struct Blob {
    double x, y, z, r;
  };
  std::vector<Blob> blobs;
  for (int i = 0; i < count; ++i)
    blobs.push_back({pos(rng), pos(rng), pos(rng), rad(rng)});
  return fill({n, n, n}, VoxelType::U8, "sparse blobs", [&](int64_t x, int64_t y, int64_t z) {
    double v = 0;
    for (const Blob& b : blobs) {
      const double d2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z);
      if (d2 < 9 * b.r * b.r) v = std::max(v, 255.0 * std::exp(-d2 / (2 * b.r * b.r)));
    }
    return v < 8 ? 0.0 : v;  // an exactly empty background
  });
}

Volume upsample2x(const Volume& src) {
  if (src.type() != VoxelType::U8)
    throw Error(ErrorKind::Usage, "upsample2x: a u8 volume is needed");
  const Dims s = src.dims();
  Volume v = Volume::allocate({s.x * 2, s.y * 2, s.z * 2}, VoxelType::U8, "upsampled phantom");
  const uint8_t* in = src.as<uint8_t>();
  uint8_t* out = v.mutableAs<uint8_t>();
  const Dims d = v.dims();
#pragma omp parallel for schedule(static)
  for (int64_t z = 0; z < d.z; ++z) {
    for (int64_t y = 0; y < d.y; ++y) {
      for (int64_t x = 0; x < d.x; ++x) {
        const float p[3] = {(x + 0.5f) * 0.5f - 0.5f, (y + 0.5f) * 0.5f - 0.5f,
                            (z + 0.5f) * 0.5f - 0.5f};
        int64_t i0[3], i1[3];
        float w[3];
        const int64_t n[3] = {s.x, s.y, s.z};
        for (int a = 0; a < 3; ++a) {
          const float f = std::floor(p[a]);
          w[a] = p[a] - f;
          i0[a] = std::clamp<int64_t>(int64_t(f), 0, n[a] - 1);
          i1[a] = std::clamp<int64_t>(int64_t(f) + 1, 0, n[a] - 1);
        }
        auto at = [&](int64_t xx, int64_t yy, int64_t zz) {
          return float(in[(zz * s.y + yy) * s.x + xx]);
        };
        const float c00 = at(i0[0], i0[1], i0[2]) * (1 - w[0]) + at(i1[0], i0[1], i0[2]) * w[0];
        const float c10 = at(i0[0], i1[1], i0[2]) * (1 - w[0]) + at(i1[0], i1[1], i0[2]) * w[0];
        const float c01 = at(i0[0], i0[1], i1[2]) * (1 - w[0]) + at(i1[0], i0[1], i1[2]) * w[0];
        const float c11 = at(i0[0], i1[1], i1[2]) * (1 - w[0]) + at(i1[0], i1[1], i1[2]) * w[0];
        const float c0 = c00 * (1 - w[1]) + c10 * w[1], c1 = c01 * (1 - w[1]) + c11 * w[1];
        out[(z * d.y + y) * d.x + x] = uint8_t(std::lround(c0 * (1 - w[2]) + c1 * w[2]));
      }
    }
  }
  return v;
}

Volume fillVolume(Dims dims, VoxelType type, const std::string& name,
                  const VoxelFunction& valueAt) {
  return fill(dims, type, name, valueAt);
}

}  // namespace volcast
