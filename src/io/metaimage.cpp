// MetaImage (ITK/VTK): .mhd with a detached data file (or a LIST / pattern of slice files) and
// .mha with the data after the header; raw or zlib-compressed. CompressedDataSize is not trusted
// (frogtissue.mhd states fewer bytes than its stream has): streams are inflated to their end.
#include <cctype>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <map>
#include <string_view>
#include <vector>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/time_steps.h"
#include "io/volume_builder.h"
#include "volcast/error.h"
#include "volcast/name_pattern.h"

namespace volcast::io {

namespace {

std::optional<StoredType> metaType(std::string_view t) {
  const std::string s = toLower(trim(t));
  if (s == "met_char") return StoredType::I8;
  if (s == "met_uchar") return StoredType::U8;
  if (s == "met_short") return StoredType::I16;
  if (s == "met_ushort") return StoredType::U16;
  if (s == "met_int" || s == "met_long") return StoredType::I32;
  if (s == "met_uint" || s == "met_ulong") return StoredType::U32;
  if (s == "met_long_long") return StoredType::I64;
  if (s == "met_ulong_long") return StoredType::U64;
  if (s == "met_float") return StoredType::F32;
  if (s == "met_double") return StoredType::F64;
  return std::nullopt;
}

bool metaBool(const std::string& file, const std::string& key, std::string_view v) {
  const std::string s = toLower(trim(v));
  if (s == "true" || s == "1" || s == "yes") return true;
  if (s == "false" || s == "0" || s == "no") return false;
  throwBadInput(file, key, "True or False", quote(v));
}

struct MetaHeader {
  std::map<std::string, std::string> fields;  // lower-case keys
  std::string dataFile;
  std::vector<std::string> listFiles;
  std::size_t dataOffset = 0;  // .mha: first byte after the ElementDataFile line
};

// A field by its lower-case key; null when the header has none.
const std::string* fieldOf(const MetaHeader& h, const char* key) {
  const auto it = h.fields.find(key);
  return it == h.fields.end() ? nullptr : &it->second;
}

MetaHeader parseMetaHeader(std::string_view text, const std::string& file) {
  MetaHeader h;
  LineReader lines(text);
  std::string_view line;
  bool list = false;
  while (lines.next(line)) {
    if (list) {
      const auto t = trim(line);
      if (!t.empty()) h.listFiles.emplace_back(t);
      continue;
    }
    if (trim(line).empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      throwBadInput(file, "header line", "'Key = Value'", quote(line));
    }
    const std::string key = toLower(trim(line.substr(0, eq)));
    const std::string value(trim(line.substr(eq + 1)));
    if (key.empty()) throwBadInput(file, "header line", "'Key = Value'", quote(line));
    h.fields[key] = value;
    if (key == "elementdatafile") {  // always the last field; data may follow directly
      h.dataFile = value;
      h.dataOffset = lines.offset();
      const auto words = splitWords(value);
      if (!words.empty() && toLower(words[0]) == "list") {
        list = true;
        continue;
      }
      break;
    }
    if (h.fields.size() > 200) throwBadInput(file, "header", "at most 200 fields", "more");
  }
  if (h.dataFile.empty()) {
    throwBadInput(file, "ElementDataFile", "a data file name or LOCAL (the last field)", "none");
  }
  return h;
}

std::string formatPattern(const std::string& file, const std::string& pattern, int64_t n) {
  char buf[4096];
  // Only one integer conversion is allowed in the pattern (checked by the caller).
  const int len = std::snprintf(buf, sizeof buf, pattern.c_str(), (int)n);
  if (len < 0 || len >= int(sizeof buf)) {
    throwBadInput(file, "ElementDataFile", "a usable file name pattern", quote(pattern));
  }
  return buf;
}

// %d or %i, flags and width (digits, '-') at most 3 characters.
bool sliceNumber(std::string_view conversion) {
  if (conversion.size() > 4) return false;
  const char letter = conversion.back();
  conversion.remove_suffix(1);
  return (letter == 'd' || letter == 'i') &&
         conversion.find_first_not_of("0123456789-") == std::string_view::npos;
}

// What a header says: one step's geometry and type, the steps (NDims = 4), and where the data
// is (no file opened yet).
struct MetaLayout {
  VolumeSpec spec;
  int64_t steps = 1;
  bool binary = true, compressed = false;
  int64_t headerSize = 0;
  bool local = false;                  // the data follows the header (.mha)
  std::vector<std::string> dataNames;  // else: the data files, as named
  std::string dimText, typeText;       // for messages
};

std::vector<std::string> dataFileNames(const MetaHeader& h, const std::string& file) {
  std::vector<std::string> names;
  const auto words = splitWords(h.dataFile);
  if (!words.empty() && toLower(words[0]) == "list") {
    names = h.listFiles;
  } else if (words.size() >= 3 && h.dataFile.find('%') != std::string::npos) {
    const std::string pattern(words[0]);
    if (!formatsOneValue(pattern, sliceNumber)) {
      throwBadInput(file, "ElementDataFile", "a pattern with one %d", quote(pattern));
    }
    const int64_t lo = intField(file, "ElementDataFile min", words[1]);
    const int64_t hi = intField(file, "ElementDataFile max", words[2]);
    const int64_t step = words.size() > 3 ? intField(file, "ElementDataFile step", words[3]) : 1;
    if (step <= 0 || hi < lo || (hi - lo) / step > 1000000) {
      throwBadInput(file, "ElementDataFile", "min max step naming 1 to 10^6 files",
                    quote(h.dataFile));
    }
    for (int64_t n = lo; n <= hi; n += step)
      names.push_back(formatPattern(file, pattern, n));
  } else {
    names.push_back(h.dataFile);
  }
  if (names.empty()) throwBadInput(file, "ElementDataFile", "file names", "an empty LIST");
  return names;
}

MetaLayout layoutOf(const MetaHeader& h, const std::string& file) {
  MetaLayout out;
  const auto get = [&](const char* key) { return fieldOf(h, key); };
  // The first of a field's names that the header has.
  const auto getAny = [&](std::initializer_list<const char*> keys) -> const std::string* {
    for (const char* key : keys) {
      if (const auto* value = get(key)) return value;
    }
    return nullptr;
  };
  if (const auto* ot = get("objecttype"); ot && toLower(*ot) != "image") {
    throwBadInput(file, "ObjectType", "Image", quote(*ot));
  }
  const auto* ndimsText = get("ndims");
  if (!ndimsText) throwBadInput(file, "NDims", "a field", "none");
  const int64_t ndims = intField(file, "NDims", *ndimsText);
  if (ndims < 1 || ndims > 4) throwBadInput(file, "NDims", "1 to 4", *ndimsText);
  const auto* dimText = get("dimsize");
  if (!dimText) throwBadInput(file, "DimSize", "a field", "none");
  out.dimText = *dimText;
  const auto dims = intsField(file, "DimSize", *dimText, std::size_t(ndims), 0);
  checkDims(file, "DimSize", dims.data(), int(dims.size()));
  if (ndims == 4) out.steps = dims[3];  // time, the slowest axis
  const auto* typeText = get("elementtype");
  if (!typeText) throwBadInput(file, "ElementType", "a field", "none");
  out.typeText = *typeText;
  const auto type = metaType(*typeText);
  if (!type)
    throwBadInput(file, "ElementType", "MET_UCHAR, MET_SHORT, MET_FLOAT, ...", quote(*typeText));
  if (const auto* ch = get("elementnumberofchannels")) {
    if (intField(file, "ElementNumberOfChannels", *ch) != 1) {
      throwBadInput(file, "ElementNumberOfChannels", "1 (a scalar volume)", *ch);
    }
  }
  const std::size_t nd3 = std::size_t(std::min<int64_t>(ndims, 3));
  VolumeSpec& spec = out.spec;
  spec.stored = *type;
  spec.dimsField = "DimSize";
  FileGeometry& g = spec.geometry;
  int64_t d3[3] = {1, 1, 1};
  for (std::size_t i = 0; i < nd3; ++i)
    d3[i] = dims[i];
  g.dims = {d3[0], d3[1], d3[2]};
  g.spacingField = "ElementSpacing";
  // Spacing and origin: the first three of NDims numbers.
  const auto axes = [&](const std::string* text, const char* field, auto& axis) {
    if (!text) return;
    const auto v = doublesField(file, field, *text, std::size_t(ndims), 0);
    for (std::size_t i = 0; i < nd3; ++i)
      axis[i] = v[i];
  };
  axes(getAny({"elementspacing", "elementsize"}), "ElementSpacing", g.spacing);
  axes(getAny({"offset", "origin", "position"}), "Offset", g.origin);
  if (const auto* tm = getAny({"transformmatrix", "rotation", "orientation"})) {
    const auto m = doublesField(file, "TransformMatrix", *tm, std::size_t(ndims * ndims), 0);
    // ITK writes each index axis's direction as a consecutive group (column by column).
    for (std::size_t a = 0; a < nd3; ++a)
      for (std::size_t r = 0; r < nd3; ++r)
        g.direction[r * 3 + a] = m[a * std::size_t(ndims) + r];
  }
  bool msb = false;
  if (const auto* b = get("binarydatabyteordermsb"))
    msb = metaBool(file, "BinaryDataByteOrderMSB", *b);
  if (const auto* b = get("elementbyteordermsb")) msb = metaBool(file, "ElementByteOrderMSB", *b);
  spec.endian = msb ? Endian::Big : Endian::Little;
  if (const auto* c = get("compresseddata")) out.compressed = metaBool(file, "CompressedData", *c);
  if (const auto* b = get("binarydata")) out.binary = metaBool(file, "BinaryData", *b);
  if (const auto* hs = get("headersize")) {
    out.headerSize = intField(file, "HeaderSize", *hs);
    if (out.headerSize < -1) throwBadInput(file, "HeaderSize", "-1 or a count >= 0", *hs);
  }
  out.local = toLower(h.dataFile) == "local";
  if (!out.local) out.dataNames = dataFileNames(h, file);
  return out;
}

}  // namespace

Volume readMetaImage(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const auto bytes = f->bytes();
  // The text header is short; never scan a whole binary .mha for lines.
  const MetaHeader h = parseMetaHeader(asText(bytes), ctx.path);
  const MetaLayout layout = layoutOf(h, ctx.path);
  if (layout.steps != 1) {
    // From a file, loadVolume reads one step (time_steps.h); memory input stays 3-D.
    throwBadInput(ctx.path, "DimSize", "a 3D volume (4-D files are read a step at a time)",
                  layout.dimText);
  }
  VolumeSpec spec = layout.spec;
  const FileGeometry& g = spec.geometry;
  const std::string* dimText = &layout.dimText;
  const std::string* typeText = &layout.typeText;
  const bool compressed = layout.compressed, binary = layout.binary;
  const int64_t headerSize = layout.headerSize;

  // The data: LOCAL (after the header), one file, a LIST, or a printf pattern of slice files.
  struct Part {
    std::shared_ptr<MappedFile> file;
    std::size_t offset;
    std::string name;
  };
  std::vector<Part> parts;
  if (layout.local) {
    parts.push_back({f, h.dataOffset, ctx.path});
  } else {
    for (const auto& n : layout.dataNames) {
      const auto df = ctx.openDetached(n, "ElementDataFile");
      parts.push_back({df, 0, df->name()});
    }
  }
  const uint64_t count = uint64_t(g.dims.count());
  if (count % parts.size() != 0) {
    throwBadInput(ctx.path, "ElementDataFile",
                  "a number of files dividing the " + std::to_string(count) + " voxels",
                  std::to_string(parts.size()));
  }
  const std::size_t vs = storedSize(spec.stored);
  const uint64_t partBytes = count / parts.size() * vs;
  long double available = 0;
  for (auto& p : parts) {
    const std::size_t size = p.file->size();
    if (headerSize == -1 && !compressed) {
      if (size < partBytes) {
        throwBadInput(p.name, "data", std::to_string(partBytes) + " bytes of voxels",
                      std::to_string(size) + " bytes");
      }
      p.offset = size - partBytes;
    } else {
      p.offset += std::size_t(std::max<int64_t>(headerSize, 0));
    }
    const uint64_t have = p.offset <= size ? size - p.offset : 0;
    if (binary && !compressed && have < partBytes) {
      throwBadInput(p.name, "data",
                    std::to_string(partBytes) + " bytes of voxels (DimSize " + *dimText + ", " +
                        *typeText + ")",
                    std::to_string(have) + " bytes (truncated or a header lying about size)");
    }
    available += (long double)have;
  }
  spec.maxDecodedBytes = !binary      ? (available / 2 + 1) * vs
                         : compressed ? available * kMaxDeflateRatio
                                      : available;
  spec.dataWhat = !binary ? "ASCII data" : compressed ? "zlib data" : "raw data";
  if (parts.size() == 1 && binary && !compressed) {
    if (auto v = tryWrapMapped(spec, parts[0].file, parts[0].offset, ctx)) return std::move(*v);
  }
  if (compressed) {
    if (const auto* cs = fieldOf(h, "compresseddatasize")) {
      const auto stated = parseInt(*cs);
      const std::size_t actual =
          parts[0].file->size() - std::min(parts[0].file->size(), parts[0].offset);
      if (parts.size() == 1 && stated && uint64_t(*stated) != actual) {
        ctx.note("CompressedDataSize = " + *cs + " but the stream has " + std::to_string(actual) +
                 " bytes; decompressing the whole stream (the size field is not trusted)");
      }
    }
  }
  VolumeBuilder b(spec, ctx);
  Progress progress = ctx.progress(filesSize(parts));
  uint64_t base = 0;
  for (const auto& p : parts) {
    const auto data = p.file->bytes().subspan(std::min(p.offset, p.file->size()));
    if (!binary) {
      AsciiNumbers numbers({reinterpret_cast<const char*>(data.data()), data.size()}, p.name,
                           "ASCII data");
      pumpAscii(numbers, b.writer(), partBytes / vs, p.name, "ASCII data", &progress);
    } else if (compressed) {
      InflateReader r(data, p.name, "zlib data");
      pumpVoxels(r, b.writer(), partBytes, p.name, "zlib data", &progress, base);
    } else {
      SpanReader r(data);
      pumpVoxels(r, b.writer(), partBytes, p.name, "data", &progress, base);
    }
    base += p.file->size();
  }
  return b.finish();
}

std::optional<TimeStepLayout> probeMetaImageSteps(std::span<const std::byte> header,
                                                  uint64_t fileSize, const LoadContext& ctx) {
  const auto parsed = parseHeaderPrefix(header, fileSize, ctx.path, parseMetaHeader);
  if (!parsed) return std::nullopt;
  const MetaHeader& h = *parsed;
  const MetaLayout layout = layoutOf(h, ctx.path);
  if (layout.steps <= 1) return std::nullopt;
  if (!layout.binary) {
    throwBadInput(ctx.path, "BinaryData", "True in a 4-D image (read a step at a time)", "False");
  }
  TimeStepLayout t;
  t.format = "metaimage";
  t.steps = layout.steps;
  t.spec = layout.spec;
  t.deflated = layout.compressed;
  if (layout.local) {
    t.parts.push_back({ctx.path, h.dataOffset});
  } else {
    for (const auto& n : layout.dataNames)
      t.parts.push_back({ctx.resolve(n, "ElementDataFile"), 0});
  }
  for (auto& part : t.parts) {
    if (layout.headerSize == -1 && !layout.compressed) {  // the data ends the file
      const uint64_t size = inputFileSize(part.path, "ElementDataFile");
      part.offset = size - std::min(size, t.partBytes());
    } else {
      part.offset += uint64_t(std::max<int64_t>(layout.headerSize, 0));
    }
  }
  checkTimeStepLayout(t, ctx.path);
  return t;
}

}  // namespace volcast::io
