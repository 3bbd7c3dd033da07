#include "accel/minmax_octree.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "volcast/error.h"
#include "volcast/voxel_visit.h"

namespace volcast::accel {

namespace {

int leavesAlong(int n, int leafSize) {
  return std::max(1, (n - 1 + leafSize - 1) / leafSize);
}

// Leaves of one row (fixed leaf y and z): first the element-wise min/max over the (B+1)^2 voxel
// rows the leaf row covers (contiguous, vectorised loops: the volume is streamed once per leaf
// row), then per leaf the min/max over its B+1 columns of that. Values are converted to sample
// units exactly as core::DenseGrid::fetch does (float(stored) * scale), so the ranges are those
// the sampler sees.
template <class T>
void buildLeafRow(const T* data, core::Int3 n, int B, float scale, int leavesX, int ly, int lz,
                  T* colMin, T* colMax, unsigned char* colNan, NodeRange* out) {
  const int nx = n.x;
  std::fill(colMin, colMin + nx, std::numeric_limits<T>::max());
  std::fill(colMax, colMax + nx, std::numeric_limits<T>::lowest());
  std::fill(colNan, colNan + nx, static_cast<unsigned char>(0));
  const int z0 = lz * B, z1 = std::min(z0 + B, n.z - 1);
  const int y0 = ly * B, y1 = std::min(y0 + B, n.y - 1);
  for (int z = z0; z <= z1; ++z) {
    for (int y = y0; y <= y1; ++y) {
      const T* row = data + (int64_t(z) * n.y + y) * int64_t(nx);
      for (int x = 0; x < nx; ++x) {
        const T v = row[x];
        colMin[x] = v < colMin[x] ? v : colMin[x];
        colMax[x] = v > colMax[x] ? v : colMax[x];
        if constexpr (std::is_floating_point_v<T>) colNan[x] |= static_cast<unsigned char>(v != v);
      }
    }
  }
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int lx = 0; lx < leavesX; ++lx) {
    const int x0 = lx * B, x1 = std::min(x0 + B, nx - 1);
    T mn = colMin[x0], mx = colMax[x0];
    unsigned char nan = colNan[x0];
    for (int x = x0 + 1; x <= x1; ++x) {
      mn = colMin[x] < mn ? colMin[x] : mn;
      mx = colMax[x] > mx ? colMax[x] : mx;
      nan |= colNan[x];
    }
    // A NaN sample classifies like the bottom of the window: never let such a leaf be skipped.
    out[lx] = nan ? NodeRange{-kInf, kInf} : NodeRange{float(mn) * scale, float(mx) * scale};
  }
}

template <class T>
void buildLeaves(const Volume& v, core::Int3 n, int B, core::Int3 leaves, NodeRange* out,
                 int threads) {
  const T* data = v.as<T>();
  const float scale = sampleScale(v.type());
  const int rows = leaves.y * leaves.z;
#pragma omp parallel num_threads(threads)
  {
    std::vector<T> mn(size_t(n.x)), mx(size_t(n.x));
    std::vector<unsigned char> nan(size_t(n.x));
#pragma omp for schedule(dynamic, 1)
    for (int r = 0; r < rows; ++r) {
      const int ly = r % leaves.y, lz = r / leaves.y;
      buildLeafRow(data, n, B, scale, leaves.x, ly, lz, mn.data(), mx.data(), nan.data(),
                   out + size_t(r) * size_t(leaves.x));
    }
  }
}

void buildParentLevel(const NodeRange* child, core::Int3 cd, NodeRange* parent, core::Int3 pd,
                      int threads) {
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int z = 0; z < pd.z; ++z) {
    for (int y = 0; y < pd.y; ++y) {
      for (int x = 0; x < pd.x; ++x) {
        NodeRange r{std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()};
        for (int cz = 2 * z; cz <= std::min(2 * z + 1, cd.z - 1); ++cz) {
          for (int cy = 2 * y; cy <= std::min(2 * y + 1, cd.y - 1); ++cy) {
            for (int cx = 2 * x; cx <= std::min(2 * x + 1, cd.x - 1); ++cx) {
              const NodeRange c = child[(size_t(cz) * cd.y + cy) * size_t(cd.x) + cx];
              r.lo = std::min(r.lo, c.lo);
              r.hi = std::max(r.hi, c.hi);
            }
          }
        }
        parent[(size_t(z) * pd.y + y) * size_t(pd.x) + x] = r;
      }
    }
  }
}

}  // namespace

MinMaxOctree MinMaxOctree::build(const Volume& volume, int leafSize, int threads) {
  const auto start = std::chrono::steady_clock::now();
  if (volume.empty()) throw Error(ErrorKind::Usage, "min-max octree: the volume is empty");
  if (volume.memory() != VoxelMemory::Host) {  // every skipping mode and the bricked path
    throw Error(ErrorKind::Usage, volume.source +
                                      ": voxels in device memory: empty-space skipping and "
                                      "out-of-core rendering need host voxels (use ess none)");
  }
  if (leafSize < 1 || leafSize > 256) {
    throw Error(ErrorKind::Usage,
                "min-max octree: leaf size: expected 1..256, found " + std::to_string(leafSize));
  }
  const Dims d = volume.dims();
  constexpr int64_t kMaxSide = std::numeric_limits<int>::max() / 2;
  if (d.x > kMaxSide || d.y > kMaxSide || d.z > kMaxSide) {
    throw Error(ErrorKind::Usage, "min-max octree: volume side too large for int indices");
  }
  MinMaxOctree t;
  t.leafSize_ = leafSize;
  t.dims_ = core::Int3{int(d.x), int(d.y), int(d.z)};
  core::Int3 ld{leavesAlong(t.dims_.x, leafSize), leavesAlong(t.dims_.y, leafSize),
                leavesAlong(t.dims_.z, leafSize)};
  size_t total = 0;
  for (;;) {
    if (t.levels_ == kMaxLevels) throw Error(ErrorKind::Runtime, "min-max octree: too deep");
    t.levelDims_[t.levels_] = ld;
    t.levelOffset_[t.levels_] = total;
    total += size_t(ld.x) * size_t(ld.y) * size_t(ld.z);
    ++t.levels_;
    if (ld.x == 1 && ld.y == 1 && ld.z == 1) break;
    ld = core::Int3{(ld.x + 1) / 2, (ld.y + 1) / 2, (ld.z + 1) / 2};
  }
  t.nodes_.resize(total);
  const int n = threads > 0 ? threads : omp_get_num_procs();
  NodeRange* leaves = t.nodes_.data();
  visitVoxelType(volume.type(), [&](auto tag) {
    buildLeaves<decltype(tag)>(volume, t.dims_, leafSize, t.levelDims_[0], leaves, n);
  });
  float magnitude = 0;
  const size_t leafCount = size_t(t.levelDims_[0].x) * t.levelDims_[0].y * t.levelDims_[0].z;
  for (size_t i = 0; i < leafCount; ++i) {
    for (float v : {leaves[i].lo, leaves[i].hi}) {
      if (std::isfinite(v)) magnitude = std::max(magnitude, std::fabs(v));
    }
  }
  t.magnitude_ = magnitude;
  for (int l = 1; l < t.levels_; ++l) {
    buildParentLevel(t.nodes_.data() + t.levelOffset_[l - 1], t.levelDims_[l - 1],
                     t.nodes_.data() + t.levelOffset_[l], t.levelDims_[l], n);
  }
  t.buildMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return t;
}

OctreeView MinMaxOctree::view() const noexcept {
  OctreeView v;
  v.nodes = nodes_.data();
  v.levels = levels_;
  v.leafSize = leafSize_;
  v.dims = dims_;
  for (int l = 0; l < levels_; ++l) {
    v.levelDims[l] = levelDims_[l];
    v.levelOffset[l] = uint64_t(levelOffset_[l]);
  }
  return v;
}

}  // namespace volcast::accel
