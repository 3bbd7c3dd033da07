#include "accel/brick_plan.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>

#include "volcast/error.h"

namespace volcast::accel {

namespace {

constexpr uint8_t kEmpty = 0, kTfVisible = 1, kInView = 2, kNeighbour = 4;

struct D3 {
  double x, y, z;
};
D3 d3(core::Vec3 v) {
  return {v.x, v.y, v.z};
}
double dotd(D3 a, D3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

}  // namespace

BrickRanges BrickRanges::fromOctree(const MinMaxOctree& tree, const core::BrickLayout& layout) {
  const int side = layout.side();
  int level = -1;
  for (int j = 0; j < tree.levelCount(); ++j) {
    if (tree.nodeSide(j) == side) level = j;
  }
  const core::Int3 d = level >= 0 ? tree.levelDims(level) : core::Int3{};
  if (level < 0 || d.x != layout.bricks.x || d.y != layout.bricks.y || d.z != layout.bricks.z) {
    throw Error(ErrorKind::Usage, "bricked volume: brick size " + std::to_string(side) +
                                      " is not a node size of the min-max octree (leaf size " +
                                      std::to_string(tree.leafSize()) +
                                      " times a power of two up to the root)");
  }
  BrickRanges r;
  const size_t n = layout.brickCount();
  const NodeRange* src = tree.levelData(level);
  r.ranges.assign(src, src + n);
  r.constants.resize(n);
  for (size_t i = 0; i < n; ++i)
    r.constants[i] = std::isfinite(r.ranges[i].lo) ? r.ranges[i].lo : 0.0f;
  return r;
}

BrickBudget brickBudgetFor(uint64_t budgetBytes, const core::BrickLayout& layout,
                           uint64_t voxelBytes) {
  BrickBudget b;
  b.slotBytes = uint64_t(layout.storedVoxels()) * voxelBytes;
  b.tableBytes = uint64_t(layout.brickCount()) * 9;
  b.minimumBytes = b.tableBytes + 3 * b.slotBytes;
  b.stagingBytes = std::clamp<uint64_t>(budgetBytes / 8, b.slotBytes, uint64_t(64) << 20);
  const uint64_t fixed = b.tableBytes + 2 * b.stagingBytes;
  if (budgetBytes < fixed + b.slotBytes)
    return BrickBudget{0, 0, b.slotBytes, b.tableBytes, b.minimumBytes};
  b.slots = uint32_t(std::min<uint64_t>((budgetBytes - fixed) / b.slotBytes, core::kMaxBrickSlots));
  return b;
}

bool boxMeetsFrustum(const core::CameraFrame& c, core::Vec3 lo, core::Vec3 hi) {
  const D3 eye = d3(c.eye), right = d3(c.right), up = d3(c.up), fwd = d3(c.forward);
  const double mx = 4.0 * c.aspect / c.width, my = 4.0 / c.height;
  double sx0 = 1e300, sx1 = -1e300, sy0 = 1e300, sy1 = -1e300, zmax = -1e300;
  bool behind = false;
  for (int i = 0; i < 8; ++i) {
    const D3 p{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
    const D3 v{p.x - eye.x, p.y - eye.y, p.z - eye.z};
    const double z = dotd(v, fwd), xr = dotd(v, right), yu = dotd(v, up);
    zmax = std::max(zmax, z);
    double sx, sy;
    if (c.orthographic) {
      sx = xr / c.orthoHalfHeight;
      sy = yu / c.orthoHalfHeight;
    } else {
      if (!(z > 1e-9)) {
        behind = true;
        continue;
      }
      sx = xr / (z * c.tanHalfFovY);
      sy = yu / (z * c.tanHalfFovY);
    }
    sx0 = std::min(sx0, sx);
    sx1 = std::max(sx1, sx);
    sy0 = std::min(sy0, sy);
    sy1 = std::max(sy1, sy);
  }
  if (c.orthographic) {
    if (zmax < 0) return false;  // rays start on the eye plane and go forward
  } else {
    if (!(zmax > 0)) return false;  // all behind the eye
    if (behind) return true;        // straddles the eye plane: conservatively visible
  }
  return sx1 >= -c.aspect - mx && sx0 <= c.aspect + mx && sy1 >= -1.0 - my && sy0 <= 1.0 + my;
}

uint32_t brickVisibilityKey(const core::BrickLayout& l, const core::FrameParams& f, core::Int3 b) {
  const core::CameraFrame& c = f.camera;
  if (c.orthographic) {
    const core::Vec3 d = c.forward * f.invSpacing;
    const int bi[3] = {b.x, b.y, b.z}, nb[3] = {l.bricks.x, l.bricks.y, l.bricks.z};
    const float da[3] = {d.x, d.y, d.z};
    uint32_t key = 0;
    for (int a = 0; a < 3; ++a) {
      if (da[a] > 0) key += uint32_t(bi[a]);
      if (da[a] < 0) key += uint32_t(nb[a] - 1 - bi[a]);
    }
    return key;
  }
  // The eye in index space with the renderer's own float arithmetic (toIndexSpace), so that
  // the eye's brick is the one the rays start from.
  const core::Vec3 o = (c.eye - f.volumeOrigin) * f.invSpacing;
  const float oa[3] = {o.x, o.y, o.z};
  const int bi[3] = {b.x, b.y, b.z};
  int64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const float clamped = std::clamp(oa[a], -1.0e9f, 1.0e9f);
    const int64_t e = int64_t(std::floor(double(clamped))) >> l.shift;
    key += std::llabs(int64_t(bi[a]) - e);
  }
  return uint32_t(std::min<int64_t>(key, 0xFFFFFFFFll));
}

BrickNeeds planBrickNeeds(const core::BrickLayout& l, const BrickRanges& ranges,
                          const OpacityRangeTable& table, const core::FrameParams& f, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const uint32_t n = l.brickCount();
  if (ranges.ranges.size() != n) {
    throw Error(ErrorKind::Runtime, "bricked volume: " + std::to_string(ranges.ranges.size()) +
                                        " brick ranges for " + std::to_string(n) + " bricks");
  }
  if (threads <= 0) threads = omp_get_max_threads();
  std::vector<uint8_t> mask(n, kEmpty);
  const core::Vec3 spacing =
      core::make3(1.0f / f.invSpacing.x, 1.0f / f.invSpacing.y, 1.0f / f.invSpacing.z);
  const int side = l.side();
  const core::Int3 dims = l.dims;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 256)
  for (int64_t i = 0; i < int64_t(n); ++i) {
    if (!table.needed(ranges.ranges[size_t(i)])) continue;
    const core::Int3 b = l.brickCoord(uint32_t(i));
    const core::Int3 c0 = l.cellOrigin(b);
    // The brick's cells with a voxel of margin, clipped to where samples can be.
    auto lo = [&](int c, int nn) { return float(std::clamp(c - 1, -1, nn)); };
    auto hi = [&](int c, int nn) { return float(std::clamp(c + side + 1, -1, nn)); };
    const core::Vec3 ilo = core::make3(lo(c0.x, dims.x), lo(c0.y, dims.y), lo(c0.z, dims.z));
    const core::Vec3 ihi = core::make3(hi(c0.x, dims.x), hi(c0.y, dims.y), hi(c0.z, dims.z));
    const core::Vec3 wlo = f.volumeOrigin + ilo * spacing, whi = f.volumeOrigin + ihi * spacing;
    mask[size_t(i)] =
        boxMeetsFrustum(f.camera, wlo, whi) ? uint8_t(kTfVisible | kInView) : kTfVisible;
  }
  BrickNeeds out;
  if (f.march.mode == core::Mode::Iso) {
    for (uint32_t i = 0; i < n; ++i) {
      if (!(mask[i] & kInView)) continue;
      const core::Int3 b = l.brickCoord(i);
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const core::Int3 q{b.x + dx, b.y + dy, b.z + dz};
            if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= l.bricks.x || q.y >= l.bricks.y ||
                q.z >= l.bricks.z) {
              continue;
            }
            uint8_t& m = mask[l.brickId(q)];
            if (!(m & kInView)) m |= kNeighbour;
          }
        }
      }
    }
  }
  out.baseEntries.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const uint8_t m = mask[i];
    out.tfVisible += (m & kTfVisible) ? 1 : 0;
    out.inView += (m & kInView) ? 1 : 0;
    out.neighbours += (m & kNeighbour) && !(m & kInView) ? 1 : 0;
    out.baseEntries[i] = m == kEmpty ? core::kBrickConstant : core::kBrickMissing;
    if (m & (kInView | kNeighbour)) out.needed.push_back(i);
  }
  std::vector<uint32_t> keys(out.needed.size());
  for (size_t i = 0; i < out.needed.size(); ++i)
    keys[i] = brickVisibilityKey(l, f, l.brickCoord(out.needed[i]));
  std::vector<uint32_t> order(out.needed.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : out.needed[a] < out.needed[b];
  });
  std::vector<uint32_t> sorted(order.size());
  out.keys.resize(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    sorted[i] = out.needed[order[i]];
    out.keys[i] = keys[order[i]];
  }
  out.needed = std::move(sorted);
  out.ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

int brickShiftOf(int brickSize) noexcept {
  for (int s = 1; s <= 10; ++s) {
    if (brickSize == (1 << s)) return s;
  }
  return -1;
}

}  // namespace volcast::accel
