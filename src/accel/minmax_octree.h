// The min-max octree of stage 1: per node the least and greatest value (in sample units) any
// trilinear sample inside the node's box can be interpolated from. Built once per volume; a TF
// edit never touches it (the OpacityRangeTable answers "is this range empty?" per TF).
//
// Layout: a pyramid of dense x-fastest grids. Level 0 holds the leaves; leaf (i, j, l) owns the
// index-space box [i*B, min((i+1)*B, n-1)] per axis and its range covers the B+1 voxels
// i*B .. min((i+1)*B, n-1) per axis: every voxel a sample inside the box touches (one voxel of
// overlap with the next leaf). Level j+1 halves level j per axis (rounding up) until one root
// node is left; a node's range is the union of its children's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "accel/octree_view.h"
#include "core/aabb.h"
#include "core/vec.h"
#include "volcast/volume.h"

namespace volcast::accel {

class MinMaxOctree {
 public:
  static constexpr int kDefaultLeafSize = 8;
  static constexpr int kMaxLevels = kOctreeMaxLevels;

  MinMaxOctree() = default;

  // leafSize B in 1..256; threads 0 = all hardware threads. Float volumes: a leaf holding a NaN
  // gets the range [-inf, +inf] (never skipped).
  static MinMaxOctree build(const Volume& volume, int leafSize = kDefaultLeafSize, int threads = 0);

  bool empty() const noexcept { return levels_ == 0; }
  int leafSize() const noexcept { return leafSize_; }
  int levelCount() const noexcept { return levels_; }  // level levelCount() - 1 is the root
  core::Int3 volumeDims() const noexcept { return dims_; }
  core::Int3 levelDims(int level) const noexcept { return levelDims_[level]; }

  NodeRange range(int level, int x, int y, int z) const noexcept {
    const core::Int3 d = levelDims_[level];
    return nodes_[levelOffset_[level] + (size_t(z) * d.y + y) * size_t(d.x) + x];
  }
  const NodeRange* levelData(int level) const noexcept {
    return nodes_.data() + levelOffset_[level];
  }
  NodeRange rootRange() const noexcept { return range(levels_ - 1, 0, 0, 0); }

  // Node side in voxels at a level (B * 2^level) and the node's index-space box.
  int nodeSide(int level) const noexcept { return leafSize_ << level; }
  core::Aabb nodeBox(int level, int x, int y, int z) const noexcept {
    return view().nodeBox(level, x, y, z);
  }

  // The plain view stage 1 traverses (valid while the octree lives and is not rebuilt).
  OctreeView view() const noexcept;

  // The largest finite |value| of any leaf range (sizes the rounding allowance of range tests).
  float finiteMagnitude() const noexcept { return magnitude_; }

  size_t nodeCount() const noexcept { return nodes_.size(); }
  size_t memoryBytes() const noexcept { return nodes_.size() * sizeof(NodeRange); }
  double buildMs() const noexcept { return buildMs_; }

 private:
  int leafSize_ = kDefaultLeafSize;
  int levels_ = 0;
  core::Int3 dims_;
  core::Int3 levelDims_[kMaxLevels];
  size_t levelOffset_[kMaxLevels] = {};
  std::vector<NodeRange> nodes_;
  double buildMs_ = 0;
  float magnitude_ = 0;
};

}  // namespace volcast::accel
