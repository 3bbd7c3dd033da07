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
constexpr size_t kSlack = 64;  // past the last element: no gather ever reads it, but be safe

int bytesOf(VoxelType t) {
  return t == VoxelType::U8 ? 1 : (t == VoxelType::F32 ? 4 : 2);
}

uint64_t paddedBytes(const Volume& v) {
  const Dims d = v.dims();
  const uint64_t a = 2 * PaddedVolume::kApron;
  return (uint64_t(d.x) + a) * (uint64_t(d.y) + a) * (uint64_t(d.z) + a) * bytesOf(v.type()) +
         kSlack;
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
  p.dims_ = {int(d.x), int(d.y), int(d.z)};
  p.elementBytes_ = bytesOf(p.type_);
  p.strideY_ = d.x + 2 * kApron;
  p.strideZ_ = p.strideY_ * (d.y + 2 * kApron);
  p.bytes_ = size_t(paddedBytes(volume));
  p.source_ = volume.data();
  const size_t rounded = (p.bytes_ + kHugePage - 1) / kHugePage * kHugePage;
  p.data_.reset(static_cast<uint8_t*>(std::aligned_alloc(kHugePage, rounded)));
  if (!p.data_) throw Error(ErrorKind::Runtime, "padded volume: out of memory");
  p.hugePages_ = madvise(p.data_.get(), rounded, MADV_HUGEPAGE) == 0;

  // Row by row: each padded row is the clamped source row with its x apron repeated.
  const int eb = p.elementBytes_;
  const auto* src = reinterpret_cast<const uint8_t*>(volume.data());
  const int64_t rows = (d.y + 2 * kApron) * (d.z + 2 * kApron);
  const int n = threads > 0 ? threads : omp_get_num_procs();
#pragma omp parallel for num_threads(n) schedule(static)
  for (int64_t row = 0; row < rows; ++row) {
    const int64_t py = row % (d.y + 2 * kApron), pz = row / (d.y + 2 * kApron);
    const int64_t y = std::clamp<int64_t>(py - kApron, 0, d.y - 1);
    const int64_t z = std::clamp<int64_t>(pz - kApron, 0, d.z - 1);
    const uint8_t* in = src + (z * d.y + y) * d.x * eb;
    uint8_t* out = p.data_.get() + row * p.strideY_ * eb;
    for (int a = 0; a < kApron; ++a) {
      std::memcpy(out + a * eb, in, size_t(eb));
      std::memcpy(out + (kApron + d.x + a) * eb, in + (d.x - 1) * eb, size_t(eb));
    }
    std::memcpy(out + kApron * eb, in, size_t(d.x * eb));
  }
  std::memset(p.data_.get() + p.bytes_ - kSlack, 0, kSlack);
  return p;
}

}  // namespace volcast::cpu
