#include "server/histogram.h"

#include <algorithm>
#include <cmath>

#include "volcast/error.h"

namespace volcast::web {

namespace {
template <class T>
void accumulate(const T* v, uint64_t n, double lo, double scale, std::vector<uint64_t>& counts) {
  const int last = int(counts.size()) - 1;
  for (uint64_t i = 0; i < n; ++i) {
    const double x = double(v[i]);
    if (!std::isfinite(x)) continue;
    const int b = std::clamp(int((x - lo) * scale), 0, last);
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
  const double scale = bins / (h.hi - h.lo);
  const uint64_t n = volume.voxelCount();
  switch (volume.type()) {
    case VoxelType::U8:
      accumulate(volume.as<uint8_t>(), n, h.lo, scale, h.counts);
      break;
    case VoxelType::U16:
      accumulate(volume.as<uint16_t>(), n, h.lo, scale, h.counts);
      break;
    case VoxelType::I16:
      accumulate(volume.as<int16_t>(), n, h.lo, scale, h.counts);
      break;
    case VoxelType::F32:
      accumulate(volume.as<float>(), n, h.lo, scale, h.counts);
      break;
  }
  return h;
}

}  // namespace volcast::web
