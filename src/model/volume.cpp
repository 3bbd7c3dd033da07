#include "volcast/volume.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "core/voxel_format.h"
#include "volcast/error.h"
#include "volcast/voxel_visit.h"

namespace volcast {

static_assert(int(VoxelType::U8) == 0 && int(VoxelType::U16) == 1 && int(VoxelType::I16) == 2 &&
                  int(VoxelType::F32) == 3,
              "core::kVoxelFormats is indexed by VoxelType");

std::size_t voxelSize(VoxelType t) noexcept {
  return core::voxelFormat(t).bytes;
}

std::string_view toString(VoxelType t) noexcept {
  return core::voxelFormat(t).name;
}

std::optional<VoxelType> parseVoxelType(std::string_view s) noexcept {
  if (s == "u8" || s == "uint8") return VoxelType::U8;
  if (s == "u16" || s == "uint16") return VoxelType::U16;
  if (s == "i16" || s == "int16") return VoxelType::I16;
  if (s == "f32" || s == "float" || s == "float32") return VoxelType::F32;
  return std::nullopt;
}

float sampleScale(VoxelType t) noexcept {
  return core::voxelFormat(t).scale;
}

uint64_t physicalMemoryBytes() noexcept {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || size <= 0) return uint64_t(1) << 34;
  return uint64_t(pages) * uint64_t(size);
}

Volume Volume::allocate(Dims dims, VoxelType type, const std::string& what,
                        std::optional<uint64_t> maxBytes) {
  Volume v = allocateForOverwrite(dims, type, what, maxBytes);
  std::memset(v.mutableData(), 0, v.byteSize());
  return v;
}

Volume Volume::allocateForOverwrite(Dims dims, VoxelType type, const std::string& what,
                                    std::optional<uint64_t> maxBytes) {
  auto str = [](const Dims& d) {
    return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  };
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) {
    throwBadInput(what, "dimensions", "three positive sizes", str(dims));
  }
  constexpr int64_t kMaxSide = int64_t(1) << 31;  // index arithmetic is 32-bit per axis
  if (dims.x >= kMaxSide || dims.y >= kMaxSide || dims.z >= kMaxSide) {
    throwBadInput(what, "dimensions", "each below 2^31", str(dims));
  }
  const uint64_t limit = maxBytes.value_or(physicalMemoryBytes());
  const uint64_t vs = voxelSize(type);
  // Overflow-safe product check before any allocation.
  const long double bytes = (long double)dims.x * dims.y * dims.z * vs;
  if (bytes > (long double)limit) {
    throwBadInput(what, "dimensions", "at most " + std::to_string(limit) + " bytes of voxels",
                  str(dims) + " x " + std::to_string(vs) + " bytes = " +
                      std::to_string((unsigned long long)std::min<long double>(
                          bytes, (long double)std::numeric_limits<uint64_t>::max())) +
                      " bytes");
  }
  Volume v;
  v.dims_ = dims;
  v.type_ = type;
  auto buffer = std::shared_ptr<std::byte[]>(new std::byte[uint64_t(bytes)]);
  v.data_ = buffer.get();
  v.owner_ = std::move(buffer);
  v.source = what;
  return v;
}

Volume Volume::wrap(Dims dims, VoxelType type, std::shared_ptr<void> owner, std::byte* data) {
  Volume v;
  v.dims_ = dims;
  v.type_ = type;
  v.owner_ = std::move(owner);
  v.data_ = data;
  return v;
}

Volume Volume::wrapDevice(Dims dims, VoxelType type, std::shared_ptr<void> owner,
                          std::byte* deviceData, ValueRange range) {
  Volume v = wrap(dims, type, std::move(owner), deviceData);
  v.memory_ = VoxelMemory::CudaDevice;
  v.range_ = range;
  return v;
}

namespace {
template <class T, class F>
void forEach(const Volume& v, F&& f) {
  const T* p = v.as<T>();
  const uint64_t n = v.voxelCount();
  for (uint64_t i = 0; i < n; ++i)
    f(p[i]);
}
// The finite values' minimum and maximum (min > max when there is none). Branch-free, in
// kLanes independent lanes, so the compiler keeps them in vector registers: the one-lane loop
// with a branch for NaN/Inf ran at ~2 GB/s.
template <class T>
std::pair<T, T> finiteMinMax(const T* p, uint64_t n) {
  constexpr int kLanes = 16;
  constexpr T kBig = std::numeric_limits<T>::max(), kInf = std::numeric_limits<T>::infinity();
  T lo[kLanes], hi[kLanes];
  for (int j = 0; j < kLanes; ++j)
    lo[j] = kInf, hi[j] = -kInf;
  auto take = [&](int j, T x) {
    const bool finite = x >= -kBig && x <= kBig;  // false for NaN and +-Inf
    const T forMin = finite ? x : kInf, forMax = finite ? x : -kInf;
    lo[j] = forMin < lo[j] ? forMin : lo[j];
    hi[j] = forMax > hi[j] ? forMax : hi[j];
  };
  uint64_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (int j = 0; j < kLanes; ++j)
      take(j, p[i + uint64_t(j)]);
  for (int j = 0; i < n; ++i, ++j)
    take(j, p[i]);
  T mn = kInf, mx = -kInf;
  for (int j = 0; j < kLanes; ++j)
    mn = lo[j] < mn ? lo[j] : mn, mx = hi[j] > mx ? hi[j] : mx;
  return {mn, mx};
}

}  // namespace

double Volume::valueAt(int64_t x, int64_t y, int64_t z) const noexcept {
  const uint64_t i = uint64_t((z * dims_.y + y) * dims_.x + x);
  return visitVoxelType(type_, [&](auto tag) { return double(as<decltype(tag)>()[i]); });
}

ValueRange Volume::valueRange() const {
  if (range_) return *range_;
  if (memory_ != VoxelMemory::Host) return ValueRange{};  // device voxels: given at wrapDevice
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  visitVoxelType(type_, [&](auto tag) {
    using T = decltype(tag);
    if constexpr (std::is_floating_point_v<T>) {
      const auto [mn, mx] = finiteMinMax(as<T>(), voxelCount());
      if (mn <= mx) lo = double(mn), hi = double(mx);
      return;
    }
    T mn = std::numeric_limits<T>::max(), mx = std::numeric_limits<T>::lowest();
    forEach<T>(*this, [&](T x) {
      mn = x < mn ? x : mn;
      mx = x > mx ? x : mx;
    });
    if (mn <= mx) lo = double(mn), hi = double(mx);
  });
  if (!(lo <= hi)) lo = hi = 0;
  range_ = ValueRange{lo, hi};
  return *range_;
}

uint64_t Volume::replaceNonFinite() {
  if (type_ != VoxelType::F32 || empty() || memory_ != VoxelMemory::Host) return 0;
  const ValueRange r = valueRange();
  float* p = mutableAs<float>();
  uint64_t replaced = 0;
  for (uint64_t i = 0, n = voxelCount(); i < n; ++i) {
    if (!std::isfinite(p[i])) {
      p[i] = float(r.min);
      ++replaced;
    }
  }
  range_ = r;
  return replaced;
}

}  // namespace volcast
