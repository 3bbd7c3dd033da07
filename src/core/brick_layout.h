// The bricked volume's addressing, shared by the host (planning, packing, the CPU reference of
// the bricked renderer) and the GPU kernels.
//
// Brick b = (bx, by, bz) owns the cells [b*B, (b+1)*B) of index space per axis (the first brick
// also everything below 0, the last everything above): a sample at p belongs to the brick of
// clamp(floor(p), 0, n - 1). Trilinear interpolation of such a sample reads voxels b*B .. b*B+B,
// so a brick with its shared face (B + 1 voxels per axis) filters exactly across brick borders.
// On top of that a brick stores an apron of g voxels on each side (voxels b*B - g .. b*B + B + g,
// S = B + 1 + 2g per axis, clamped to the volume like DenseGrid::fetch): the central-difference
// gradient of a sample needs g = 1, the isosurface refinement, which looks back one step, needs
// g = 1 + ceil(step in voxels). Every read a sample step makes then comes from the brick the step
// belongs to, so a ray is marched brick by brick (core/brick_march.h) with one table lookup per
// brick instead of one per sample.
//
// The brick count per axis is that of the min-max octree's level with node side B
// (max(1, ceil((n - 1) / B))), so a brick's value range is that octree node's range.
#pragma once

#include <cstdint>

#include "core/vec.h"

namespace volcast::core {

// Indirection-table entries: a slot of the brick pool, or one of two markers.
//  kBrickConstant: not resident and empty under the frame's TF: every sample of it may take the
//                  brick's constant value (its minimum), which classifies as it does.
//  kBrickMissing:  needed but not resident: a ray reaching it suspends (a later pass resumes it).
inline constexpr uint32_t kBrickConstant = 0xFFFFFFFEu;
inline constexpr uint32_t kBrickMissing = 0xFFFFFFFFu;
inline constexpr uint32_t kMaxBrickSlots = 0x7FFFFFFFu;

struct BrickLayout {
  Int3 dims;      // volume voxels per axis
  Int3 bricks;    // bricks per axis
  int shift = 5;  // B = 1 << shift
  int apron = 1;  // g

  VOLCAST_HDI int side() const { return 1 << shift; }
  VOLCAST_HDI int stored() const { return side() + 1 + 2 * apron; }  // S
  VOLCAST_HDI uint32_t storedVoxels() const {
    const uint32_t s = uint32_t(stored());
    return s * s * s;
  }
  VOLCAST_HDI uint32_t brickCount() const {
    return uint32_t(bricks.x) * uint32_t(bricks.y) * uint32_t(bricks.z);
  }
  VOLCAST_HDI uint32_t brickId(Int3 b) const {
    return (uint32_t(b.z) * uint32_t(bricks.y) + uint32_t(b.y)) * uint32_t(bricks.x) +
           uint32_t(b.x);
  }
  VOLCAST_HDI Int3 brickCoord(uint32_t id) const {
    const uint32_t bx = uint32_t(bricks.x), by = uint32_t(bricks.y);
    return Int3{int(id % bx), int((id / bx) % by), int(id / (bx * by))};
  }
  // Global voxel index of the brick's first cell, and of its stored voxel (0,0,0).
  VOLCAST_HDI Int3 cellOrigin(Int3 b) const {
    return Int3{b.x << shift, b.y << shift, b.z << shift};
  }
  VOLCAST_HDI Int3 storedOrigin(Int3 b) const {
    return Int3{(b.x << shift) - apron, (b.y << shift) - apron, (b.z << shift) - apron};
  }
};

// Bricks per axis for n voxels: one per B cells of the n - 1 cells, at least one.
VOLCAST_HDI int bricksAlong(int n, int side) {
  const int cells = n - 1;
  const int b = (cells + side - 1) / side;
  return b < 1 ? 1 : b;
}

VOLCAST_HDI BrickLayout makeBrickLayout(Int3 dims, int shift, int apron) {
  BrickLayout l;
  l.dims = dims;
  l.shift = shift;
  l.apron = apron;
  const int s = 1 << shift;
  l.bricks = Int3{bricksAlong(dims.x, s), bricksAlong(dims.y, s), bricksAlong(dims.z, s)};
  return l;
}

// The brick a coordinate of a sample position belongs to along one axis.
VOLCAST_HDI int brickAlong(float p, int n, int shift, int bricks) {
  // Clamp first: far outside positions never reach the int conversion.
  const float c = p < -1.0f ? -1.0f : (p > float(n) ? float(n) : p);
  int v = int(floorf(c));
  v = v < 0 ? 0 : (v > n - 1 ? n - 1 : v);
  const int b = v >> shift;
  return b < bricks - 1 ? b : bricks - 1;
}

VOLCAST_HDI Int3 brickOfPosition(const BrickLayout& l, Vec3 p) {
  return Int3{brickAlong(p.x, l.dims.x, l.shift, l.bricks.x),
              brickAlong(p.y, l.dims.y, l.shift, l.bricks.y),
              brickAlong(p.z, l.dims.z, l.shift, l.bricks.z)};
}

VOLCAST_HDI bool sameBrick(Int3 a, Int3 b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

}  // namespace volcast::core
