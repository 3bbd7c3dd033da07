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

// n voxels of kSize bytes, the i-th read at from + i * step voxels (step may be negative; a
// constant size per call, so the copy inlines).
template <std::size_t kSize>
void gatherVoxels(std::byte* to, const std::byte* from, int64_t n, int64_t step) {
  for (int64_t i = 0; i < n; ++i)
    std::memcpy(to + size_t(i) * kSize, from + i * step * int64_t(kSize), kSize);
}

void gatherRow(std::byte* to, const std::byte* from, int64_t n, int64_t step, std::size_t size) {
  if (step == 1) return (void)std::memcpy(to, from, size_t(n) * size);
  if (size == 1) return gatherVoxels<1>(to, from, n, step);
  if (size == 2) return gatherVoxels<2>(to, from, n, step);
  gatherVoxels<4>(to, from, n, step);  // u8, u16/i16 and f32 are all there are
}

// Where loaded voxel (x, y, z) lies in the stored voxels: base + x*step[0] + y*step[1] +
// z*step[2], in voxels.
struct StoredWalk {
  int64_t base = 0;
  std::array<int64_t, 3> step{};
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

}  // namespace

Volume copyPart(const OrientedView& view, const PartBox& box) {
  const Volume& whole = view.voxels;
  Volume part = Volume::allocate(box.dims, whole.type(), whole.source + " (part)");
  const Dims d = box.dims;
  const size_t vs = voxelSize(whole.type());
  const size_t rowBytes = size_t(d.x) * vs;
  const StoredWalk w = walkOf(view);
  const std::byte* src = whole.data();
  std::byte* dst = part.mutableData();
  // Rows in parallel: for a mapped file, the page faults overlap.
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t z = 0; z < d.z; ++z) {
    for (int64_t y = 0; y < d.y; ++y) {
      const int64_t first = w.base + box.offset[0] * w.step[0] + (y + box.offset[1]) * w.step[1] +
                            (z + box.offset[2]) * w.step[2];
      gatherRow(dst + size_t(z * d.y + y) * rowBytes, src + first * int64_t(vs), d.x, w.step[0],
                vs);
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
