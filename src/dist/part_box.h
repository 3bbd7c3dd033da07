// A brick's voxels: its cells' corner voxels plus ghost layers (where the whole volume has
// them), the copy a rank renders, and where it sits in the whole volume (RenderOptions::part).
// MPI-free.
#pragma once

#include <array>
#include <cstdint>

#include "dist/kd_split.h"
#include "volcast/mapped_volume.h"
#include "volcast/render_options.h"
#include "volcast/volume.h"

namespace volcast::dist {

struct PartBox {
  std::array<int64_t, 3> offset{0, 0, 0};  // whole index of the part's voxel (0,0,0)
  Dims dims;
};

// Voxels lo - ghost .. hi + ghost per axis, clamped to the whole volume.
PartBox partBoxOf(const Brick& brick, Dims whole, int ghost);

VolumePart volumePartOf(const Brick& brick, const PartBox& box, Dims whole,
                        const std::array<float, 3>& wholeOrigin);

// The box's voxels (in the loaded volume's indices) copied out of a file's voxels as `view`
// stores them (rows at a time, so a memory-mapped file reads only the pages of those rows), with
// the loaded volume's spacing and direction, its origin moved to the box.
Volume copyPart(const OrientedView& view, const PartBox& box);

}  // namespace volcast::dist
