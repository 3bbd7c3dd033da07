// The GPU-ready work-list layout that stage 1 produces and both renderers consume.
// A frame is cut into tiles of tileWidth x tileHeight pixels; each tile into regions of k x k
// pixels that share one list of contributing segments. Flat arrays, tile-major:
//   regionBegin[r] .. regionBegin[r + 1]  index segments[] for region r,
//   r = tile * regionsPerTile + (ry * regionsX + rx) within the tile.
// Segments are ray parameters t (world distance from the ray origin), sorted and disjoint;
// every pixel of the region clips them to its own entry/exit and snaps them to its own lattice.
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
};
static_assert(std::is_trivially_copyable_v<TileGeometry>);

// A read-only view of one frame's (or one streamed unit's) work lists.
struct WorklistView {
  const uint32_t* regionBegin = nullptr;  // regionCount + 1 entries
  const RaySegment* segments = nullptr;
  int firstRegion = 0;  // global index of regionBegin[0] (units cover a range of tiles)
};

}  // namespace volcast::core
