#include "io/volume_builder.h"

#include "io/byte_order.h"
#include "io/streams.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {
std::string dimsText(const int64_t* d, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += std::to_string(d[i]);
  }
  return s;
}
}  // namespace

void checkDims(const std::string& file, const std::string& field, const int64_t* dims, int n) {
  for (int i = 0; i < n; ++i) {
    if (dims[i] <= 0) throwBadInput(file, field, "positive sizes", dimsText(dims, n));
    if (dims[i] >= (int64_t(1) << 31)) {
      throwBadInput(file, field, "sizes below 2^31", dimsText(dims, n));
    }
  }
  // Products of the sizes (and x 8 bytes) must not overflow in any later arithmetic.
  long double count = 1;
  for (int i = 0; i < n; ++i)
    count *= (long double)dims[i];
  if (count > (long double)(int64_t(1) << 56)) {
    throwBadInput(file, field, "at most 2^56 voxels", dimsText(dims, n));
  }
}

VolumeBuilder::VolumeBuilder(const VolumeSpec& spec, const LoadContext& ctx)
    : spec_(spec), ctx_(ctx) {
  const Dims& d = spec.geometry.dims;
  const int64_t dims[3] = {d.x, d.y, d.z};
  checkDims(ctx.path, spec.dimsField, dims, 3);
  const long double need = (long double)d.x * d.y * d.z * storedSize(spec.stored);
  checkPlausibleSize(ctx.path, spec.dimsField, need, spec.maxDecodedBytes, 1.0, spec.dataWhat);
  const Placement p = placeAxisAligned(spec.geometry, ctx.path);
  TypeChoice t = chooseVoxelType(spec.stored, spec.scaling, spec.storedRange);
  if (spec.forceFloat) t.type = VoxelType::F32;
  volume_ = Volume::allocate(p.dims, t.type, ctx.path, ctx.maxBytes);
  volume_.spacing = p.spacing;
  volume_.origin = p.origin;
  volume_.direction = p.direction;
  if (!t.note.empty()) ctx.note(t.note);
  if (const std::string r = describeReorientation(spec.geometry, p.map); !r.empty()) ctx.note(r);
  writer_ = std::make_unique<VoxelWriter>(volume_, d, p.map, spec.stored,
                                          spec.endian == Endian::Big, spec.scaling);
}

uint64_t VolumeBuilder::storedBytes() const noexcept {
  return spec_.geometry.dims.count() * storedSize(spec_.stored);
}

Volume VolumeBuilder::finish() {
  if (!writer_->full()) {
    throwBadInput(ctx_.path, "data",
                  std::to_string(storedBytes()) + " bytes of voxels (" +
                      std::to_string(spec_.geometry.dims.count()) + " voxels)",
                  std::to_string(writer_->voxelsWritten()) + " voxels (truncated)");
  }
  volume_.source = ctx_.path;
  return std::move(volume_);
}

std::optional<Volume> tryWrapMapped(const VolumeSpec& spec, const std::shared_ptr<MappedFile>& f,
                                    uint64_t offset, const LoadContext& ctx) {
  std::byte* base = f->wrappableData();
  if (!base || !spec.scaling.identity() || spec.forceFloat) return std::nullopt;
  const TypeChoice t = chooseVoxelType(spec.stored, spec.scaling, spec.storedRange);
  if (storedFromVoxel(t.type) != spec.stored) return std::nullopt;
  const Dims& d = spec.geometry.dims;
  const int64_t dims[3] = {d.x, d.y, d.z};
  checkDims(ctx.path, spec.dimsField, dims, 3);
  const Placement p = placeAxisAligned(spec.geometry, ctx.path);
  if (!p.map.identity()) return std::nullopt;
  const std::size_t vs = storedSize(spec.stored);
  if (offset % vs != 0) return std::nullopt;  // would be misaligned for typed access
  const long double need = (long double)d.x * d.y * d.z * vs;
  if ((long double)offset + need > (long double)f->size()) return std::nullopt;  // caller errs
  if (need > (long double)ctx.maxBytes) {
    Volume::allocate(d, t.type, ctx.path, ctx.maxBytes);  // throws the ceiling's message
  }
  std::byte* data = base + offset;
  Volume v = Volume::wrap(p.dims, t.type, std::shared_ptr<void>(f, base), data);
  if (spec.endian == Endian::Big) swapToNative(data, v.voxelCount(), vs);  // private pages
  v.spacing = p.spacing;
  v.origin = p.origin;
  v.direction = p.direction;
  v.source = ctx.path;
  return v;
}

std::pair<VoxelType, Placement> checkInPlace(const VolumeSpec& spec, const std::string& file,
                                             const InPlaceFields& fields, bool allowReorient) {
  std::optional<VoxelType> type;
  for (VoxelType t : {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32}) {
    if (storedFromVoxel(t) == spec.stored) type = t;
  }
  if (!type) {
    throwBadInput(file, fields.type, "8-bit or 16-bit integers or 32-bit floats (to map in place)",
                  std::string(storedName(spec.stored)));
  }
  if (voxelSize(*type) > 1 && spec.endian == Endian::Big) {
    throwBadInput(file, fields.endian,
                  "little-endian (big-endian data needs a byte swap: load it without mapping)",
                  "big-endian");
  }
  const Placement p = placeAxisAligned(spec.geometry, file, fields.directions);
  if (!allowReorient && !p.map.identity()) {
    throwBadInput(file, fields.orientation,
                  "index axes along L, P, S with positive spacings (to map in place; the loader "
                  "reorients the rest)",
                  describeReorientation(spec.geometry, p.map));
  }
  return {*type, p};
}

}  // namespace volcast::io
