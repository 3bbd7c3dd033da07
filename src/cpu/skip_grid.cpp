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
}

}  // namespace volcast::cpu
