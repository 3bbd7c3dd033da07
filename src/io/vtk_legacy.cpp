// VTK legacy files, DATASET STRUCTURED_POINTS: ASCII or BINARY (always big-endian), the first
// POINT_DATA SCALARS array; other attributes (VECTORS, FIELD, CELL_DATA, ...) are skipped.
#include <optional>
#include <string>
#include <vector>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "model/enum_names.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

std::optional<StoredType> vtkType(std::string_view t) {
  constexpr EnumName<StoredType> kTypes[] = {
      {StoredType::U8, "unsigned_char"},  {StoredType::I8, "char"},
      {StoredType::I8, "signed_char"},    {StoredType::U16, "unsigned_short"},
      {StoredType::I16, "short"},         {StoredType::U32, "unsigned_int"},
      {StoredType::I32, "int"},           {StoredType::U64, "unsigned_long"},
      {StoredType::U64, "vtktypeuint64"}, {StoredType::I64, "long"},
      {StoredType::I64, "vtktypeint64"},  {StoredType::I64, "vtkidtype"},
      {StoredType::F32, "float"},         {StoredType::F64, "double"}};
  return valueNamed(kTypes, toLower(t));
}

// Walks the file: text lines, and binary or ASCII blocks to skip or read.
class Cursor {
 public:
  Cursor(std::span<const std::byte> b, std::string file) : bytes_(b), file_(std::move(file)) {}

  // The next non-blank text line; false at the end of the file.
  bool line(std::string_view& out) {
    while (pos_ < bytes_.size()) {
      const std::size_t start = pos_;
      while (pos_ < bytes_.size() && bytes_[pos_] != std::byte{'\n'})
        ++pos_;
      out = std::string_view(reinterpret_cast<const char*>(bytes_.data()) + start, pos_ - start);
      if (pos_ < bytes_.size()) ++pos_;
      if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
      if (!trim(out).empty()) return true;
    }
    return false;
  }
  // The next line, blank or not; false at the end of the file.
  bool rawLine(std::string_view& out) {
    if (pos_ >= bytes_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && bytes_[pos_] != std::byte{'\n'})
      ++pos_;
    out = std::string_view(reinterpret_cast<const char*>(bytes_.data()) + start, pos_ - start);
    if (pos_ < bytes_.size()) ++pos_;
    return true;
  }
  // Peeks the next non-blank line without consuming it.
  bool peek(std::string_view& out) {
    const std::size_t save = pos_;
    const bool ok = line(out);
    pos_ = save;
    return ok;
  }
  void skipBinary(long double bytes, const std::string& field) {
    if ((long double)(bytes_.size() - pos_) < bytes) {
      throwBadInput(file_, field, countText(bytes) + " bytes",
                    std::to_string(bytes_.size() - pos_) + " (the file ends early)");
    }
    pos_ += std::size_t(bytes);
  }
  void skipAscii(uint64_t values, const std::string& field) {
    AsciiNumbers n(rest(), file_, field);
    double v;
    for (uint64_t i = 0; i < values; ++i) {
      if (!n.next(v)) {
        throwBadInput(file_, field, std::to_string(values) + " values",
                      std::to_string(i) + " (the file ends early)");
      }
    }
    pos_ += n.consumed();
  }
  std::string_view rest() const {
    return {reinterpret_cast<const char*>(bytes_.data()) + pos_, bytes_.size() - pos_};
  }
  std::size_t pos() const noexcept { return pos_; }

 private:
  std::span<const std::byte> bytes_;
  std::string file_;
  std::size_t pos_ = 0;
};

}  // namespace

Volume readVtkLegacy(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  Cursor c(f->bytes(), file);
  std::string_view l;
  if (!c.line(l) || !startsWith(l, "# vtk DataFile")) {
    throwBadInput(file, "magic", "'# vtk DataFile Version x.x'", quote(l));
  }
  if (!c.line(l)) throwBadInput(file, "title", "a title line", "the end of the file");
  if (!c.line(l)) throwBadInput(file, "format", "ASCII or BINARY", "the end of the file");
  const std::string fmt = toLower(trim(l));
  if (fmt != "ascii" && fmt != "binary") throwBadInput(file, "format", "ASCII or BINARY", quote(l));
  const bool binary = fmt == "binary";

  std::optional<std::array<int64_t, 3>> dims;
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  bool sawDataset = false, pointSection = false;
  uint64_t points = 0, cells = 0;
  auto skipValues = [&](uint64_t values, std::size_t size, const std::string& field) {
    if (binary) {
      c.skipBinary((long double)values * size, field);
    } else {
      c.skipAscii(values, field);
    }
  };
  while (c.line(l)) {
    const auto w = splitWords(l);
    const std::string key = toLower(w[0]);
    if (key == "dataset") {
      if (w.size() < 2 || toLower(w[1]) != "structured_points") {
        throwBadInput(file, "DATASET", "STRUCTURED_POINTS (image data)",
                      quote(w.size() > 1 ? w[1] : ""));
      }
      sawDataset = true;
    } else if (key == "dimensions") {
      const auto d = intsField(file, "DIMENSIONS", l.substr(w[0].size()), 3, 3);
      checkDims(file, "DIMENSIONS", d.data(), 3);
      dims = std::array<int64_t, 3>{d[0], d[1], d[2]};
    } else if (key == "spacing" || key == "aspect_ratio") {
      const auto s = doublesField(file, "SPACING", l.substr(w[0].size()), 3, 3);
      spacing = {s[0], s[1], s[2]};
    } else if (key == "origin") {
      const auto o = doublesField(file, "ORIGIN", l.substr(w[0].size()), 3, 3);
      origin = {o[0], o[1], o[2]};
    } else if (key == "point_data" || key == "cell_data") {
      if (w.size() < 2) throwBadInput(file, std::string(w[0]), "a count", quote(l));
      const int64_t n = intField(file, std::string(w[0]), w[1]);
      if (n < 0) throwBadInput(file, std::string(w[0]), "a count >= 0", quote(l));
      pointSection = key == "point_data";
      (pointSection ? points : cells) = uint64_t(n);
    } else if (key == "scalars" || key == "vectors" || key == "normals" || key == "tensors" ||
               key == "texture_coordinates" || key == "color_scalars" || key == "lookup_table" ||
               key == "field") {
      const uint64_t n = pointSection ? points : cells;
      if (key == "scalars") {
        if (w.size() < 3)
          throwBadInput(file, "SCALARS", "'SCALARS name type [components]'", quote(l));
        const auto type = vtkType(w[2]);
        if (!type) throwBadInput(file, "SCALARS type", "a VTK scalar type", quote(w[2]));
        int64_t comps = w.size() > 3 ? intField(file, "SCALARS components", w[3]) : 1;
        if (comps < 1 || comps > 4) throwBadInput(file, "SCALARS components", "1 to 4", quote(l));
        std::string_view next;
        if (c.peek(next) && toLower(splitWords(next)[0]) == "lookup_table") c.line(next);
        if (pointSection && comps == 1) {
          if (!sawDataset) throwBadInput(file, "DATASET", "STRUCTURED_POINTS", "no DATASET line");
          if (!dims) throwBadInput(file, "DIMENSIONS", "a DIMENSIONS line", "none");
          const uint64_t expect = uint64_t((*dims)[0] * (*dims)[1] * (*dims)[2]);
          if (points != expect) {
            throwBadInput(file, "POINT_DATA", std::to_string(expect) + " (the DIMENSIONS product)",
                          std::to_string(points));
          }
          VolumeSpec spec;
          spec.geometry.dims = {(*dims)[0], (*dims)[1], (*dims)[2]};
          spec.geometry.spacing = spacing;
          spec.geometry.spacingField = "SPACING";
          spec.geometry.origin = origin;
          spec.stored = *type;
          spec.endian = Endian::Big;
          spec.dimsField = "DIMENSIONS";
          const long double have = (long double)(f->size() - c.pos());
          const std::size_t vs = storedSize(*type);
          spec.maxDecodedBytes = binary ? have : (have / 2 + 1) * vs;
          spec.dataWhat = binary ? "binary data" : "ASCII data";
          if (binary && have < (long double)expect * vs) {
            throwBadInput(file, "SCALARS data",
                          std::to_string(expect * vs) + " bytes (" + std::to_string(expect) + " " +
                              std::string(storedName(*type)) + " values)",
                          countText(have) + " bytes (truncated or a header lying about size)");
          }
          if (binary) {
            if (auto v = tryWrapMapped(spec, f, c.pos(), ctx)) return std::move(*v);
          }
          VolumeBuilder b(spec, ctx);
          Progress progress = ctx.progress(f->size());
          if (binary) {
            SpanReader r(f->bytes().subspan(c.pos()));
            pumpVoxels(r, b.writer(), b.storedBytes(), file, "SCALARS data", &progress);
          } else {
            AsciiNumbers numbers(c.rest(), file, "SCALARS data");
            pumpAscii(numbers, b.writer(), expect, file, "SCALARS data", &progress);
          }
          return b.finish();
        }
        if (pointSection && comps > 1) {
          throwBadInput(file, "SCALARS components", "1 (a scalar volume)", std::to_string(comps));
        }
        skipValues(n * uint64_t(comps), storedSize(*type), "SCALARS");
      } else if (key == "lookup_table") {
        if (w.size() < 3) throwBadInput(file, "LOOKUP_TABLE", "'LOOKUP_TABLE name size'", quote(l));
        const int64_t size = intField(file, "LOOKUP_TABLE size", w[2]);
        if (size < 0) throwBadInput(file, "LOOKUP_TABLE size", "a count >= 0", quote(l));
        skipValues(uint64_t(size) * 4, binary ? 1 : 4, "LOOKUP_TABLE");
      } else if (key == "color_scalars") {
        if (w.size() < 3) throwBadInput(file, "COLOR_SCALARS", "'COLOR_SCALARS name n'", quote(l));
        const int64_t k = intField(file, "COLOR_SCALARS", w[2]);
        if (k < 1 || k > 4) throwBadInput(file, "COLOR_SCALARS", "1 to 4 values", quote(l));
        skipValues(n * uint64_t(k), 1, "COLOR_SCALARS");
      } else if (key == "field") {
        if (w.size() < 3) throwBadInput(file, "FIELD", "'FIELD name arrays'", quote(l));
        const int64_t arrays = intField(file, "FIELD arrays", w[2]);
        if (arrays < 0 || arrays > 10000)
          throwBadInput(file, "FIELD arrays", "0 to 10000", quote(l));
        for (int64_t a = 0; a < arrays; ++a) {
          std::string_view al;
          if (!c.line(al)) throwBadInput(file, "FIELD", "an array line", "the end of the file");
          const auto aw = splitWords(al);
          if (aw.size() < 4)
            throwBadInput(file, "FIELD array", "'name components tuples type'", quote(al));
          const int64_t comps = intField(file, "FIELD components", aw[1]);
          const int64_t tuples = intField(file, "FIELD tuples", aw[2]);
          const auto type = vtkType(aw[3]);
          if (comps < 0 || tuples < 0 || !type) {
            throwBadInput(file, "FIELD array", "'name components tuples type'", quote(al));
          }
          skipValues(uint64_t(comps) * uint64_t(tuples), storedSize(*type), "FIELD data");
        }
      } else {
        const auto type = vtkType(w.size() > 2 ? w[2] : (w.size() > 3 ? w[3] : ""));
        int64_t k = key == "tensors" ? 9 : 3;
        std::optional<StoredType> t = type;
        if (key == "texture_coordinates") {
          if (w.size() < 4) throwBadInput(file, "TEXTURE_COORDINATES", "'name dim type'", quote(l));
          k = intField(file, "TEXTURE_COORDINATES dim", w[2]);
          t = vtkType(w[3]);
          if (k < 1 || k > 3) throwBadInput(file, "TEXTURE_COORDINATES dim", "1 to 3", quote(l));
        }
        if (!t) throwBadInput(file, std::string(w[0]), "'NAME name type'", quote(l));
        skipValues(n * uint64_t(k), storedSize(*t), std::string(w[0]));
      }
    } else if (key == "metadata") {
      // VTK 9 metadata (INFORMATION blocks) ends at a blank line.
      std::string_view ml;
      while (c.rawLine(ml) && !trim(ml).empty()) {
      }
    } else {
      throwBadInput(file, "keyword", "a STRUCTURED_POINTS keyword", quote(l));
    }
  }
  throwBadInput(file, "SCALARS", "a POINT_DATA SCALARS array", "none");
}

}  // namespace volcast::io
