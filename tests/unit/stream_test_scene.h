// The streaming tests' frame: sparse blobs, an orbit camera, the cool-warm TF, its octree and
// range table (the scheduler's and the frame loop's tests build lists from it).
#pragma once

#include <cstdint>
#include <vector>

#include "accel/minmax_octree.h"
#include "accel/opacity_range_table.h"
#include "model/frame_setup.h"
#include "volcast_testing/procedural.h"

namespace volcast::stream {

struct StreamScene {
  Volume volume;
  accel::MinMaxOctree tree;
  core::FrameParams frame;
  std::vector<core::Vec4> table;
  accel::OpacityRangeTable ranges;
  StreamScene(int w, int h, uint32_t seed)
      : volume(testing::sparseBlobs(48, 10, seed)), tree(accel::MinMaxOctree::build(volume)) {
    RenderOptions o;
    o.width = w;
    o.height = h;
    const TransferFunction tf = TransferFunction::preset("cool-warm");
    frame = makeFrameParams(volume, Camera::orbit(volume, 35, 25), tf, o);
    table = bakeTransferTable(tf, o);
    ranges = accel::OpacityRangeTable::build(table.data(), int(table.size()), frame.march);
  }
  int tiles() const { return frame.tiles.tileCount(); }
  int regionsPerTile() const { return frame.tiles.regionsPerTile(); }
};

}  // namespace volcast::stream
