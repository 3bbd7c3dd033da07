// The fast path's copy of the voxels (built once per volume), laid out for the SIMD march's
// 32-bit gathers:
//  - an apron of kApron voxels on every side repeats the edge voxel, so reading voxel i of an
//    axis reads voxel clamp(i, 0, n - 1) for any i in [-kApron, n - 1 + kApron] -- the reference
//    sampler's clamp-to-edge without a clamp;
//  - Linear (16- and 32-bit voxels): x-fastest rows, so the voxels x - 1 .. x + 2 of a row that a
//    sample and its x-gradient need are adjacent;
//  - PairedRows (u8): each row is stored interleaved with the next one, byte pairs
//    (v(x, y), v(x, y + 1)), so one 32-bit load returns the four voxels of a cell's face
//    (x, x + 1) x (y, y + 1): two gathers per trilinear sample instead of four. Twice the bytes.
// The storage is 2 MiB aligned and asks for transparent huge pages. Gathers address it with
// 32-bit byte offsets, so the copy must stay under 2 GiB (fits()).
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
  enum class Layout { Linear, PairedRows };

  // Whether the copy is addressable with 32-bit byte offsets.
  static bool fits(const Volume& volume) noexcept;
  // threads: 0 = all hardware threads.
  static PaddedVolume build(const Volume& volume, int threads = 0);

  bool empty() const noexcept { return !data_; }
  Layout layout() const noexcept { return layout_; }
  VoxelType type() const noexcept { return type_; }
  core::Int3 dims() const noexcept { return dims_; }
  // Bytes between neighbours along x, y and z (PairedRows: between pairs and pair rows).
  int64_t strideX() const noexcept { return strideX_; }
  int64_t strideY() const noexcept { return strideY_; }
  int64_t strideZ() const noexcept { return strideZ_; }
  const uint8_t* base() const noexcept { return data_.get(); }
  // Byte offset of voxel (x, y, z) (PairedRows: of the pair (x, y), (x, y + 1)), each coordinate
  // in [-kApron, n - 1 + kApron].
  int64_t byteOffset(int x, int y, int z) const noexcept {
    return (int64_t(z) + kApron) * strideZ_ + (int64_t(y) + kApron) * strideY_ +
           (int64_t(x) + kApron) * strideX_;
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
  Layout layout_ = Layout::Linear;
  VoxelType type_ = VoxelType::U8;
  core::Int3 dims_;
  int64_t strideX_ = 1, strideY_ = 0, strideZ_ = 0;
  size_t bytes_ = 0;
  bool hugePages_ = false;
  const std::byte* source_ = nullptr;
};

}  // namespace volcast::cpu
