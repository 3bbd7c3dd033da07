// vtk.js HttpDataSetReader folders (NAME.vti/index.json + data/<id>[.gz]): JSON metadata
// (extent, spacing, origin, direction) and the active point scalars as a raw or gzip'd array.
#include <nlohmann/json.hpp>

#include <filesystem>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "model/enum_names.h"
#include "model/json_document.h"
#include "volcast/error.h"
#include "volcast/json_limits.h"

namespace volcast::io {

namespace {

std::optional<StoredType> jsType(const std::string& t) {
  constexpr EnumName<StoredType> kTypes[] = {
      {StoredType::I8, "Int8Array"},         {StoredType::U8, "Uint8Array"},
      {StoredType::U8, "Uint8ClampedArray"}, {StoredType::I16, "Int16Array"},
      {StoredType::U16, "Uint16Array"},      {StoredType::I32, "Int32Array"},
      {StoredType::U32, "Uint32Array"},      {StoredType::I64, "BigInt64Array"},
      {StoredType::U64, "BigUint64Array"},   {StoredType::F32, "Float32Array"},
      {StoredType::F64, "Float64Array"}};
  return valueNamed(kTypes, t);
}

template <std::size_t N>
std::array<double, N> numbers(const nlohmann::json& j, const char* key, const std::string& file,
                              std::array<double, N> fallback) {
  if (!j.contains(key)) return fallback;
  const auto& v = j[key];
  if (!v.is_array() || v.size() != N) {
    throwBadInput(file, key, std::to_string(N) + " numbers", quote(v.dump()));
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!v[i].is_number())
      throwBadInput(file, key, std::to_string(N) + " numbers", quote(v.dump()));
    out[i] = v[i].get<double>();
  }
  return out;
}

}  // namespace

Volume readVtkJs(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  const auto bytes = f->bytes();
  nlohmann::json j = parseJsonDocument(asText(bytes), file, "vtk.js dataset metadata");
  try {
    if (!j.is_object() || j.value("vtkClass", "") != "vtkImageData") {
      throwBadInput(file, "vtkClass", "vtkImageData",
                    j.is_object() && j.contains("vtkClass") ? quote(j["vtkClass"].dump()) : "none");
    }
    const auto ext = numbers<6>(j, "extent", file, {0, -1, 0, -1, 0, -1});
    int64_t dims[3];
    for (int a = 0; a < 3; ++a) {
      if (!(ext[2 * a + 1] >= ext[2 * a]) || ext[2 * a + 1] - ext[2 * a] >= 2147483647.0 ||
          ext[2 * a] != std::floor(ext[2 * a]) || ext[2 * a + 1] != std::floor(ext[2 * a + 1])) {
        throwBadInput(file, "extent", "integer min <= max per axis", quote(j["extent"].dump()));
      }
      dims[a] = int64_t(ext[2 * a + 1] - ext[2 * a]) + 1;
    }
    checkDims(file, "extent", dims, 3);
    const auto spacing = numbers<3>(j, "spacing", file, {1, 1, 1});
    const auto origin = numbers<3>(j, "origin", file, {0, 0, 0});
    const auto dir = numbers<9>(j, "direction", file, {1, 0, 0, 0, 1, 0, 0, 0, 1});
    if (!j.contains("pointData") || !j["pointData"].contains("arrays") ||
        !j["pointData"]["arrays"].is_array() || j["pointData"]["arrays"].empty()) {
      throwBadInput(file, "pointData.arrays", "at least one array", "none");
    }
    const auto& arrays = j["pointData"]["arrays"];
    // The active scalars (registration setScalars), else the first array.
    const nlohmann::json* data = nullptr;
    for (const auto& a : arrays) {
      if (!a.is_object() || !a.contains("data") || !a["data"].is_object()) continue;
      const auto& d = a["data"];
      if (!data) data = &d;
      if (d.contains("ref") && d["ref"].is_object() &&
          d["ref"].value("registration", "") == "setScalars") {
        data = &d;
        break;
      }
    }
    if (!data) throwBadInput(file, "pointData.arrays", "an array with data", "none");
    const auto& d = *data;
    const int comps = d.value("numberOfComponents", 1);
    if (comps != 1)
      throwBadInput(file, "numberOfComponents", "1 (a scalar volume)", std::to_string(comps));
    const std::string typeName = d.value("dataType", "");
    const auto stored = jsType(typeName);
    if (!stored)
      throwBadInput(file, "dataType", "a typed-array name (Uint8Array, ...)", quote(typeName));
    if (!d.contains("ref") || !d["ref"].is_object()) {
      throwBadInput(file, "ref", "a reference to the data file", "none");
    }
    const auto& ref = d["ref"];
    const std::string encode = ref.value("encode", "LittleEndian");
    if (encode != "LittleEndian" && encode != "BigEndian") {
      throwBadInput(file, "ref.encode", "LittleEndian or BigEndian", quote(encode));
    }
    const std::string id = ref.value("id", "");
    const std::string basepath = ref.value("basepath", "");
    if (id.empty() || id.find('/') != std::string::npos || id.find("..") != std::string::npos) {
      throwBadInput(file, "ref.id", "a data file id", quote(id));
    }
    const uint64_t count = uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]);
    if (d.contains("size") && d["size"].get<uint64_t>() != count) {
      throwBadInput(file, "size", std::to_string(count) + " (the extent's points)",
                    d["size"].dump());
    }
    // The data file: basepath/id, gzip'd as id.gz (the usual) or plain.
    std::string path =
        ctx.resolve((std::filesystem::path(basepath) / (id + ".gz")).string(), "ref.id");
    bool gz = true;
    if (!std::filesystem::exists(path)) {
      const std::string plain =
          ctx.resolve((std::filesystem::path(basepath) / id).string(), "ref.id");
      if (!std::filesystem::exists(plain)) {
        throwBadInput(file, "ref.id", "a data file " + path + " (or without .gz)", "none");
      }
      path = plain;
      gz = false;
    }
    const auto df = ctx.open(path, "ref.id");
    VolumeSpec spec;
    spec.geometry.dims = {dims[0], dims[1], dims[2]};
    spec.geometry.spacing = spacing;
    spec.geometry.spacingField = "spacing";
    for (int i = 0; i < 9; ++i)
      spec.geometry.direction[i] = dir[i];
    for (int r = 0; r < 3; ++r) {
      spec.geometry.origin[r] = origin[r];
      for (int a = 0; a < 3; ++a)
        spec.geometry.origin[r] += dir[r * 3 + a] * ext[2 * a] * spacing[a];
    }
    spec.stored = *stored;
    spec.endian = encode == "BigEndian" ? Endian::Big : Endian::Little;
    spec.dimsField = "extent";
    spec.maxDecodedBytes = (long double)df->size() * (gz ? kMaxDeflateRatio : 1.0);
    spec.dataWhat = gz ? "gzip data" : "raw data";
    if (!gz) {
      if (df->size() < count * storedSize(*stored)) {
        throwBadInput(path, "data", std::to_string(count * storedSize(*stored)) + " bytes",
                      std::to_string(df->size()) + " bytes (truncated)");
      }
      if (auto v = tryWrapMapped(spec, df, 0, ctx)) return std::move(*v);
    }
    VolumeBuilder b(spec, ctx);
    Progress progress = ctx.progress(df->size());
    if (gz) {
      InflateReader r(df->bytes(), path, "gzip data");
      pumpVoxels(r, b.writer(), b.storedBytes(), path, "gzip data", &progress);
    } else {
      SpanReader r(df->bytes());
      pumpVoxels(r, b.writer(), b.storedBytes(), path, "data", &progress);
    }
    return b.finish();
  } catch (const nlohmann::json::exception& e) {
    throwBadInput(file, "JSON fields", "vtk.js image metadata of the right types", e.what());
  }
}

}  // namespace volcast::io
