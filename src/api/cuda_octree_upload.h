// The GPU stage-1 builder's view of a host octree: its node levels as they lie (the upload copies
// them to the device).
#pragma once

#include <cstddef>

#include "accel/minmax_octree.h"
#include "cuda/gpu_worklist_builder.h"

namespace volcast {

inline cuda::OctreeUpload octreeUpload(const accel::MinMaxOctree& octree) {
  cuda::OctreeUpload up;
  up.nodes = reinterpret_cast<const float*>(octree.levelData(0));
  up.nodeCount = octree.nodeCount();
  up.levels = octree.levelCount();
  up.leafSize = octree.leafSize();
  up.dims = octree.volumeDims();
  for (int l = 0; l < up.levels; ++l) {
    up.levelDims.push_back(octree.levelDims(l));
    up.levelOffset.push_back(std::size_t(octree.levelData(l) - octree.levelData(0)));
  }
  return up;
}

}  // namespace volcast
