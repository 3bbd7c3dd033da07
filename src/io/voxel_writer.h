// Takes stored voxels in file order (any chunking: bytes may split a voxel) and writes them
// into the volume: byte swap, type conversion, scaling and the axis permutation/flips, with no
// intermediate copy of the voxels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "io/placement.h"
#include "io/stored_type.h"
#include "volcast/volume.h"

namespace volcast::io {

class VoxelWriter {
 public:
  // out must already have the placement's dims; fileDims are the file's axes.
  VoxelWriter(Volume& out, Dims fileDims, AxisMap map, StoredType stored, bool swapBytes,
              Scaling scaling);

  // Consumes stored bytes; returns how many were used (less than given only once full).
  std::size_t push(std::span<const std::byte> bytes);
  // Values already decoded (ASCII encodings); returns how many were used.
  std::size_t pushValues(std::span<const double> values);
  // Per-slice rescaling (DICOM): applies to voxels pushed afterwards.
  void setScaling(Scaling s);

  // For producers that fill the volume themselves (OpenVDB densify): the output voxels when
  // the layout is the file's (identity map, same type, no scaling), else null.
  std::byte* directTarget() noexcept;
  // Declares every voxel written (after filling directTarget()).
  void markAllWritten() noexcept { written_ = total_; }

  uint64_t voxelsWritten() const noexcept { return written_; }
  uint64_t voxelsLeft() const noexcept { return total_ - written_; }
  uint64_t bytesLeft() const noexcept { return voxelsLeft() * storedSize(stored_) - carry_; }
  bool full() const noexcept { return written_ == total_; }

  using RowFn = void (*)(const std::byte* src, std::size_t n, std::byte* dst, int64_t stride,
                         bool swap, const Scaling& s);
  using ValueFn = void (*)(const double* src, std::size_t n, std::byte* dst, int64_t stride,
                           const Scaling& s);

 private:
  int64_t destIndex() const noexcept;  // output voxel index of the current file voxel
  void advance(uint64_t n) noexcept;   // moves the file index by n voxels within a row

  Volume& out_;
  int64_t nx_, ny_, nz_;
  int64_t strideFile_[3];  // output-index step per +1 along each file axis
  int64_t base_ = 0;       // output index of file voxel (0,0,0)
  int64_t i_ = 0, j_ = 0, k_ = 0;
  uint64_t written_ = 0, total_ = 0;
  StoredType stored_;
  bool swap_;
  Scaling scaling_;
  std::size_t outSize_;
  RowFn row_ = nullptr;
  ValueFn values_ = nullptr;
  bool memcpyRows_ = false;
  std::byte carryBytes_[8]{};
  std::size_t carry_ = 0;
};

}  // namespace volcast::io
