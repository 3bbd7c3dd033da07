#include "cpu/skip_grid.h"

#include <algorithm>

namespace volcast::cpu {

void SkipGrid::build(const accel::MinMaxOctree& tree, const accel::OpacityRangeTable& table,
                     float isoValue, int /*threads*/) {
  const int b = tree.leafSize();
  usable = !tree.empty() && b > 0 && (b & (b - 1)) == 0;
  skippable = 0;
  levels = 0;
  if (!usable) return;
  shift = 0;
  while ((1 << shift) < b)
    ++shift;
  const bool iso = table.mode() == core::Mode::Iso;
  levels = std::min(kLevels, tree.levelCount());
  for (int level = 0; level < levels; ++level) {
    dims[level] = tree.levelDims(level);
    const size_t count = size_t(dims[level].x) * size_t(dims[level].y) * size_t(dims[level].z);
    std::vector<uint8_t>& c = cls[level];
    c.assign(count + 3, kNeeded);
    const accel::NodeRange* nodes = tree.levelData(level);
    for (size_t i = 0; i < count; ++i) {
      const accel::NodeRange r = nodes[i];
      if (table.needed(r)) continue;
      c[i] = iso && r.lo > isoValue ? kSkipAbove : kSkipBelow;
      skippable += level == 0;
    }
  }
  markCoarsestLevels();
}

// Bits 2-4 of each skippable leaf: the coarsest level up to which every node holding it is
// skippable (each node's range holds its children's, so the levels above a needed node are
// needed too and the first needed level ends the run).
void SkipGrid::markCoarsestLevels() {
  const core::Int3 d = dims[0];
  for (int z = 0; z < d.z; ++z) {
    for (int y = 0; y < d.y; ++y) {
      for (int x = 0; x < d.x; ++x) {
        uint8_t& leaf = cls[0][(size_t(z) * d.y + y) * d.x + x];
        if (leaf == kNeeded) continue;
        int coarsest = 0;
        for (int l = 1; l < levels && coarsest == l - 1; ++l) {
          const core::Int3 n = dims[l];
          if (cls[l][(size_t(z >> l) * n.y + (y >> l)) * n.x + (x >> l)] != kNeeded) coarsest = l;
        }
        leaf = uint8_t(leaf | (coarsest << kCoarsestShift));
      }
    }
  }
}

}  // namespace volcast::cpu
