#include "volcast_testing/procedural.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "volcast/error.h"

namespace volcast::testing {

Volume marschnerLobb(int n, VoxelType type) {
  const double scale = type == VoxelType::F32 ? 1.0 : 255.0;
  return fillVolume({n, n, n}, type, "marschner-lobb", [&](int64_t x, int64_t y, int64_t z) {
    const double px = 2.0 * x / (n - 1) - 1, py = 2.0 * y / (n - 1) - 1, pz = 2.0 * z / (n - 1) - 1;
    const double fM = 6.0, alpha = 0.25;
    const double r = std::sqrt(px * px + py * py);
    const double rho = std::cos(2 * M_PI * fM * std::cos(M_PI * r / 2));
    return scale * (1 - std::sin(M_PI * pz / 2) + alpha * (1 + rho)) / (2 * (1 + alpha));
  });
}

Volume constantBox(Dims dims, VoxelType type, double value) {
  return fillVolume(dims, type, "constant box", [&](int64_t, int64_t, int64_t) { return value; });
}

Volume linearField(Dims dims, float c0, float cx, float cy, float cz) {
  return fillVolume(dims, VoxelType::F32, "linear field", [&](int64_t x, int64_t y, int64_t z) {
    return double(c0) + double(cx) * x + double(cy) * y + double(cz) * z;
  });
}

Volume gaussianField(int n, double emptyBelow) {
  struct G {
    double cx, cy, cz, sigma, amp;
  };
  static constexpr G kGaussians[] = {
      {0.35, -0.20, 0.10, 0.18, 0.90},  {-0.40, 0.30, -0.25, 0.22, 0.75},
      {0.10, 0.45, 0.40, 0.12, 1.00},   {-0.15, -0.50, -0.35, 0.20, 0.60},
      {0.55, 0.40, -0.45, 0.15, 0.85},  {-0.55, -0.10, 0.50, 0.25, 0.55},
      {0.00, 0.00, 0.00, 0.10, 1.00},   {0.25, -0.55, 0.55, 0.14, 0.70},
      {-0.30, 0.55, 0.20, 0.16, 0.80},  {0.45, 0.05, -0.05, 0.11, 0.95},
      {-0.05, -0.25, 0.30, 0.19, 0.65}, {0.15, 0.20, -0.55, 0.23, 0.50},
  };
  const double h = 2.0 / n;
  return fillVolume(
      {n, n, n}, VoxelType::U8, "gaussian field", [&](int64_t x, int64_t y, int64_t z) {
        const double px = (x + 0.5) * h - 1, py = (y + 0.5) * h - 1, pz = (z + 0.5) * h - 1;
        double f = 0;
        for (const G& g : kGaussians) {
          const double d2 =
              (px - g.cx) * (px - g.cx) + (py - g.cy) * (py - g.cy) + (pz - g.cz) * (pz - g.cz);
          f += g.amp * std::exp(-d2 / (2 * g.sigma * g.sigma));
        }
        f = std::clamp(f, 0.0, 1.0);
        return f < emptyBelow ? 0.0 : 255.0 * f;
      });
}

Volume randomVolume(Dims dims, VoxelType type, uint32_t seed, double lo, double hi) {
  Volume v = Volume::allocate(dims, type, "random volume");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::byte* raw = v.mutableData();
  for (uint64_t i = 0; i < v.voxelCount(); ++i) {
    const double val = u(rng);
    switch (type) {
      case VoxelType::U8:
        reinterpret_cast<uint8_t*>(raw)[i] = uint8_t(std::lround(val));
        break;
      case VoxelType::U16:
        reinterpret_cast<uint16_t*>(raw)[i] = uint16_t(std::lround(val));
        break;
      case VoxelType::I16:
        reinterpret_cast<int16_t*>(raw)[i] = int16_t(std::lround(val));
        break;
      case VoxelType::F32:
        reinterpret_cast<float*>(raw)[i] = float(val);
        break;
    }
  }
  return v;
}

}  // namespace volcast::testing
