// VTK XML ImageData (.vti): the point-data scalars, inline (ascii or base64 binary) or appended
// (raw or base64), uncompressed or zlib-compressed in VTK's block layout, UInt32 or UInt64
// headers, either byte order.
#include <cctype>
#include <cmath>
#include <cstring>
#include <vector>

#include "io/byte_order.h"
#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "io/xml_document.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

std::optional<StoredType> vtiType(const std::string& t) {
  if (t == "Int8" || t == "Char") return StoredType::I8;
  if (t == "UInt8" || t == "UnsignedChar") return StoredType::U8;
  if (t == "Int16" || t == "Short") return StoredType::I16;
  if (t == "UInt16" || t == "UnsignedShort") return StoredType::U16;
  if (t == "Int32" || t == "Int") return StoredType::I32;
  if (t == "UInt32" || t == "UnsignedInt") return StoredType::U32;
  if (t == "Int64" || t == "Long" || t == "LongLong") return StoredType::I64;
  if (t == "UInt64" || t == "UnsignedLong" || t == "UnsignedLongLong") return StoredType::U64;
  if (t == "Float32" || t == "Float") return StoredType::F32;
  if (t == "Float64" || t == "Double") return StoredType::F64;
  return std::nullopt;
}

struct BinaryLayout {
  std::size_t headerSize = 4;  // UInt32 or UInt64
  bool bigEndian = false;
  bool compressed = false;
};

uint64_t readHeaderInt(ByteReader& r, const BinaryLayout& L, const std::string& file) {
  std::byte b[8]{};
  if (r.read(b, L.headerSize) != L.headerSize) {
    throwBadInput(file, "DataArray header", "a complete binary header", "the data ending in it");
  }
  if (L.bigEndian) swapToNative(b, 1, L.headerSize);
  if (L.headerSize == 4) {
    uint32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  uint64_t v;
  std::memcpy(&v, b, 8);
  return v;
}

// Header + data of one binary DataArray (inline base64, appended base64 or appended raw).
void decodeBinary(ByteReader& r, const BinaryLayout& L, VoxelWriter& w, uint64_t needBytes,
                  long double maxInputBytes, const std::string& file, Progress* progress) {
  if (!L.compressed) {
    const uint64_t n = readHeaderInt(r, L, file);
    if (n != needBytes) {
      throwBadInput(file, "DataArray size", std::to_string(needBytes) + " bytes (the extent)",
                    std::to_string(n) + " bytes");
    }
    pumpVoxels(r, w, needBytes, file, "DataArray data", progress);
    return;
  }
  const uint64_t blocks = readHeaderInt(r, L, file);
  const uint64_t blockSize = readHeaderInt(r, L, file);
  const uint64_t lastSize = readHeaderInt(r, L, file);
  if ((long double)blocks * L.headerSize > maxInputBytes || (blocks > 0 && blockSize == 0) ||
      lastSize > blockSize) {
    throwBadInput(file, "compression header", "consistent block counts and sizes",
                  std::to_string(blocks) + " blocks of " + std::to_string(blockSize) + " (last " +
                      std::to_string(lastSize) + ")");
  }
  const long double total =
      blocks == 0 ? 0.0L
                  : (long double)(blocks - 1) * blockSize + (lastSize == 0 ? blockSize : lastSize);
  if (total != (long double)needBytes) {
    throwBadInput(file, "compression header", std::to_string(needBytes) + " bytes (the extent)",
                  countText(total) + " bytes in its blocks");
  }
  std::vector<uint64_t> sizes(static_cast<std::size_t>(blocks));
  long double compressedTotal = 0;
  for (auto& s : sizes) {
    s = readHeaderInt(r, L, file);
    compressedTotal += (long double)s;
  }
  if (compressedTotal > maxInputBytes) {
    throwBadInput(file, "compression header",
                  "block sizes within the " + countText(maxInputBytes) + " bytes of the data",
                  countText(compressedTotal) + " bytes");
  }
  std::vector<std::byte> block;
  uint64_t left = needBytes;
  for (uint64_t b = 0; b < blocks && left > 0; ++b) {
    block.resize(std::size_t(sizes[b]));
    if (r.read(block.data(), block.size()) != block.size()) {
      throwBadInput(file, "compressed block " + std::to_string(b),
                    std::to_string(sizes[b]) + " bytes", "the data ending early");
    }
    const uint64_t raw = b + 1 == blocks && lastSize != 0 ? lastSize : blockSize;
    InflateReader z(block, file, "zlib block " + std::to_string(b));
    const uint64_t take = std::min(raw, left);
    pumpVoxels(z, w, take, file, "zlib block " + std::to_string(b));
    left -= take;
    if (progress) progress->update(r.consumed());
  }
}

}  // namespace

Volume readVti(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  const auto bytes = f->bytes();
  const std::string_view text = asText(bytes);
  const XmlDocument doc = parseXml(text, file);
  const XmlElement& root = *doc.root;
  if (root.name != "VTKFile")
    throwBadInput(file, "root element", "<VTKFile>", "<" + root.name + ">");
  const std::string* type = root.attribute("type");
  if (!type || *type != "ImageData") {
    throwBadInput(file, "VTKFile type", "ImageData", type ? quote(*type) : "none");
  }
  BinaryLayout L;
  if (const auto* bo = root.attribute("byte_order")) {
    if (*bo == "BigEndian") {
      L.bigEndian = true;
    } else if (*bo != "LittleEndian") {
      throwBadInput(file, "byte_order", "LittleEndian or BigEndian", quote(*bo));
    }
  }
  if (const auto* ht = root.attribute("header_type")) {
    if (*ht == "UInt64") {
      L.headerSize = 8;
    } else if (*ht != "UInt32") {
      throwBadInput(file, "header_type", "UInt32 or UInt64", quote(*ht));
    }
  }
  if (const auto* comp = root.attribute("compressor")) {
    if (*comp == "vtkZLibDataCompressor") {
      L.compressed = true;
    } else if (!comp->empty()) {
      throwBadInput(file, "compressor", "vtkZLibDataCompressor (or none)", quote(*comp));
    }
  }
  const XmlElement* image = root.child("ImageData");
  if (!image) throwBadInput(file, "ImageData", "an <ImageData> element", "none");
  const std::string* whole = image->attribute("WholeExtent");
  if (!whole) throwBadInput(file, "WholeExtent", "6 integers", "none");
  const auto ext = intsField(file, "WholeExtent", *whole, 6, 6);
  int64_t dims[3];
  for (int a = 0; a < 3; ++a) {
    if (ext[2 * a + 1] < ext[2 * a] || ext[2 * a + 1] - ext[2 * a] >= (int64_t(1) << 31)) {
      throwBadInput(file, "WholeExtent", "min <= max per axis (below 2^31 points)", *whole);
    }
    dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
  }
  std::array<double, 3> origin{0, 0, 0}, spacing{1, 1, 1};
  if (const auto* o = image->attribute("Origin")) {
    const auto v = doublesField(file, "Origin", *o, 3, 3);
    origin = {v[0], v[1], v[2]};
  }
  if (const auto* s = image->attribute("Spacing")) {
    const auto v = doublesField(file, "Spacing", *s, 3, 3);
    spacing = {v[0], v[1], v[2]};
  }
  Mat3 dir = kIdentity3;
  if (const auto* d = image->attribute("Direction")) {
    const auto v = doublesField(file, "Direction", *d, 9, 9);
    for (int i = 0; i < 9; ++i)
      dir[i] = v[i];
  }
  std::vector<const XmlElement*> pieces;
  for (const auto& c : image->children)
    if (c->name == "Piece") pieces.push_back(c.get());
  if (pieces.size() != 1) {
    throwBadInput(file, "Piece", "exactly one <Piece> (the whole extent)",
                  std::to_string(pieces.size()));
  }
  if (const auto* pe = pieces[0]->attribute("Extent")) {
    if (intsField(file, "Piece Extent", *pe, 6, 6) != ext) {
      throwBadInput(file, "Piece Extent", "the WholeExtent " + *whole, *pe);
    }
  }
  const XmlElement* pd = pieces[0]->child("PointData");
  if (!pd) throwBadInput(file, "PointData", "a <PointData> element", "none");
  const std::string* scalarsName = pd->attribute("Scalars");
  const XmlElement* array = nullptr;
  for (const auto& c : pd->children) {
    if (c->name != "DataArray") continue;
    const std::string* nm = c->attribute("Name");
    const std::string* nc = c->attribute("NumberOfComponents");
    const bool scalar = !nc || *nc == "1";
    if (scalarsName && nm && *nm == *scalarsName) {
      array = c.get();
      break;
    }
    if (!array && scalar) array = c.get();
  }
  if (!array) throwBadInput(file, "PointData", "a scalar <DataArray>", "none");
  if (const auto* nc = array->attribute("NumberOfComponents"); nc && *nc != "1") {
    throwBadInput(file, "NumberOfComponents", "1 (a scalar volume)", quote(*nc));
  }
  const std::string* typeName = array->attribute("type");
  const auto stored = typeName ? vtiType(*typeName) : std::nullopt;
  if (!stored)
    throwBadInput(file, "DataArray type", "Int8 ... Float64", typeName ? quote(*typeName) : "none");

  VolumeSpec spec;
  spec.geometry.dims = {dims[0], dims[1], dims[2]};
  spec.geometry.spacing = spacing;
  spec.geometry.spacingField = "Spacing";
  spec.geometry.direction = dir;
  // World position of the extent's first point: origin + direction * (extent min * spacing).
  for (int r = 0; r < 3; ++r) {
    spec.geometry.origin[r] = origin[r];
    for (int a = 0; a < 3; ++a)
      spec.geometry.origin[r] += dir[r * 3 + a] * double(ext[2 * a]) * spacing[a];
  }
  spec.stored = *stored;
  spec.endian = L.bigEndian ? Endian::Big : Endian::Little;
  spec.dimsField = "WholeExtent";
  checkDims(file, "WholeExtent", dims, 3);
  const uint64_t needBytes = uint64_t(dims[0] * dims[1] * dims[2]) * storedSize(*stored);
  const std::string format = array->attribute("format") ? *array->attribute("format") : "ascii";

  Progress progress = ctx.progress(f->size());
  if (format == "ascii") {
    spec.maxDecodedBytes = ((long double)array->text.size() / 2 + 1) * storedSize(*stored);
    spec.dataWhat = "ASCII data";
    VolumeBuilder b(spec, ctx);
    AsciiNumbers numbers(array->text, file, "DataArray ascii data");
    pumpAscii(numbers, b.writer(), uint64_t(dims[0] * dims[1] * dims[2]), file,
              "DataArray ascii data", &progress);
    return b.finish();
  }
  if (format == "binary") {
    Base64Reader r(array->text, file, "DataArray base64");
    const long double maxIn = (long double)array->text.size() * 3 / 4 + 3;
    spec.maxDecodedBytes = L.compressed ? maxIn * kMaxDeflateRatio : maxIn;
    spec.dataWhat = L.compressed ? "base64 zlib data" : "base64 data";
    VolumeBuilder b(spec, ctx);
    decodeBinary(r, L, b.writer(), needBytes, maxIn, file, &progress);
    return b.finish();
  }
  if (format != "appended") {
    throwBadInput(file, "DataArray format", "ascii, binary or appended", quote(format));
  }
  if (doc.appendedStart == std::string_view::npos) {
    throwBadInput(file, "AppendedData", "an <AppendedData> element", "none");
  }
  const std::string* offText = array->attribute("offset");
  const int64_t offset = offText ? intField(file, "DataArray offset", *offText) : 0;
  std::size_t start = doc.appendedStart;
  while (start < bytes.size() && std::isspace((unsigned char)text[start]))
    ++start;
  if (start >= bytes.size() || text[start] != '_') {
    throwBadInput(file, "AppendedData", "'_' before the appended data", "none");
  }
  ++start;
  if (offset < 0 || uint64_t(offset) > bytes.size() - start) {
    throwBadInput(
        file, "DataArray offset",
        "an offset within the " + std::to_string(bytes.size() - start) + " appended bytes",
        std::to_string(offset));
  }
  const std::size_t at = start + std::size_t(offset);
  const auto* appended = doc.root->child("AppendedData");
  const std::string encoding =
      appended && appended->attribute("encoding") ? *appended->attribute("encoding") : "raw";
  const auto tail = bytes.subspan(at);
  if (encoding == "base64") {
    const std::string_view t = asText(tail);
    const std::size_t end = t.find_first_of("_<");  // the next array or the closing tag
    Base64Reader r(t.substr(0, end), file, "AppendedData base64");
    const long double maxIn = (long double)std::min(t.size(), end) * 3 / 4 + 3;
    spec.maxDecodedBytes = L.compressed ? maxIn * kMaxDeflateRatio : maxIn;
    spec.dataWhat = "base64 data";
    VolumeBuilder b(spec, ctx);
    decodeBinary(r, L, b.writer(), needBytes, maxIn, file, &progress);
    return b.finish();
  }
  if (encoding != "raw")
    throwBadInput(file, "AppendedData encoding", "raw or base64", quote(encoding));
  spec.maxDecodedBytes =
      L.compressed ? (long double)tail.size() * kMaxDeflateRatio : (long double)tail.size();
  spec.dataWhat = "appended data";
  if (!L.compressed && tail.size() >= L.headerSize) {
    // Uncompressed appended raw: the voxels can be used in place.
    SpanReader hr(tail);
    const uint64_t n = readHeaderInt(hr, L, file);
    if (n >= needBytes && tail.size() - L.headerSize >= needBytes) {
      if (auto v = tryWrapMapped(spec, f, at + L.headerSize, ctx)) return std::move(*v);
    }
  }
  VolumeBuilder b(spec, ctx);
  SpanReader r(tail);
  decodeBinary(r, L, b.writer(), needBytes, (long double)tail.size(), file, &progress);
  return b.finish();
}

}  // namespace volcast::io
