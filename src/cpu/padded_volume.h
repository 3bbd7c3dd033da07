// The fast path's copy of the voxels (built once per volume): the same x-fastest order with an
// apron of kApron voxels on every side that repeats the edge voxel, so that reading voxel i of
// an axis reads voxel clamp(i, 0, n - 1) for any i in [-kApron, n - 1 + kApron] -- the reference
// sampler's clamp-to-edge without a clamp -- and the four voxels x - 1 .. x + 2 of a row that a
// sample and its x-gradient need are adjacent (one 32-bit load for u8, two for 16-bit types).
// The storage is 2 MiB aligned and asks for transparent huge pages: a ray that crosses slices
// then touches few TLB entries. Gathers address it with 32-bit byte offsets, so the padded
// volume must stay under 2 GiB (fits()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/vec.h"
#include "volcast/volume.h"

namespace volcast::cpu {

class PaddedVolume {
 public:
  static constexpr int kApron = 2;

  // Whether the padded copy is addressable with 32-bit byte offsets.
  static bool fits(const Volume& volume) noexcept;
  // threads: 0 = all hardware threads.
  static PaddedVolume build(const Volume& volume, int threads = 0);

  bool empty() const noexcept { return !data_; }
  VoxelType type() const noexcept { return type_; }
  core::Int3 dims() const noexcept { return dims_; }
  int elementBytes() const noexcept { return elementBytes_; }
  // Element strides of the padded grid (rows of dims.x + 2 * kApron elements).
  int64_t strideY() const noexcept { return strideY_; }
  int64_t strideZ() const noexcept { return strideZ_; }
  // First byte of the padded grid: voxel (-kApron, -kApron, -kApron).
  const uint8_t* base() const noexcept { return data_.get(); }
  // Byte offset of voxel (x, y, z), each in [-kApron, n - 1 + kApron].
  int64_t byteOffset(int x, int y, int z) const noexcept {
    return ((int64_t(z) + kApron) * strideZ_ + (int64_t(y) + kApron) * strideY_ + x + kApron) *
           elementBytes_;
  }
  size_t bytes() const noexcept { return bytes_; }
  bool hugePages() const noexcept { return hugePages_; }
  // The source volume this copy was made from (a new volume needs a new copy).
  const std::byte* source() const noexcept { return source_; }

 private:
  struct Free {
    void operator()(uint8_t* p) const noexcept;
  };
  std::unique_ptr<uint8_t, Free> data_;
  VoxelType type_ = VoxelType::U8;
  core::Int3 dims_;
  int elementBytes_ = 1;
  int64_t strideY_ = 0, strideZ_ = 0;
  size_t bytes_ = 0;
  bool hugePages_ = false;
  const std::byte* source_ = nullptr;
};

}  // namespace volcast::cpu
