// How to render: step, termination, shading, light, background, mode, skipping, threads.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "volcast/streaming.h"
#include "volcast/volume.h"

namespace volcast {

enum class RenderMode { Dvr, Mip, Iso };
// Empty-space skipping: none; the seed's corner-ray approximation; conservative (exact image).
enum class EssMode { None, Corners, Conservative };
// The CPU backend's stage 2: fast (SIMD ray packets over a padded copy of the volume, empty
// leaves skipped per packet) or reference (the shared core's scalar march, pixel by pixel).
enum class CpuPath { Fast, Reference };

// Data-parallel rendering (volcast/distributed.h, docs/distributed.md): the renderer's volume is
// one part of a larger ("whole") volume plus ghost layers, with the whole volume's spacing. The
// frame samples the whole volume's lattice (its rays, sample positions and clip box) and takes
// only this part's share of the samples, so parts rendered apart and composited front to back
// give the whole volume's image. The TF needs an explicit window (the whole volume's range).
struct VolumePart {
  Dims whole;                                 // the whole volume's dimensions
  std::array<float, 3> wholeOrigin{0, 0, 0};  // world position of the whole volume's voxel (0,0,0)
  std::array<int64_t, 3> offset{0, 0, 0};     // whole index of the part volume's voxel (0,0,0)
  // The part's cells [lo, hi) per axis, in whole index space (hi = n - 1: up to the last voxel).
  std::array<int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

struct RenderOptions {
  int width = 512;
  int height = 512;
  float stepVoxels = 0.5f;         // sample distance in units of the smallest voxel spacing
  float terminationAlpha = 0.99f;  // early ray termination threshold; 1 disables it
  RenderMode mode = RenderMode::Dvr;
  float isoValue = 0.0f;  // stored-value units (iso mode)
  bool shading = true;
  float ambient = 0.25f, diffuse = 0.7f, specular = 0.35f, shininess = 32.0f;
  std::optional<std::array<float, 3>> lightDirection;  // world, towards the light; none = headlight
  std::array<float, 4> background{0, 0, 0, 1};         // straight (not premultiplied) RGBA
  bool jitter = false;  // deterministic per-pixel offset of the ray start
  unsigned jitterSeed = 0;
  EssMode ess = EssMode::None;
  int regionSize = 4;  // k: regions of k x k pixels share one segment list
  int tileWidth = 32, tileHeight = 4;
  int threads = 0;                  // CPU threads; 0 = all hardware threads
  CpuPath cpuPath = CpuPath::Fast;  // CPU backend only; within 1/255 of each other per channel
  int tableSize = 1024;             // entries in the baked TF table
  // Axis-aligned clipping box in fractions of the sampled box per index axis (0 = the first
  // voxel centre, 1 = the last); only samples inside it are taken.
  std::array<float, 3> clipMin{0, 0, 0};
  std::array<float, 3> clipMax{1, 1, 1};
  StreamingOptions streaming;      // the GPU backend's pipeline (volcast/streaming.h)
  std::optional<VolumePart> part;  // data-parallel rendering: this renderer's share of a volume

  static constexpr int kMaxImageSide = 16384;
  // Throws Error(Usage) naming the field when a value is out of range.
  void validate() const;
};

std::string_view toString(RenderMode m) noexcept;
std::string_view toString(EssMode m) noexcept;
std::optional<RenderMode> parseRenderMode(std::string_view s) noexcept;
std::optional<EssMode> parseEssMode(std::string_view s) noexcept;
std::string_view toString(CpuPath p) noexcept;
std::optional<CpuPath> parseCpuPath(std::string_view s) noexcept;

}  // namespace volcast
