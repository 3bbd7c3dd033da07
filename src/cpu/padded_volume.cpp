#include "cpu/padded_volume.h"

#include <omp.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "volcast/error.h"

namespace volcast::cpu {

namespace {

constexpr size_t kHugePage = size_t(2) << 20;
constexpr size_t kSlack = 64;  // past the last element: no gather reads it, but be safe
constexpr int64_t kA = PaddedVolume::kApron;

int bytesOf(VoxelType t) {
  return t == VoxelType::U8 ? 1 : (t == VoxelType::F32 ? 4 : 2);
}

uint64_t paddedBytes(const Volume& v) {
  const Dims d = v.dims();
  const uint64_t rows = v.type() == VoxelType::U8 ? 2 : 1;  // PairedRows stores each row twice
  return (uint64_t(d.x) + 2 * kA) * (uint64_t(d.y) + 2 * kA) * (uint64_t(d.z) + 2 * kA) *
             bytesOf(v.type()) * rows +
         kSlack;
}

// One padded row of the source: the clamped row y, z with its x apron repeated, E-byte
// elements written every `step` bytes from out.
template <int E>
void copyRow(const uint8_t* src, const Dims& d, int64_t y, int64_t z, int64_t step, uint8_t* out) {
  y = std::clamp<int64_t>(y, 0, d.y - 1);
  z = std::clamp<int64_t>(z, 0, d.z - 1);
  const uint8_t* in = src + (z * d.y + y) * d.x * E;
  for (int64_t x = -kA; x < d.x + kA; ++x)
    std::memcpy(out + (x + kA) * step, in + std::clamp<int64_t>(x, 0, d.x - 1) * E, E);
}

void copyRow(int eb, const uint8_t* src, const Dims& d, int64_t y, int64_t z, int64_t step,
             uint8_t* out) {
  if (eb == 1) return copyRow<1>(src, d, y, z, step, out);
  if (eb == 2) return copyRow<2>(src, d, y, z, step, out);
  copyRow<4>(src, d, y, z, step, out);
}

}  // namespace

void PaddedVolume::Free::operator()(uint8_t* p) const noexcept {
  std::free(p);
}

bool PaddedVolume::fits(const Volume& volume) noexcept {
  return !volume.empty() && paddedBytes(volume) < (uint64_t(1) << 31);
}

PaddedVolume PaddedVolume::build(const Volume& volume, int threads) {
  if (!fits(volume)) {
    throw Error(ErrorKind::Usage, "padded volume: expected a padded size under 2 GiB");
  }
  PaddedVolume p;
  const Dims d = volume.dims();
  p.type_ = volume.type();
  p.layout_ = p.type_ == VoxelType::U8 ? Layout::PairedRows : Layout::Linear;
  p.dims_ = {int(d.x), int(d.y), int(d.z)};
  const int eb = bytesOf(p.type_);
  const int rows = p.layout_ == Layout::PairedRows ? 2 : 1;
  p.strideX_ = eb * rows;
  p.strideY_ = (d.x + 2 * kA) * p.strideX_;
  p.strideZ_ = (d.y + 2 * kA) * p.strideY_;
  p.bytes_ = size_t(paddedBytes(volume));
  p.source_ = volume.data();
  const size_t rounded = (p.bytes_ + kHugePage - 1) / kHugePage * kHugePage;
  p.data_.reset(static_cast<uint8_t*>(std::aligned_alloc(kHugePage, rounded)));
  if (!p.data_) throw Error(ErrorKind::Runtime, "padded volume: out of memory");
  p.hugePages_ = madvise(p.data_.get(), rounded, MADV_HUGEPAGE) == 0;

  const auto* src = reinterpret_cast<const uint8_t*>(volume.data());
  const int64_t ny = d.y + 2 * kA, count = ny * (d.z + 2 * kA);
  const int n = threads > 0 ? threads : omp_get_num_procs();
#pragma omp parallel for num_threads(n) schedule(static)
  for (int64_t row = 0; row < count; ++row) {
    const int64_t y = row % ny - kA, z = row / ny - kA;
    uint8_t* out = p.data_.get() + row * p.strideY_;
    copyRow(eb, src, d, y, z, p.strideX_, out);
    if (rows == 2)
      copyRow(eb, src, d, y + 1, z, p.strideX_, out + eb);  // the next row, interleaved
  }
  std::memset(p.data_.get() + p.bytes_ - kSlack, 0, kSlack);
  return p;
}

}  // namespace volcast::cpu
