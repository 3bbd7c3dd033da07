#include "cpu/skip_grid.h"

#include <omp.h>

namespace volcast::cpu {

void SkipGrid::build(const accel::MinMaxOctree& tree, const accel::OpacityRangeTable& table,
                     float isoValue, int threads) {
  const int b = tree.leafSize();
  usable = !tree.empty() && b > 0 && (b & (b - 1)) == 0;
  skippable = 0;
  if (!usable) {
    cls.clear();
    return;
  }
  shift = 0;
  while ((1 << shift) < b)
    ++shift;
  leafSide = b;
  dims = tree.levelDims(0);
  const size_t count = size_t(dims.x) * size_t(dims.y) * size_t(dims.z);
  cls.assign(count + 3, kNeeded);
  const accel::NodeRange* leaves = tree.levelData(0);
  const bool iso = table.mode() == core::Mode::Iso;
  size_t skip = 0;
  const int n = threads > 0 ? threads : omp_get_num_procs();
#pragma omp parallel for num_threads(n) schedule(static) reduction(+ : skip)
  for (int64_t i = 0; i < int64_t(count); ++i) {
    const accel::NodeRange r = leaves[i];
    if (table.needed(r)) continue;
    cls[size_t(i)] = iso && r.lo > isoValue ? kSkipAbove : kSkipBelow;
    ++skip;
  }
  skippable = skip;
}

}  // namespace volcast::cpu
