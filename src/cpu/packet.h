// Plain data between the fast path's driver (fast_renderer.cpp, scalar, one pixel at a time)
// and its SIMD march (packet_march.cpp, one packet of up to kMaxLanes pixel rays per call).
#pragma once

#include <cstdint>
#include <vector>

#include "core/frame.h"
#include "core/worklist.h"

namespace volcast::cpu {

inline constexpr int kMaxLanes = 16;

// Per lane, structure of arrays; lanes at or beyond the packet's width, or without a pixel, or
// whose ray misses the box, have live == 0.
struct alignas(64) PacketRays {
  alignas(64) float ox[kMaxLanes], oy[kMaxLanes], oz[kMaxLanes];  // index-space ray
  alignas(64) float dx[kMaxLanes], dy[kMaxLanes], dz[kMaxLanes];
  alignas(64) float idx[kMaxLanes], idy[kMaxLanes], idz[kMaxLanes];  // 1 / d (the slab test's)
  // Shading only (marchShades; left unset otherwise):
  alignas(64) float ex[kMaxLanes], ey[kMaxLanes], ez[kMaxLanes];  // to the eye (-world dir)
  alignas(64) float lx[kMaxLanes], ly[kMaxLanes], lz[kMaxLanes];  // to the light
  alignas(64) float hx[kMaxLanes], hy[kMaxLanes], hz[kMaxLanes];  // Blinn-Phong half vector
  alignas(64) float t0[kMaxLanes], t1[kMaxLanes];                 // box interval
  alignas(64) float tBase[kMaxLanes];                             // lattice base
  alignas(64) float delta[kMaxLanes];  // index-space rounding allowance of skipping
  alignas(64) int32_t live[kMaxLanes];
};

// Whether a frame's samples are shaded: DVR and iso with shading on (MIP never shades).
inline bool marchShades(const core::MarchParams& m) {
  return m.shading.enabled && m.mode != core::Mode::Mip;
}

// What the march leaves per lane: the pixel (core::finishRay over the background).
struct alignas(64) PacketState {
  alignas(64) float rgba[4 * kMaxLanes];  // interleaved, lane by lane
  int64_t samples = 0;                    // over the lanes
  int64_t skipped = 0;                    // samples the skip grid proved could not matter
  int32_t steps = 0;  // sampling steps of the packet (each takes up to `lanes` samples)
};

// The baked table's colour in one 32-bit word per entry, so that a colour lookup takes two
// gathers instead of six: the straight colour (premultiplied rgb / alpha) in 11:11:10 bits. The
// march multiplies each entry by its exact float alpha before the lerp, so a looked-up colour is
// off by at most alpha x 0.5 / 1023 (half a code of the 10-bit channel); the weights of a ray's
// colours, transmittance x alpha, sum to at most 1, so the image is off by at most 0.5 / 1023
// per channel (about 1/8 of the 1/255 tolerance). Opacity stays float: it compounds.
// Beside it, the table's opacities alone, so that an entry and the next are adjacent (one 64-bit
// gather reads both).
struct PackedColours {
  std::vector<uint32_t> words;
  std::vector<float> alpha;
  void pack(const core::Vec4* table, int size);
};

// Everything one frame's march reads besides the rays.
struct MarchInputs {
  const uint8_t* voxels = nullptr;         // PaddedVolume::base()
  int type = 0;                            // VoxelType as int (u8: PairedRows, others Linear)
  int xBytes = 1, yBytes = 0, zBytes = 0;  // PaddedVolume strides
  // A cell's base offset is z * zBytes + y * yBytes + x * xBytes + bias: Linear, the voxel
  // (x - 1, y, z); PairedRows, the pair (x, y, z).
  int bias = 0;
  core::Int3 dims;
  float scale = 1;  // sampleScale(type)
  const core::Vec4* table = nullptr;
  int tableSize = 0;
  const uint32_t* packedRgb = nullptr;  // PackedColours::words
  const float* alpha = nullptr;         // PackedColours::alpha
  // DVR: a value outside [visibleLo, visibleHi] has zero opacity (OpacityRangeTable's thresholds,
  // conservative), so its table lookup can be left out; the full range when unknown. In stored
  // units, as DVR's arithmetic samples (packet_sample-inl.h, Arith::kFast).
  float visibleLo = -3.0e38f, visibleHi = 3.0e38f;
  // DVR's table position from a stored value, v * scale + offset (the window, the type's scale
  // and the table's size folded), and its gradient's factor 0.5 / spacing x the type's scale.
  struct {
    float scale = 0, offset = 0;
  } storedToTable;
  core::Vec3 storedGradientScale{};
  core::MarchParams march;
  core::Vec4 background;  // premultiplied
  // SkipGrid::cls[0] (each leaf's class and coarsest empty level), or null: no skipping.
  const uint8_t* skip = nullptr;
  core::Int3 skipDims;  // leaves per axis
  int skipShift = 3;
};

}  // namespace volcast::cpu
