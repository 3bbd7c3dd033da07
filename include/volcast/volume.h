// A volume on the host: typed voxels (x fastest), dimensions, spacing, origin, direction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace volcast {

enum class VoxelType { U8, U16, I16, F32 };
// Where the voxels are: host memory, or CUDA device memory (only the CUDA backend reads those).
enum class VoxelMemory { Host, CudaDevice };

std::size_t voxelSize(VoxelType t) noexcept;
std::string_view toString(VoxelType t) noexcept;
std::optional<VoxelType> parseVoxelType(std::string_view s) noexcept;  // u8, u16, i16, f32
// The scale the GPU's normalised reads apply (u8 1/255, u16 1/65535, i16 1/32767, f32 1):
// "sample units" = stored value * scale, identical on both backends.
float sampleScale(VoxelType t) noexcept;

struct Dims {
  int64_t x = 0, y = 0, z = 0;
  int64_t count() const noexcept { return x * y * z; }
  bool operator==(const Dims&) const = default;
};

struct ValueRange {
  double min = 0, max = 0;
};

class Volume {
 public:
  Volume() = default;

  // Allocates zeroed voxels. Refuses, before allocating, zero or negative dims, a product that
  // overflows, or more bytes than maxBytes (default: the machine's physical memory).
  static Volume allocate(Dims dims, VoxelType type, const std::string& what = "volume",
                         std::optional<uint64_t> maxBytes = std::nullopt);
  // allocate's checks, but the voxels are left as the allocator gives them: for a caller that
  // writes every voxel before anything reads one (a copy, a receive). Zeroing a buffer about to
  // be overwritten cost a third of a distributed part's read (docs/distributed.md, Reading).
  static Volume allocateForOverwrite(Dims dims, VoxelType type, const std::string& what = "volume",
                                     std::optional<uint64_t> maxBytes = std::nullopt);
  // Views voxels owned elsewhere (e.g. a memory-mapped file); owner keeps them alive.
  static Volume wrap(Dims dims, VoxelType type, std::shared_ptr<void> owner, std::byte* data);
  // Views voxels in CUDA device memory (e.g. a CuPy array's), x fastest and contiguous. Only the
  // CUDA backend renders them, copying device to device; the host never reads them, so the
  // caller gives their value range.
  static Volume wrapDevice(Dims dims, VoxelType type, std::shared_ptr<void> owner,
                           std::byte* deviceData, ValueRange range);

  Dims dims() const noexcept { return dims_; }
  VoxelType type() const noexcept { return type_; }
  uint64_t voxelCount() const noexcept { return uint64_t(dims_.count()); }
  uint64_t byteSize() const noexcept { return voxelCount() * voxelSize(type_); }
  bool empty() const noexcept { return data_ == nullptr; }
  VoxelMemory memory() const noexcept { return memory_; }

  const std::byte* data() const noexcept { return data_; }
  std::byte* mutableData() noexcept {
    range_.reset();
    return data_;
  }
  template <class T>
  const T* as() const noexcept {
    return reinterpret_cast<const T*>(data_);
  }
  template <class T>
  T* mutableAs() noexcept {
    range_.reset();
    return reinterpret_cast<T*>(data_);
  }

  // Stored value of voxel (x, y, z) as double (no bounds check beyond an assert).
  double valueAt(int64_t x, int64_t y, int64_t z) const noexcept;

  std::array<float, 3> spacing{1, 1, 1};  // world units per voxel step, per axis
  std::array<float, 3> origin{0, 0, 0};   // world position of voxel (0,0,0)
  // Row-major 3x3; columns are the world directions of the index axes (recorded; the renderer
  // uses the axis-aligned frame after readers have applied flips and permutations).
  std::array<float, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::string source;  // where it came from, for messages

  // Min and max stored value (finite values only); computed once, cached.
  ValueRange valueRange() const;

  // Float volumes: replaces NaN and +-Inf by the smallest finite value (they render as empty
  // under any TF that is empty at the bottom of its window). Returns how many were replaced.
  uint64_t replaceNonFinite();

 private:
  Dims dims_;
  VoxelType type_ = VoxelType::U8;
  std::shared_ptr<void> owner_;
  std::byte* data_ = nullptr;
  VoxelMemory memory_ = VoxelMemory::Host;
  mutable std::optional<ValueRange> range_;
};

// Physical memory of this machine in bytes (the default ceiling for allocations).
uint64_t physicalMemoryBytes() noexcept;

}  // namespace volcast
