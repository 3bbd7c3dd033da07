#include "io/voxel_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "volcast/error.h"
#include "volcast/voxel_visit.h"

namespace volcast::io {

namespace {

template <class T>
T load(const std::byte* p, bool swap) noexcept {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// Rounds and clamps to an integer output type (chooseVoxelType picks types that hold the
// values, so clamping only guards against files whose values exceed their declared range).
template <class Out>
Out toOut(double v) noexcept {
  if constexpr (std::is_floating_point_v<Out>) {
    return Out(v);
  } else {
    if (std::isnan(v)) return Out(0);
    v = std::nearbyint(v);
    if (v <= double(std::numeric_limits<Out>::lowest())) return std::numeric_limits<Out>::lowest();
    if (v >= double(std::numeric_limits<Out>::max())) return std::numeric_limits<Out>::max();
    return Out(v);
  }
}

template <class In, class Out>
void convertRow(const std::byte* src, std::size_t n, std::byte* dst, int64_t stride, bool swap,
                const Scaling& s) {
  Out* out = reinterpret_cast<Out*>(dst);
  const bool plain = s.identity();
  for (std::size_t t = 0; t < n; ++t) {
    const In v = load<In>(src + t * sizeof(In), swap);
    Out o;
    if constexpr (std::is_same_v<In, Out>) {
      o = plain ? v : toOut<Out>(double(v) * s.slope + s.intercept);
    } else if constexpr (std::is_floating_point_v<Out>) {
      o = plain ? Out(v) : Out(double(v) * s.slope + s.intercept);
    } else {
      o = toOut<Out>(plain ? double(v) : double(v) * s.slope + s.intercept);
    }
    out[int64_t(t) * stride] = o;
  }
}

template <class Out>
void convertValues(const double* src, std::size_t n, std::byte* dst, int64_t stride,
                   const Scaling& s) {
  Out* out = reinterpret_cast<Out*>(dst);
  for (std::size_t t = 0; t < n; ++t)
    out[int64_t(t) * stride] = toOut<Out>(s.identity() ? src[t] : src[t] * s.slope + s.intercept);
}

template <class Out>
VoxelWriter::RowFn rowFor(StoredType in) {
  return visitStoredType(in,
                         [](auto v) -> VoxelWriter::RowFn { return convertRow<decltype(v), Out>; });
}

}  // namespace

VoxelWriter::VoxelWriter(Volume& out, Dims fileDims, AxisMap map, StoredType stored, bool swapBytes,
                         Scaling scaling)
    : out_(out),
      nx_(fileDims.x),
      ny_(fileDims.y),
      nz_(fileDims.z),
      stored_(stored),
      swap_(swapBytes && storedSize(stored) > 1),
      scaling_(scaling),
      outSize_(voxelSize(out.type())) {
  const Dims od = out.dims();
  const int64_t outStride[3] = {1, od.x, od.x * od.y};
  const int64_t n[3] = {nx_, ny_, nz_};
  for (int a = 0; a < 3; ++a) {
    const int64_t s = outStride[map.outAxis[a]];
    strideFile_[a] = map.flip[a] ? -s : s;
    if (map.flip[a]) base_ += (n[a] - 1) * s;
  }
  total_ = uint64_t(nx_) * uint64_t(ny_) * uint64_t(nz_);
  if (total_ != out.voxelCount()) {
    throw Error(ErrorKind::Runtime, "VoxelWriter: file and volume voxel counts differ");
  }
  visitVoxelType(out.type(), [&](auto v) {
    row_ = rowFor<decltype(v)>(stored);
    values_ = convertValues<decltype(v)>;
  });
  setScaling(scaling);
}

void VoxelWriter::setScaling(Scaling s) {
  scaling_ = s;
  memcpyRows_ =
      strideFile_[0] == 1 && !swap_ && s.identity() && storedFromVoxel(out_.type()) == stored_;
}

std::byte* VoxelWriter::directTarget() noexcept {
  const bool identity =
      base_ == 0 && strideFile_[0] == 1 && strideFile_[1] == nx_ && strideFile_[2] == nx_ * ny_;
  return identity && memcpyRows_ && written_ == 0 ? out_.mutableData() : nullptr;
}

int64_t VoxelWriter::destIndex() const noexcept {
  return base_ + i_ * strideFile_[0] + j_ * strideFile_[1] + k_ * strideFile_[2];
}

void VoxelWriter::advance(uint64_t n) noexcept {
  written_ += n;
  i_ += int64_t(n);
  if (i_ == nx_) {
    i_ = 0;
    if (++j_ == ny_) {
      j_ = 0;
      ++k_;
    }
  }
}

std::size_t VoxelWriter::push(std::span<const std::byte> bytes) {
  if (bytes.empty()) return 0;  // (and data() may be null)
  const std::size_t vs = storedSize(stored_);
  std::size_t used = 0;
  std::byte* dst = out_.mutableData();
  // Finish a voxel split across the previous chunk.
  if (carry_ > 0 && !full()) {
    const std::size_t take = std::min(vs - carry_, bytes.size());
    std::memcpy(carryBytes_ + carry_, bytes.data(), take);
    carry_ += take;
    used += take;
    if (carry_ < vs) return used;
    row_(carryBytes_, 1, dst + destIndex() * int64_t(outSize_), strideFile_[0], swap_, scaling_);
    advance(1);
    carry_ = 0;
  }
  while (!full() && bytes.size() - used >= vs) {
    const uint64_t avail = (bytes.size() - used) / vs;
    const uint64_t run = std::min<uint64_t>(avail, uint64_t(nx_ - i_));
    const std::byte* src = bytes.data() + used;
    std::byte* d = dst + destIndex() * int64_t(outSize_);
    if (memcpyRows_) {
      std::memcpy(d, src, run * vs);
    } else {
      row_(src, run, d, strideFile_[0], swap_, scaling_);
    }
    used += run * vs;
    advance(run);
  }
  if (!full() && used < bytes.size()) {  // a partial voxel at the end of this chunk
    carry_ = bytes.size() - used;
    std::memcpy(carryBytes_, bytes.data() + used, carry_);
    used = bytes.size();
  }
  return used;
}

std::size_t VoxelWriter::pushValues(std::span<const double> values) {
  std::size_t used = 0;
  std::byte* dst = out_.mutableData();
  while (!full() && used < values.size()) {
    const uint64_t run = std::min<uint64_t>(values.size() - used, uint64_t(nx_ - i_));
    values_(values.data() + used, run, dst + destIndex() * int64_t(outSize_), strideFile_[0],
            scaling_);
    used += run;
    advance(run);
  }
  return used;
}

}  // namespace volcast::io
