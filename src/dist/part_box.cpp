#include "dist/part_box.h"

#include <algorithm>
#include <cstring>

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

// n voxels of `size` bytes from `from`, in reverse order (a constant size per call: inlined).
template <std::size_t kSize>
void reverseVoxels(std::byte* to, const std::byte* from, int64_t n) {
  for (int64_t i = 0; i < n; ++i)
    std::memcpy(to + size_t(i) * kSize, from + size_t(n - 1 - i) * kSize, kSize);
}
void reverseRow(std::byte* to, const std::byte* from, int64_t n, std::size_t size) {
  if (size == 1) return reverseVoxels<1>(to, from, n);
  if (size == 2) return reverseVoxels<2>(to, from, n);
  reverseVoxels<4>(to, from, n);  // u8, u16/i16 and f32 are all there are
}

}  // namespace

Volume copyPart(const Volume& whole, const PartBox& box, const std::array<bool, 3>& flip) {
  Volume part = Volume::allocate(box.dims, whole.type(), whole.source + " (part)");
  const Dims w = whole.dims(), d = box.dims;
  const size_t vs = voxelSize(whole.type());
  const size_t rowBytes = size_t(d.x) * vs;
  const std::byte* src = whole.data();
  std::byte* dst = part.mutableData();
  // A reversed axis a: whole voxel i is stored at n - 1 - i. The row's first stored voxel:
  const int64_t x0 = flip[0] ? w.x - box.offset[0] - d.x : box.offset[0];
  // Rows in parallel: for a mapped file, the page faults overlap.
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t z = 0; z < d.z; ++z) {
    for (int64_t y = 0; y < d.y; ++y) {
      const int64_t wz = z + box.offset[2], wy = y + box.offset[1];
      const int64_t sz = flip[2] ? w.z - 1 - wz : wz, sy = flip[1] ? w.y - 1 - wy : wy;
      const std::byte* from = src + size_t((sz * w.y + sy) * w.x + x0) * vs;
      std::byte* to = dst + size_t(z * d.y + y) * rowBytes;
      if (!flip[0]) {
        std::memcpy(to, from, rowBytes);
        continue;
      }
      reverseRow(to, from, d.x, vs);
    }
  }
  part.spacing = whole.spacing;
  part.direction = whole.direction;
  for (size_t a = 0; a < 3; ++a)
    part.origin[a] = whole.origin[a] + float(box.offset[a]) * whole.spacing[a];
  part.source = whole.source;
  return part;
}

}  // namespace volcast::dist
