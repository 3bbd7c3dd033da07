// Volumes made in code: the oracles tests and benchmarks share. The demo phantom, the sparse
// blobs and 2x upsampling are the product's own (volcast/phantom.h), named here too.
#pragma once

#include <cstdint>

#include "volcast/phantom.h"
#include "volcast/volume.h"

namespace volcast::testing {

using volcast::sheppLogan;
using volcast::sparseBlobs;
using volcast::upsample2x;

// Marschner-Lobb test signal over [-1,1]^3 (fM = 6, alpha = 0.25), values in [0,1] (f32) or 0..255.
Volume marschnerLobb(int n = 64, VoxelType type = VoxelType::F32);

// Every voxel = value.
Volume constantBox(Dims dims, VoxelType type, double value);

// value = c0 + cx*x + cy*y + cz*z at voxel (x,y,z) (index units), as f32.
Volume linearField(Dims dims, float c0, float cx, float cy, float cz);

// The peer workload's smooth field (cuda-samples volumeRender comparison, issue 11): the sum of 12
// fixed Gaussians over [-1,1]^3 at voxel centres, clamped to [0,1], quantised to u8 (71 % of the
// voxels non-zero at 512^3). emptyBelow > 0 zeroes values under it (a mostly empty variant).
Volume gaussianField(int n, double emptyBelow = 0);

// Uniform random voxels in [lo, hi] of the given type.
Volume randomVolume(Dims dims, VoxelType type, uint32_t seed, double lo = 0, double hi = 255);

}  // namespace volcast::testing
