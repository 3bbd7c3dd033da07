// FreeSurfer MGH / MGZ (gzip'd MGH): a 284-byte big-endian header (dims, type, spacing, the
// direction cosines Mdc and the centre c_ras), then the voxels. RAS geometry, converted to LPS.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <utility>

#include "io/byte_order.h"
#include "io/readers.h"
#include "io/streams.h"
#include "io/volume_builder.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

constexpr std::size_t kHeaderBytes = 284;  // up to and including c_ras (unused tail padded)

int32_t beInt(const unsigned char* p) {
  return int32_t((uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) |
                 uint32_t(p[3]));
}
int16_t beShort(const unsigned char* p) {
  return int16_t((uint16_t(p[0]) << 8) | uint16_t(p[1]));
}
float beFloat(const unsigned char* p) {
  const uint32_t u = uint32_t(beInt(p));
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

Volume readMgh(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  const auto bytes = f->bytes();
  const bool gz = bytes.size() >= 2 && bytes[0] == std::byte{0x1f} && bytes[1] == std::byte{0x8b};
  std::unique_ptr<ByteReader> reader;
  if (gz) {
    reader = std::make_unique<InflateReader>(bytes, file, "gzip data");
  } else {
    reader = std::make_unique<SpanReader>(bytes);
  }
  unsigned char h[kHeaderBytes];
  if (reader->read(reinterpret_cast<std::byte*>(h), kHeaderBytes) != kHeaderBytes) {
    throwBadInput(file, "header", std::to_string(kHeaderBytes) + " header bytes",
                  "the file ending early");
  }
  const int32_t version = beInt(h);
  if (version != 1) throwBadInput(file, "version", "1", std::to_string(version));
  const int64_t dims[3] = {beInt(h + 4), beInt(h + 8), beInt(h + 12)};
  checkDims(file, "dimensions", dims, 3);
  const int32_t frames = beInt(h + 16);
  if (frames < 1) throwBadInput(file, "frames", "at least 1", std::to_string(frames));
  const int32_t type = beInt(h + 20);
  constexpr std::pair<int32_t, StoredType> kTypes[] = {
      {0, StoredType::U8}, {1, StoredType::I32}, {3, StoredType::F32}, {4, StoredType::I16}};
  const auto known = std::find_if(std::begin(kTypes), std::end(kTypes),
                                  [&](const auto& row) { return row.first == type; });
  if (known == std::end(kTypes)) {
    throwBadInput(file, "type", "0 (uchar), 1 (int), 3 (float) or 4 (short)", std::to_string(type));
  }
  const StoredType stored = known->second;
  const bool goodRas = beShort(h + 28) > 0;
  VolumeSpec spec;
  spec.stored = stored;
  spec.endian = Endian::Big;
  spec.dimsField = "dimensions";
  FileGeometry& g = spec.geometry;
  g.dims = {dims[0], dims[1], dims[2]};
  Mat3 ras{-1, 0, 0, 0, 0, 1, 0, -1, 0};  // FreeSurfer's default when goodRASFlag is off: LIA
  std::array<double, 3> cRas{0, 0, 0};
  g.spacingField = "spacing (xsize, ysize, zsize)";
  if (goodRas) {
    for (int a = 0; a < 3; ++a) {
      g.spacing[a] = beFloat(h + 30 + 4 * a);
      for (int r = 0; r < 3; ++r)
        ras[r * 3 + a] = beFloat(h + 42 + 12 * a + 4 * r);  // x_r x_a x_s, y_r ...
      cRas[a] = beFloat(h + 78 + 4 * a);
    }
  } else {
    ctx.note("goodRASFlag is off: FreeSurfer's default orientation (LIA, 1 mm) assumed");
  }
  // vox2ras: P = Mdc * diag(spacing) * (index - dims/2) + c_ras (FreeSurfer's centre convention).
  std::array<double, 3> origin = cRas;
  for (int r = 0; r < 3; ++r)
    for (int a = 0; a < 3; ++a)
      origin[r] -= ras[r * 3 + a] * g.spacing[a] * (double(dims[a]) / 2.0);
  g.direction = flipXY(ras);
  g.origin = flipXY(origin);
  if (frames > 1) {
    ctx.note(std::to_string(frames) + " frames: the first one is read");
  }
  const long double have = (long double)(bytes.size() - (gz ? 0 : kHeaderBytes));
  spec.maxDecodedBytes = gz ? have * kMaxDeflateRatio : have;
  spec.dataWhat = gz ? "gzip data" : "raw data";
  const uint64_t need = uint64_t(g.dims.count()) * storedSize(stored);
  if (!gz) {
    if (have < (long double)need) {
      throwBadInput(file, "data", std::to_string(need) + " bytes of voxels",
                    countText(have) + " bytes (truncated)");
    }
    if (auto v = tryWrapMapped(spec, f, kHeaderBytes, ctx)) return std::move(*v);
  }
  VolumeBuilder b(spec, ctx);
  Progress progress = ctx.progress(bytes.size());
  pumpVoxels(*reader, b.writer(), need, file, gz ? "gzip data" : "data", &progress);
  return b.finish();
}

}  // namespace volcast::io
