// Samplers over a bricked volume for the shared march loop (host and device).
//
// BrickGrid<T>: one resident brick's stored voxels (S^3, x fastest) read with DenseGrid's exact
// arithmetic: the same floor, the same weights from the same p, the same eight voxel values
// (the brick stores them clamped to the volume as DenseGrid::fetch clamps), hence bit for bit
// the sample DenseGrid gives, for every p whose reads lie inside the stored voxels. Reads outside
// (which a correct apron never makes) clamp to the stored block instead of leaving it.
// ConstantSampler: a non-resident brick that is empty under the TF.
// LinearBrickPool<T>: the pool in plain memory (the CPU reference and the GPU's strict path):
// indirection entries, the per-brick constants and the slot-major voxels.
#pragma once

#include <cstdint>

#include "core/brick_layout.h"
#include "core/sampling.h"

namespace volcast::core {

template <class T>
struct BrickGrid {
  const T* data = nullptr;  // the slot's S^3 voxels
  Int3 lo;                  // global voxel index of stored voxel (0, 0, 0)
  int side = 1;             // S
  float scale = 1.0f;

  VOLCAST_HDI float fetch(int x, int y, int z) const {
    const int lx = clampi(x - lo.x, 0, side - 1);
    const int ly = clampi(y - lo.y, 0, side - 1);
    const int lz = clampi(z - lo.z, 0, side - 1);
    return float(data[(int64_t(lz) * side + ly) * side + lx]) * scale;
  }

  // DenseGrid::sample, character for character, over fetch() above.
  VOLCAST_HDI float sample(Vec3 p) const {
    const float fx = floorf(p.x), fy = floorf(p.y), fz = floorf(p.z);
    const int x = int(fx), y = int(fy), z = int(fz);
    const float wx = p.x - fx, wy = p.y - fy, wz = p.z - fz;
    const float c000 = fetch(x, y, z), c100 = fetch(x + 1, y, z);
    const float c010 = fetch(x, y + 1, z), c110 = fetch(x + 1, y + 1, z);
    const float c001 = fetch(x, y, z + 1), c101 = fetch(x + 1, y, z + 1);
    const float c011 = fetch(x, y + 1, z + 1), c111 = fetch(x + 1, y + 1, z + 1);
    const float c00 = lerpf(c000, c100, wx), c10 = lerpf(c010, c110, wx);
    const float c01 = lerpf(c001, c101, wx), c11 = lerpf(c011, c111, wx);
    return lerpf(lerpf(c00, c10, wy), lerpf(c01, c11, wy), wz);
  }
};

struct ConstantSampler {
  float value = 0.0f;
  VOLCAST_HDI float sample(Vec3) const { return value; }
};

template <class T>
struct LinearBrickPool {
  const T* voxels = nullptr;          // slot s at voxels + s * S^3
  const uint32_t* entries = nullptr;  // per brick: slot, kBrickConstant or kBrickMissing
  const float* constants = nullptr;   // per brick: its minimum, in sample units
  BrickLayout layout;
  float scale = 1.0f;

  VOLCAST_HDI uint32_t entry(uint32_t brick) const { return entries[brick]; }
  VOLCAST_HDI float constant(uint32_t brick) const { return constants[brick]; }
  VOLCAST_HDI BrickGrid<T> sampler(uint32_t slot, Int3 b) const {
    BrickGrid<T> g;
    g.data = voxels + uint64_t(slot) * layout.storedVoxels();
    g.lo = layout.storedOrigin(b);
    g.side = layout.stored();
    g.scale = scale;
    return g;
  }
};

}  // namespace volcast::core
