// Headerless raw volumes: dims, type, spacing and byte order come from the caller's flags, from
// a small JSON sidecar (FILE.json), or from the file name (name_64x64x32_uint8.raw).
#include <nlohmann/json.hpp>

#include <array>
#include <cctype>
#include <filesystem>
#include <optional>
#include <vector>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "model/json_document.h"
#include "volcast/error.h"
#include "volcast/input_file.h"
#include "volcast/io.h"
#include "volcast/json_limits.h"

namespace volcast {

namespace io {

namespace {

constexpr uint64_t kMaxSidecarBytes = uint64_t(1) << 20;  // a few lines of JSON

struct RawDescription {
  Dims dims;
  StoredType type = StoredType::U8;
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  Endian endian = Endian::Little;
  uint64_t headerBytes = 0;
  std::string spacingField = "spacing";
};

std::optional<StoredType> rawTypeName(std::string_view s) {
  const std::string t = toLower(s);
  if (t == "uint8" || t == "u8" || t == "uchar" || t == "ubyte") return StoredType::U8;
  if (t == "int8" || t == "i8" || t == "char" || t == "byte") return StoredType::I8;
  if (t == "uint16" || t == "u16" || t == "ushort") return StoredType::U16;
  if (t == "int16" || t == "i16" || t == "short") return StoredType::I16;
  if (t == "uint32" || t == "u32" || t == "uint") return StoredType::U32;
  if (t == "int32" || t == "i32" || t == "int") return StoredType::I32;
  if (t == "float32" || t == "f32" || t == "float") return StoredType::F32;
  if (t == "float64" || t == "f64" || t == "double") return StoredType::F64;
  return std::nullopt;
}

Volume readRawDescription(const std::shared_ptr<MappedFile>& f, const RawDescription& d,
                          const LoadContext& ctx, const std::string& dimsField) {
  const int64_t dims[3] = {d.dims.x, d.dims.y, d.dims.z};
  checkDims(ctx.path, dimsField, dims, 3);
  const long double need = (long double)d.dims.x * d.dims.y * d.dims.z * storedSize(d.type);
  if (need + (long double)d.headerBytes != (long double)f->size()) {
    throwBadInput(ctx.path, "file size",
                  std::to_string(d.headerBytes) + " + " + std::to_string(d.dims.x) + "x" +
                      std::to_string(d.dims.y) + "x" + std::to_string(d.dims.z) + " x " +
                      std::to_string(storedSize(d.type)) + " bytes (" +
                      std::string(storedName(d.type)) + ")",
                  std::to_string(f->size()) + " bytes");
  }
  VolumeSpec spec;
  spec.geometry.dims = d.dims;
  spec.geometry.spacing = d.spacing;
  spec.geometry.spacingField = d.spacingField;
  spec.geometry.origin = d.origin;
  spec.stored = d.type;
  spec.endian = d.endian;
  spec.dimsField = dimsField;
  spec.maxDecodedBytes = (long double)f->size();
  spec.dataWhat = "raw data";
  if (auto v = tryWrapMapped(spec, f, d.headerBytes, ctx)) return std::move(*v);
  VolumeBuilder b(spec, ctx);
  SpanReader r(f->bytes().subspan(std::size_t(d.headerBytes)));
  Progress progress = ctx.progress(f->size());
  pumpVoxels(r, b.writer(), b.storedBytes(), ctx.path, "data", &progress);
  return b.finish();
}

RawDescription fromSidecar(const std::string& sidecar, const std::string& rawPath) {
  const std::string text = readInputFile(sidecar, kMaxSidecarBytes, "sidecar");
  nlohmann::json j = parseJsonDocument(text, sidecar, "a raw-volume description");
  RawDescription d;
  try {
    const auto dims = j.at("dims").get<std::vector<int64_t>>();
    if (dims.size() != 3) throwBadInput(sidecar, "dims", "3 sizes", std::to_string(dims.size()));
    d.dims = {dims[0], dims[1], dims[2]};
    const std::string type = j.at("type").get<std::string>();
    const auto t = rawTypeName(type);
    if (!t)
      throwBadInput(sidecar, "type", "uint8|int8|uint16|int16|uint32|int32|float32|float64",
                    quote(type));
    d.type = *t;
    if (j.contains("spacing")) {
      const auto s = j["spacing"].get<std::vector<double>>();
      if (s.size() != 3) throwBadInput(sidecar, "spacing", "3 numbers", std::to_string(s.size()));
      d.spacing = {s[0], s[1], s[2]};
      d.spacingField = sidecar + " spacing";
    }
    if (j.contains("origin")) {
      const auto o = j["origin"].get<std::vector<double>>();
      if (o.size() != 3) throwBadInput(sidecar, "origin", "3 numbers", std::to_string(o.size()));
      d.origin = {o[0], o[1], o[2]};
    }
    if (j.contains("endian")) {
      const std::string e = j["endian"].get<std::string>();
      if (e != "little" && e != "big") throwBadInput(sidecar, "endian", "little|big", quote(e));
      d.endian = e == "big" ? Endian::Big : Endian::Little;
    }
    if (j.contains("headerBytes")) d.headerBytes = j["headerBytes"].get<uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throwBadInput(sidecar, "JSON fields",
                  "dims [x,y,z], type, optional spacing/origin/endian/headerBytes", e.what());
  }
  (void)rawPath;
  return d;
}

}  // namespace

Volume readRawWith(const std::shared_ptr<MappedFile>& f, const RawParams& p,
                   const LoadContext& ctx) {
  RawDescription d;
  d.dims = p.dims;
  d.type = storedFromVoxel(p.type);
  d.spacing = {p.spacing[0], p.spacing[1], p.spacing[2]};
  d.endian = p.endian;
  d.headerBytes = p.headerBytes;
  d.spacingField = "--spacing";
  return readRawDescription(f, d, ctx, "--dims");
}

Volume readRawDescribed(const std::string& path, const LoadContext& ctx) {
  const std::string sidecar = path + ".json";
  if (std::filesystem::exists(sidecar)) {
    const RawDescription d = fromSidecar(sidecar, path);
    return readRawDescription(ctx.open(path, "file"), d, ctx, sidecar + " dims");
  }
  // name_64x64x32_uint8.raw: dims and type in the name (kan_inr, Open SciVis naming).
  const std::string name = std::filesystem::path(path).filename().string();
  std::vector<std::string> words;  // runs of letters and digits
  for (std::size_t i = 0; i < name.size();) {
    std::size_t j = i;
    while (j < name.size() && std::isalnum((unsigned char)name[j]))
      ++j;
    if (j > i) words.push_back(name.substr(i, j - i));
    i = j + 1;
  }
  std::optional<std::array<int64_t, 3>> dims;
  std::optional<StoredType> type;
  for (const std::string& w : words) {
    // "64x64x32": three whole numbers joined by 'x'.
    const std::size_t x1 = w.find('x'), x2 = x1 == std::string::npos ? x1 : w.find('x', x1 + 1);
    if (!dims && x2 != std::string::npos && w.find('x', x2 + 1) == std::string::npos) {
      const auto a = parseInt(w.substr(0, x1)), b = parseInt(w.substr(x1 + 1, x2 - x1 - 1)),
                 c = parseInt(w.substr(x2 + 1));
      if (a && b && c && std::isdigit((unsigned char)w[0])) dims = std::array{*a, *b, *c};
    }
    if (!type) type = rawTypeName(w);
  }
  if (dims && type) {
    RawDescription d;
    d.dims = {(*dims)[0], (*dims)[1], (*dims)[2]};
    d.type = *type;
    ctx.note("raw dims " + std::to_string(d.dims.x) + "x" + std::to_string(d.dims.y) + "x" +
             std::to_string(d.dims.z) + " and type " + std::string(storedName(*type)) +
             " taken from the file name (spacing 1,1,1)");
    return readRawDescription(ctx.open(path, "file"), d, ctx, "file name dims");
  }
  throw Error(ErrorKind::Usage,
              path + ": raw volumes need --dims X,Y,Z and --type u8|u16|i16|f32, a sidecar " +
                  sidecar + ", or dims and type in the name (name_64x64x32_uint8.raw)");
}

}  // namespace io

Volume loadRaw(const std::string& path, const RawParams& params) {
  LoadOptions o;
  o.raw = params;
  o.format = "raw";
  return loadVolume(path, o);
}

}  // namespace volcast
