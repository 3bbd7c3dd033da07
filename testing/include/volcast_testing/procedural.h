// Volumes made in code: the demo phantom and the oracles tests and benchmarks share.
#pragma once

#include <cstdint>

#include "volcast/volume.h"

namespace volcast::testing {

// 3D modified Shepp-Logan head phantom (Kak & Slaney ellipsoids), edges antialiased over about one
// voxel; u8 values 0..255 (skull 255, brain ~51, ventricles 0, small features ~76).
Volume sheppLogan(int n = 256, VoxelType type = VoxelType::U8);

// Marschner-Lobb test signal over [-1,1]^3 (fM = 6, alpha = 0.25), values in [0,1] (f32) or 0..255.
Volume marschnerLobb(int n = 64, VoxelType type = VoxelType::F32);

// Every voxel = value.
Volume constantBox(Dims dims, VoxelType type, double value);

// value = c0 + cx*x + cy*y + cz*z at voxel (x,y,z) (index units), as f32.
Volume linearField(Dims dims, float c0, float cx, float cy, float cz);

// Mostly empty: count Gaussian blobs of random centre/size in a zero background (u8).
Volume sparseBlobs(int n, int count, uint32_t seed);

// The peer workload's smooth field (cuda-samples volumeRender comparison, issue 11): the sum of 12
// fixed Gaussians over [-1,1]^3 at voxel centres, clamped to [0,1], quantised to u8 (71 % of the
// voxels non-zero at 512^3). emptyBelow > 0 zeroes values under it (a mostly empty variant).
Volume gaussianField(int n, double emptyBelow = 0);

// Uniform random voxels in [lo, hi] of the given type.
Volume randomVolume(Dims dims, VoxelType type, uint32_t seed, double lo = 0, double hi = 255);

// 2x trilinear upsampling of a u8 volume (voxel centres of the fine grid resampled from the coarse
// one, clamped at the border): the 1024^3 phantom from the 512^3 one, since evaluating the
// ellipsoids at a billion voxels would take longer than the rendering the benchmarks time.
Volume upsample2x(const Volume& u8);

}  // namespace volcast::testing
