#include "server/histogram.h"

#include <algorithm>
#include <cmath>

#include "volcast/error.h"
#include "volcast/voxel_visit.h"

namespace volcast::web {

namespace {
// Bin of x: floor((x - lo) * bins / width), multiplied before dividing so integer voxel types
// land exactly (a value on a bin edge goes to the upper bin).
template <class T>
void accumulate(const T* v, uint64_t n, double lo, double width, std::vector<uint64_t>& counts) {
  const int last = int(counts.size()) - 1;
  const double bins = double(counts.size());
  for (uint64_t i = 0; i < n; ++i) {
    const double x = double(v[i]);
    if (!std::isfinite(x)) continue;
    const int b = std::clamp(int((x - lo) * bins / width), 0, last);
    ++counts[size_t(b)];
  }
}
}  // namespace

Histogram computeHistogram(const Volume& volume, int bins) {
  if (bins < 1 || bins > 65536) {
    throw Error(ErrorKind::Usage,
                "histogram: bins: expected 1..65536, found " + std::to_string(bins));
  }
  Histogram h;
  h.counts.assign(size_t(bins), 0);
  if (volume.empty()) return h;
  const ValueRange r = volume.valueRange();
  h.lo = r.min;
  h.hi = r.max > r.min ? r.max : r.min + 1;
  const double width = h.hi - h.lo;
  const uint64_t n = volume.voxelCount();
  visitVoxelType(volume.type(), [&](auto tag) {
    accumulate(volume.as<decltype(tag)>(), n, h.lo, width, h.counts);
  });
  return h;
}

}  // namespace volcast::web
