// Volumes made in code: the built-in demo phantom (what the CLI renders without FILE), the
// mostly empty blobs the benchmarks skip through, and the helpers they are built with.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "volcast/volume.h"

namespace volcast {

// 3D modified Shepp-Logan head phantom (Kak & Slaney ellipsoids), edges antialiased over about one
// voxel; u8 values 0..255 (skull 255, brain ~51, ventricles 0, small features ~76).
Volume sheppLogan(int n = 256, VoxelType type = VoxelType::U8);

// Mostly empty: count Gaussian blobs of random centre/size in a zero background (u8).
Volume sparseBlobs(int n, int count, uint32_t seed);

// 2x trilinear upsampling of a u8 volume (voxel centres of the fine grid resampled from the coarse
// one, clamped at the border): the 1024^3 phantom from the 512^3 one, since evaluating the
// ellipsoids at a billion voxels would take longer than the rendering the benchmarks time.
Volume upsample2x(const Volume& u8);

// A volume of dims whose voxel (x, y, z) is valueAt(x, y, z), rounded and clamped to the type
// (threads over z; each voxel is computed on its own, so the result is the same for any count).
using VoxelFunction = std::function<double(int64_t x, int64_t y, int64_t z)>;
Volume fillVolume(Dims dims, VoxelType type, const std::string& name, const VoxelFunction& valueAt);

}  // namespace volcast
