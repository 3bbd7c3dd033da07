// The GPU-ready work-list layout that stage 1 produces and both renderers consume.
// A frame is cut into tiles of tileWidth x tileHeight pixels; each tile into regions of k x k
// pixels that share one list of contributing segments. Flat arrays, tile-major:
//   regionBegin[r] .. regionBegin[r + 1]  index segments[] for region r,
//   r = tile * regionsPerTile + (ry * regionsX + rx) within the tile.
// Segments are ray parameters t (world distance from the ray origin), sorted and disjoint, with
// t0 <= t1; every pixel of the region clips them to its own entry/exit and takes the samples of its
// own lattice t_k = tBase + k * dt that fall inside. Stage 1 (src/accel) puts segment ends on the
// base lattice m * dt (m integer) and never emits more than kMaxSegmentsPerRegion per region, so
// one tile's lists fit a fixed buffer of regionsPerTile() * kMaxSegmentsPerRegion segments.
#pragma once

#include <cstdint>
#include <type_traits>

#include "core/platform.h"

namespace volcast::core {

struct RaySegment {
  float t0;
  float t1;
};
static_assert(sizeof(RaySegment) == 8, "RaySegment is streamed to the GPU as 8 bytes");
static_assert(std::is_trivially_copyable_v<RaySegment>);
static_assert(std::is_standard_layout_v<RaySegment>);

// The cap on one region's list (stage 1 merges the smallest gaps beyond it, which only adds
// samples, never drops one).
inline constexpr int kMaxSegmentsPerRegion = 32;

// Half-open pixel rectangle [x0, x1) x [y0, y1); empty when x0 >= x1 or y0 >= y1.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  VOLCAST_HDI bool empty() const { return x0 >= x1 || y0 >= y1; }
};
static_assert(std::is_trivially_copyable_v<PixelRect>);

struct TileGeometry {
  int tileWidth = 32;  // the seed's tile: 32 x 4 pixels, 4 x 4 regions sharing a list
  int tileHeight = 4;
  int regionSize = 4;  // k
  int imageWidth = 0;
  int imageHeight = 0;

  VOLCAST_HDI int tilesX() const { return (imageWidth + tileWidth - 1) / tileWidth; }
  VOLCAST_HDI int tilesY() const { return (imageHeight + tileHeight - 1) / tileHeight; }
  VOLCAST_HDI int tileCount() const { return tilesX() * tilesY(); }
  VOLCAST_HDI int regionsX() const { return (tileWidth + regionSize - 1) / regionSize; }
  VOLCAST_HDI int regionsY() const { return (tileHeight + regionSize - 1) / regionSize; }
  VOLCAST_HDI int regionsPerTile() const { return regionsX() * regionsY(); }

  // Region index (global, tile-major) of pixel (x, y).
  VOLCAST_HDI int regionOf(int x, int y) const {
    const int tile = (y / tileHeight) * tilesX() + (x / tileWidth);
    const int rx = (x % tileWidth) / regionSize, ry = (y % tileHeight) / regionSize;
    return tile * regionsPerTile() + ry * regionsX() + rx;
  }

  // Pixels of region r (global, tile-major); regions of edge tiles may be clipped or empty.
  VOLCAST_HDI PixelRect regionPixels(int r) const {
    const int tile = r / regionsPerTile(), local = r % regionsPerTile();
    const int tx0 = (tile % tilesX()) * tileWidth, ty0 = (tile / tilesX()) * tileHeight;
    const int tx1 = tx0 + tileWidth < imageWidth ? tx0 + tileWidth : imageWidth;
    const int ty1 = ty0 + tileHeight < imageHeight ? ty0 + tileHeight : imageHeight;
    PixelRect p;
    p.x0 = tx0 + (local % regionsX()) * regionSize;
    p.y0 = ty0 + (local / regionsX()) * regionSize;
    p.x1 = p.x0 + regionSize < tx1 ? p.x0 + regionSize : tx1;
    p.y1 = p.y0 + regionSize < ty1 ? p.y0 + regionSize : ty1;
    return p;
  }
};
static_assert(std::is_trivially_copyable_v<TileGeometry>);

// A read-only view of one frame's (or one streamed unit's) work lists.
struct WorklistView {
  const uint32_t* regionBegin = nullptr;  // regionCount + 1 entries
  const RaySegment* segments = nullptr;
  int firstRegion = 0;  // global index of regionBegin[0] (units cover a range of tiles)
  int regionCount = 0;  // regions described: regionBegin has regionCount + 1 entries
};
static_assert(std::is_trivially_copyable_v<WorklistView>);

}  // namespace volcast::core
