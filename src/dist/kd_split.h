// The volume split into one brick per rank by a k-d tree over its cells, and the bricks'
// front-to-back order for a camera (data-parallel rendering, docs/distributed.md). MPI-free.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "volcast/volume.h"

namespace volcast::dist {

// A brick owns the cells [lo, hi) per axis of the whole volume's index space: the samples at
// positions lo <= p < hi (the last brick of an axis also p = hi = n - 1; an axis of one voxel
// has no cells and lo = hi = 0).
struct Brick {
  std::array<int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

// Inner nodes split `axis` at the plane index = split (low child: cells below it); leaves name
// their brick.
struct KdNode {
  int axis = -1;
  int64_t split = 0;
  int low = -1, high = -1;  // child nodes
  int brick = -1;           // leaves
};

struct Decomposition {
  Dims whole;
  std::vector<Brick> bricks;  // brick i is rank i's
  std::vector<KdNode> nodes;  // nodes[0] is the root
};

// `parts` bricks, each at least one cell thick on every axis that has cells. Each split halves
// the part count across the node's longest axis (in cells), at the plane that gives each side
// its share of the cells. Throws Usage when the volume has fewer cells than parts.
Decomposition splitKd(Dims whole, int parts);

// The bricks front to back as seen from eye (perspective) or along dir (orthographic), both in
// the whole volume's index space: at each split, the side holding the eye (the side the rays
// come from) first. Every ray meets the bricks' shares of its samples in this order.
std::vector<int> visibilityOrder(const Decomposition& d, core::Vec3 eye, core::Vec3 dir,
                                 bool orthographic);

}  // namespace volcast::dist
