// The card's 3D-texture fetch ceiling: how many filtered samples per second the texture units
// deliver when nothing else limits them (one ray per thread, rays marched through a u8 volume
// like the renderer's, a warp covering 8 x 4 neighbouring rays). No CUDA headers here.
#pragma once

#include <string>
#include <vector>

namespace volcast::bench {

struct CeilingResult {
  std::string what;  // e.g. "trilinear u8 512^3 oblique"
  int volumeSize = 0;
  double gsamplesPerSecond = 0;  // median over the repeats
  double ms = 0;
  double samples = 0;
};

// Runs every variant on volumes of edge `volumeSize` (u8, random smooth content): trilinear
// axis-aligned and oblique, point sampling, and the 1D float4 TF texture with linear filtering.
std::vector<CeilingResult> measureTextureCeiling(int volumeSize, int repeats);

}  // namespace volcast::bench
