#include "dist/part_box.h"

#include <algorithm>
#include <cstring>

#include "volcast/voxel_visit.h"

namespace volcast::dist {

PartBox partBoxOf(const Brick& brick, Dims whole, int ghost) {
  const int64_t n[3] = {whole.x, whole.y, whole.z};
  PartBox b;
  int64_t size[3];
  for (size_t a = 0; a < 3; ++a) {
    const int64_t first = std::max<int64_t>(0, brick.lo[a] - ghost);
    const int64_t last = std::min<int64_t>(n[a] - 1, brick.hi[a] + ghost);
    b.offset[a] = first;
    size[a] = last - first + 1;
  }
  b.dims = {size[0], size[1], size[2]};
  return b;
}

VolumePart volumePartOf(const Brick& brick, const PartBox& box, Dims whole,
                        const std::array<float, 3>& wholeOrigin) {
  VolumePart p;
  p.whole = whole;
  p.wholeOrigin = wholeOrigin;
  p.offset = box.offset;
  p.lo = brick.lo;
  p.hi = brick.hi;
  return p;
}

namespace {

// Where loaded voxel (x, y, z) lies in the stored voxels: base + x*step[0] + y*step[1] +
// z*step[2], in voxels.
struct StoredWalk {
  int64_t base = 0;
  std::array<int64_t, 3> step{};
  int64_t at(const PartBox& box, const int64_t (&p)[3]) const {
    return base + (p[0] + box.offset[0]) * step[0] + (p[1] + box.offset[1]) * step[1] +
           (p[2] + box.offset[2]) * step[2];
  }
};

StoredWalk walkOf(const OrientedView& view) {
  const Dims n = view.voxels.dims();
  const int64_t size[3] = {n.x, n.y, n.z}, stride[3] = {1, n.x, n.x * n.y};
  StoredWalk w;
  for (int a = 0; a < 3; ++a) {  // stored axis a is loaded axis loadedAxis[a]
    const int l = view.loadedAxis[size_t(a)];
    w.step[size_t(l)] = view.flip[size_t(a)] ? -stride[a] : stride[a];
    if (view.flip[size_t(a)]) w.base += (size[a] - 1) * stride[a];
  }
  return w;
}

// The part's rows are the file's rows (forwards or reversed): one row at a time.
template <std::size_t kSize>
void copyRows(std::byte* dst, const std::byte* src, const StoredWalk& w, const PartBox& box) {
  const Dims d = box.dims;
  // Rows in parallel: for a mapped file, the page faults overlap.
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t z = 0; z < d.z; ++z) {
    for (int64_t y = 0; y < d.y; ++y) {
      const int64_t p[3] = {0, y, z};
      const std::byte* from = src + w.at(box, p) * int64_t(kSize);
      std::byte* to = dst + (z * d.y + y) * d.x * int64_t(kSize);
      if (w.step[0] == 1) {
        std::memcpy(to, from, size_t(d.x) * kSize);
        continue;
      }
      for (int64_t x = 0; x < d.x; ++x)  // reversed
        std::memcpy(to + x * int64_t(kSize), from - x * int64_t(kSize), kSize);
    }
  }
}

// The file's rows run along the part's axis c (1 or 2; a permuted file): a row-by-row gather
// would read one voxel per cache line and page, so the copy goes in square tiles of (x, c), each
// read along the file's rows and written along the part's.
template <std::size_t kSize>
void copyTiles(std::byte* dst, const std::byte* src, const StoredWalk& w, const PartBox& box,
               int c) {
  constexpr int64_t kTile = 16;
  const int o = 3 - c;  // the third axis
  const int64_t n[3] = {box.dims.x, box.dims.y, box.dims.z};
  const int64_t dstStep[3] = {1, n[0], n[0] * n[1]};
  const int64_t srcStep = w.step[size_t(c)];  // +-1
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t po = 0; po < n[o]; ++po) {
    for (int64_t x0 = 0; x0 < n[0]; x0 += kTile) {
      for (int64_t c0 = 0; c0 < n[c]; c0 += kTile) {
        const int64_t len = std::min(kTile, n[c] - c0);
        for (int64_t x = x0; x < std::min(x0 + kTile, n[0]); ++x) {
          int64_t p[3];
          p[0] = x, p[o] = po, p[c] = c0;
          const std::byte* from = src + w.at(box, p) * int64_t(kSize);
          std::byte* to = dst + (p[0] + p[1] * dstStep[1] + p[2] * dstStep[2]) * int64_t(kSize);
          for (int64_t i = 0; i < len; ++i)
            std::memcpy(to + i * dstStep[c] * int64_t(kSize), from + i * srcStep * int64_t(kSize),
                        kSize);
        }
      }
    }
  }
}

template <std::size_t kSize>
void copyVoxels(std::byte* dst, const std::byte* src, const StoredWalk& w, const PartBox& box) {
  if (w.step[0] == 1 || w.step[0] == -1) return copyRows<kSize>(dst, src, w, box);
  copyTiles<kSize>(dst, src, w, box, w.step[1] == 1 || w.step[1] == -1 ? 1 : 2);
}

}  // namespace

Volume copyPart(const OrientedView& view, const PartBox& box) {
  const Volume& whole = view.voxels;
  Volume part = Volume::allocateForOverwrite(box.dims, whole.type(), whole.source + " (part)");
  const StoredWalk w = walkOf(view);
  const std::byte* src = whole.data();
  std::byte* dst = part.mutableData();
  visitVoxelType(whole.type(), [&](auto tag) { copyVoxels<sizeof(tag)>(dst, src, w, box); });
  part.spacing = whole.spacing;
  part.direction = whole.direction;
  for (size_t a = 0; a < 3; ++a)
    part.origin[a] = whole.origin[a] + float(box.offset[a]) * whole.spacing[a];
  part.source = whole.source;
  return part;
}

}  // namespace volcast::dist
