// NRRD (teem): attached .nrrd and detached .nhdr headers, single or multi-file data (format
// pattern or LIST), raw / gzip / ascii / hex encodings, endianness, spacings or oblique space
// directions with a space origin.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "io/nrrd_header.h"
#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/time_steps.h"
#include "io/volume_builder.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

std::optional<StoredType> nrrdType(std::string_view t) {
  const std::string s = toLower(trim(t));
  if (s == "signed char" || s == "int8" || s == "int8_t") return StoredType::I8;
  if (s == "uchar" || s == "unsigned char" || s == "uint8" || s == "uint8_t") return StoredType::U8;
  if (s == "short" || s == "short int" || s == "signed short" || s == "signed short int" ||
      s == "int16" || s == "int16_t")
    return StoredType::I16;
  if (s == "ushort" || s == "unsigned short" || s == "unsigned short int" || s == "uint16" ||
      s == "uint16_t")
    return StoredType::U16;
  if (s == "int" || s == "signed int" || s == "int32" || s == "int32_t") return StoredType::I32;
  if (s == "uint" || s == "unsigned int" || s == "uint32" || s == "uint32_t")
    return StoredType::U32;
  if (s == "longlong" || s == "long long" || s == "long long int" || s == "signed long long" ||
      s == "signed long long int" || s == "int64" || s == "int64_t")
    return StoredType::I64;
  if (s == "ulonglong" || s == "unsigned long long" || s == "unsigned long long int" ||
      s == "uint64" || s == "uint64_t")
    return StoredType::U64;
  if (s == "float") return StoredType::F32;
  if (s == "double") return StoredType::F64;
  return std::nullopt;
}

// "(a,b,c) none (d,e,f)" -> vectors (nullopt for none).
std::vector<std::optional<std::vector<double>>> parseVectors(const std::string& file,
                                                             const std::string& field,
                                                             std::string_view v) {
  std::vector<std::optional<std::vector<double>>> out;
  std::size_t i = 0;
  while (i < v.size()) {
    while (i < v.size() && (v[i] == ' ' || v[i] == '\t'))
      ++i;
    if (i >= v.size()) break;
    if (v[i] == '(') {
      const std::size_t close = v.find(')', i);
      if (close == std::string_view::npos)
        throwBadInput(file, field, "'(x,y,z)' vectors", quote(v));
      std::vector<double> comps;
      std::string_view inner = v.substr(i + 1, close - i - 1);
      std::size_t s = 0;
      while (s <= inner.size()) {
        std::size_t c = inner.find(',', s);
        if (c == std::string_view::npos) c = inner.size();
        const auto d = parseDouble(inner.substr(s, c - s));
        if (!d) throwBadInput(file, field, "'(x,y,z)' vectors of numbers", quote(v));
        comps.push_back(*d);
        s = c + 1;
      }
      out.emplace_back(std::move(comps));
      i = close + 1;
    } else {
      std::size_t j = i;
      while (j < v.size() && v[j] != ' ' && v[j] != '\t')
        ++j;
      if (toLower(v.substr(i, j - i)) != "none") {
        throwBadInput(file, field, "'(x,y,z)' vectors or none", quote(v));
      }
      out.emplace_back(std::nullopt);
      i = j;
    }
  }
  return out;
}

std::string formatDataFile(const std::string& file, const std::string& pattern, int64_t n) {
  // Only %d with optional flags/width (teem's usage); anything else is refused.
  std::string out;
  bool used = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    bool zero = false;
    if (j < pattern.size() && pattern[j] == '0') zero = true, ++j;
    int width = 0;
    while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9' && width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || used || width >= 100) {
      throwBadInput(file, "data file", "a name pattern with one %d", quote(pattern));
    }
    std::string num = std::to_string(n);
    while (int(num.size()) < width)
      num.insert(num.begin(), zero ? '0' : ' ');
    out += num;
    used = true;
    i = j;
  }
  if (!used) throwBadInput(file, "data file", "a name pattern with one %d", quote(pattern));
  return out;
}

// Offset just past `lines` newline-terminated lines from `at`.
std::size_t skipLines(const std::string& file, std::span<const std::byte> data, std::size_t at,
                      int64_t lines) {
  for (int64_t l = 0; l < lines; ++l) {
    while (at < data.size() && data[at] != std::byte{'\n'})
      ++at;
    if (at >= data.size()) {
      throwBadInput(file, "line skip", std::to_string(lines) + " lines before the data",
                    "the file ending after " + std::to_string(l));
    }
    ++at;
  }
  return at;
}

}  // namespace

NrrdHeader parseNrrdHeader(std::string_view text, const std::string& file) {
  NrrdHeader h;
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line) || !startsWith(line, "NRRD") || line.size() < 8 ||
      !parseInt(line.substr(4))) {
    throwBadInput(file, "magic", "'NRRD000N' on the first line", quote(line));
  }
  bool haveDims = false, inList = false;
  while (lines.next(line)) {
    if (line.empty()) {  // the blank line that ends an attached header
      h.headerEnd = lines.offset();
      h.blankLineFound = true;
      break;
    }
    if (inList) {
      h.dataFiles.emplace_back(trim(line));
      continue;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string_view::npos &&
        line.find(":=") < line.find(": ")) {  // key/value pairs carry no geometry
      continue;
    }
    const std::size_t colon = line.find(": ");
    if (colon == std::string_view::npos) {
      throwBadInput(file, "header line", "'field: value'", quote(line));
    }
    const std::string key = toLower(trim(line.substr(0, colon)));
    const std::string_view value = trim(line.substr(colon + 2));
    if (key == "dimension") {
      h.dimension = int(intField(file, key, value));
      if (h.dimension < 1 || h.dimension > 16) {
        throwBadInput(file, key, "1 to 16", std::to_string(h.dimension));
      }
      haveDims = true;
    } else if (key == "sizes") {
      h.sizes = intsField(file, key, value, 1, 16);
    } else if (key == "type") {
      h.type = nrrdType(value);
      if (!h.type) {
        throwBadInput(file, "type", "a scalar NRRD type (uchar, short, float, ...)", quote(value));
      }
    } else if (key == "encoding") {
      const std::string e = toLower(value);
      if (e == "raw") {
        h.encoding = NrrdHeader::Encoding::Raw;
      } else if (e == "gzip" || e == "gz") {
        h.encoding = NrrdHeader::Encoding::Gzip;
      } else if (e == "ascii" || e == "text" || e == "txt") {
        h.encoding = NrrdHeader::Encoding::Ascii;
      } else if (e == "hex") {
        h.encoding = NrrdHeader::Encoding::Hex;
      } else {
        throwBadInput(file, "encoding", "raw, gzip, ascii or hex", quote(value));
      }
    } else if (key == "endian") {
      const std::string e = toLower(value);
      if (e == "little") {
        h.endian = Endian::Little;
      } else if (e == "big") {
        h.endian = Endian::Big;
      } else {
        throwBadInput(file, "endian", "little or big", quote(value));
      }
    } else if (key == "spacings") {
      h.spacings = doublesField(file, key, value, 1, 16);
    } else if (key == "space directions") {
      h.spaceDirections = parseVectors(file, key, value);
    } else if (key == "space origin") {
      const auto v = parseVectors(file, key, value);
      if (v.size() != 1 || !v[0]) throwBadInput(file, key, "one '(x,y,z)' vector", quote(value));
      h.spaceOrigin = *v[0];
    } else if (key == "space") {
      h.space = toLower(value);
    } else if (key == "space dimension") {
      h.spaceDimension = int(intField(file, key, value));
    } else if (key == "kinds") {
      for (auto w : splitWords(value))
        h.kinds.push_back(toLower(w));
    } else if (key == "line skip" || key == "lineskip") {
      h.lineSkip = intField(file, key, value);
      if (h.lineSkip < 0) throwBadInput(file, key, "a count >= 0", quote(value));
    } else if (key == "byte skip" || key == "byteskip") {
      h.byteSkip = intField(file, key, value);
      if (h.byteSkip < -1) throwBadInput(file, key, "-1 or a count >= 0", quote(value));
    } else if (key == "data file" || key == "datafile") {
      const auto words = splitWords(value);
      if (words.empty()) throwBadInput(file, key, "a file name", "nothing");
      if (words[0] == "LIST") {
        inList = true;
      } else if (words.size() >= 3 && value.find('%') != std::string_view::npos) {
        const int64_t lo = intField(file, key + " min", words[1]);
        const int64_t hi = intField(file, key + " max", words[2]);
        const int64_t step = words.size() > 3 ? intField(file, key + " step", words[3]) : 1;
        if (step == 0 || (hi - lo) / step < 0 || (hi - lo) / step > 1000000) {
          throwBadInput(file, key, "min max step naming 1 to 10^6 files", quote(value));
        }
        for (int64_t n = lo; step > 0 ? n <= hi : n >= hi; n += step)
          h.dataFiles.push_back(formatDataFile(file, std::string(words[0]), n));
      } else {
        h.dataFiles.emplace_back(value);
      }
      h.detached = true;
    }
    // Other fields (content, centerings, units, labels, measurement frame, ...) carry
    // nothing the volume needs.
  }
  if (!haveDims) throwBadInput(file, "dimension", "a 'dimension:' field", "none");
  if (int(h.sizes.size()) != h.dimension) {
    throwBadInput(file, "sizes", std::to_string(h.dimension) + " sizes (the dimension)",
                  std::to_string(h.sizes.size()));
  }
  if (!h.type) throwBadInput(file, "type", "a 'type:' field", "none");
  if (h.detached && h.dataFiles.empty()) {
    throwBadInput(file, "data file", "at least one file name", "an empty LIST");
  }
  return h;
}

namespace {

// The three spatial axes of a header and their geometry (LPS); a fourth, time axis gives steps.
struct NrrdLayout {
  FileGeometry geometry;
  std::string note;
  int64_t steps = 1;
};

// The time axis of a 4-D header, or -1: the last (slowest) axis, when four axes are longer than
// 1 and the last has no space direction and kind time (or no kind to say otherwise). Files with
// three long axes keep their old meaning (x, y and time read as a volume).
int timeAxisOf(const NrrdHeader& h) {
  const int last = h.dimension - 1;
  if (h.dimension < 4 || h.sizes[std::size_t(last)] <= 1) return -1;
  int longAxes = 0;
  for (int64_t s : h.sizes)
    longAxes += s > 1 ? 1 : 0;
  if (longAxes < 4) return -1;
  const std::string kind = last < int(h.kinds.size()) ? h.kinds[std::size_t(last)] : "";
  const bool directed = !h.spaceDirections.empty() && int(h.spaceDirections.size()) > last &&
                        h.spaceDirections[std::size_t(last)].has_value();
  if (directed) return -1;
  if (kind == "time" || kind.empty() || kind == "???" || kind == "none" || kind == "domain")
    return last;
  return -1;
}

NrrdLayout layoutOf(const NrrdHeader& h, const std::string& file) {
  for (int64_t s : h.sizes) {
    if (s <= 0) {
      std::string all;
      for (int64_t x : h.sizes) {
        if (!all.empty()) all += ' ';
        all += std::to_string(x);
      }
      throwBadInput(file, "sizes", "positive sizes", all);
    }
  }
  const bool haveDirs = !h.spaceDirections.empty();
  if (haveDirs && int(h.spaceDirections.size()) != h.dimension) {
    throwBadInput(file, "space directions", std::to_string(h.dimension) + " entries",
                  std::to_string(h.spaceDirections.size()));
  }
  if (!h.spacings.empty() && int(h.spacings.size()) != h.dimension) {
    throwBadInput(file, "spacings", std::to_string(h.dimension) + " values",
                  std::to_string(h.spacings.size()));
  }
  // Spatial axes: those with a direction (or, without directions, every axis whose kind is
  // spatial); a non-spatial axis longer than 1 means more than one value per voxel.
  const int timeAxis = timeAxisOf(h);
  std::vector<int> axes;
  for (int a = 0; a < h.dimension; ++a) {
    if (a == timeAxis) continue;
    bool spatial = haveDirs ? bool(h.spaceDirections[a]) : true;
    if (!haveDirs && a < int(h.kinds.size())) {
      const std::string& k = h.kinds[a];
      spatial = k == "domain" || k == "space" || k == "time" || k == "???" || k == "none";
    }
    if (spatial) {
      axes.push_back(a);
    } else if (h.sizes[a] != 1) {
      throwBadInput(file, "sizes", "one value per voxel (a scalar volume)",
                    "axis " + std::to_string(a) + " of size " + std::to_string(h.sizes[a]) +
                        (a < int(h.kinds.size()) ? " and kind '" + h.kinds[a] + "'" : ""));
    }
  }
  // Drop size-1 axes beyond three (e.g. a singleton time axis); more than 3 real axes is 4D.
  while (axes.size() > 3) {
    bool dropped = false;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      if (h.sizes[axes[i]] == 1) {
        axes.erase(axes.begin() + long(i));
        dropped = true;
        break;
      }
    }
    if (!dropped) {
      throwBadInput(file, "dimension", "a 3D volume (at most 3 axes longer than 1)",
                    std::to_string(axes.size()) + " such axes");
    }
  }
  NrrdLayout out;
  if (timeAxis >= 0) out.steps = h.sizes[std::size_t(timeAxis)];
  FileGeometry& g = out.geometry;
  int64_t d[3] = {1, 1, 1};
  for (std::size_t i = 0; i < axes.size(); ++i)
    d[i] = h.sizes[axes[i]];
  g.dims = {d[0], d[1], d[2]};
  const std::string& sp = h.space;
  int spaceDim = h.spaceDimension;
  if (!sp.empty()) {
    if (sp.find("time") != std::string::npos || sp.size() == 4) {
      throwBadInput(file, "space", "a 3D space", quote(sp));
    }
    spaceDim = 3;
  }
  if (haveDirs) {
    Mat3 m = kIdentity3;
    bool usedWorld[3] = {false, false, false};
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const auto& v = *h.spaceDirections[axes[i]];
      if (int(v.size()) != (spaceDim > 0 ? spaceDim : 3) || v.size() != 3) {
        throwBadInput(file, "space directions", "3-component vectors (a 3D space)",
                      std::to_string(v.size()) + " components");
      }
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!(n > 0) || !std::isfinite(n)) {
        throwBadInput(file, "space directions", "finite non-zero vectors",
                      "axis " + std::to_string(axes[i]) + " of length " + std::to_string(n));
      }
      g.spacing[i] = n;
      for (int r = 0; r < 3; ++r)
        m[r * 3 + i] = v[r] / n;
    }
    // Padded axes (2D data) take an unused world axis.
    for (std::size_t i = 0; i < axes.size(); ++i) {
      int best = 0;
      for (int r = 1; r < 3; ++r)
        if (std::fabs(m[r * 3 + i]) > std::fabs(m[best * 3 + i])) best = r;
      usedWorld[best] = true;
    }
    for (std::size_t i = axes.size(); i < 3; ++i) {
      int w = 0;
      while (usedWorld[w])
        ++w;
      usedWorld[w] = true;
      for (int r = 0; r < 3; ++r)
        m[r * 3 + i] = r == w ? 1 : 0;
    }
    g.direction = m;
    g.spacingField = "space directions";
  } else {
    g.spacingField = "spacings";
    for (std::size_t i = 0; i < axes.size(); ++i) {
      // NaN is NRRD's "spacing not known" (taken as 1); 0, Inf or a negative value is refused.
      const double s = h.spacings.empty() ? std::nan("") : h.spacings[axes[i]];
      g.spacing[i] = std::isnan(s) ? 1.0 : s;
    }
  }
  if (h.spaceOrigin) {
    if (h.spaceOrigin->size() != 3) {
      throwBadInput(file, "space origin", "a 3-component vector",
                    std::to_string(h.spaceOrigin->size()) + " components");
    }
    g.origin = {(*h.spaceOrigin)[0], (*h.spaceOrigin)[1], (*h.spaceOrigin)[2]};
  }
  // Into LPS (right-handed) world space.
  if (sp == "right-anterior-superior" || sp == "ras") {
    g.direction = flipXY(g.direction);
    g.origin = flipXY(g.origin);
  } else if (sp == "left-anterior-superior" || sp == "las") {
    for (int c = 0; c < 3; ++c)
      g.direction[3 + c] = -g.direction[3 + c];
    g.origin[1] = -g.origin[1];
  } else if (sp == "3d-left-handed") {
    // A left-handed index frame (image rows top-down): reversing y makes it right-handed
    // without mirroring the anatomy (VTK's readers do the same for such files).
    for (int c = 0; c < 3; ++c)
      g.direction[3 + c] = -g.direction[3 + c];
    out.note = "space 3D-left-handed: y reversed into the right-handed world frame";
  } else if (!sp.empty() && sp != "left-posterior-superior" && sp != "lps" && sp != "scanner-xyz" &&
             sp != "3d-right-handed") {
    throwBadInput(file, "space", "a 3D NRRD space (LPS, RAS, LAS, scanner-xyz, 3D-...-handed)",
                  quote(sp));
  }
  return out;
}

// Geometry, type and byte order of a header (one step of a 4-D file).
VolumeSpec specOf(const NrrdHeader& h, const NrrdLayout& layout, const std::string& file) {
  VolumeSpec spec;
  spec.geometry = layout.geometry;
  spec.stored = *h.type;
  spec.dimsField = "sizes";
  if (storedSize(spec.stored) > 1 && !h.endian &&
      (h.encoding == NrrdHeader::Encoding::Raw || h.encoding == NrrdHeader::Encoding::Gzip)) {
    throwBadInput(file, "endian",
                  "little or big (required for " + std::string(storedName(spec.stored)) + ")",
                  "no endian field");
  }
  spec.endian = h.endian.value_or(Endian::Little);
  return spec;
}

struct DataPart {
  std::shared_ptr<MappedFile> file;
  std::size_t offset;  // after line skip (and byte skip for raw)
  std::string name;
};

}  // namespace

Volume readNrrd(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const auto bytes = f->bytes();
  const NrrdHeader h = parseNrrdHeader(asText(bytes), ctx.path);
  const NrrdLayout layout = layoutOf(h, ctx.path);
  if (layout.steps > 1) {
    // From a file, loadVolume reads one step (time_steps.h); memory input stays 3-D.
    throwBadInput(ctx.path, "sizes", "a 3D volume (4-D files are read a step at a time)",
                  std::to_string(layout.steps) + " time steps");
  }
  if (!layout.note.empty()) ctx.note(layout.note);

  VolumeSpec spec = specOf(h, layout, ctx.path);
  const std::size_t vs = storedSize(spec.stored);
  const int64_t dimsArr[3] = {spec.geometry.dims.x, spec.geometry.dims.y, spec.geometry.dims.z};
  checkDims(ctx.path, "sizes", dimsArr, 3);

  // Where the data is: after the attached header, or in one or more detached files.
  std::vector<DataPart> parts;
  if (h.detached) {
    for (const auto& name : h.dataFiles) {
      const auto df = ctx.openDetached(name, "data file");
      parts.push_back({df, 0, df->name()});
    }
  } else {
    if (!h.blankLineFound) {
      throwBadInput(ctx.path, "header", "a blank line before the attached data",
                    "the file ending in the header");
    }
    parts.push_back({f, h.headerEnd, ctx.path});
  }
  const uint64_t totalBytes = uint64_t(spec.geometry.dims.count()) * vs;
  const uint64_t count = uint64_t(spec.geometry.dims.count());
  if (count % parts.size() != 0) {
    throwBadInput(ctx.path, "data file",
                  "a number of files dividing the " + std::to_string(count) + " voxels",
                  std::to_string(parts.size()) + " files");
  }
  const uint64_t partBytes = totalBytes / parts.size();
  long double available = 0;
  for (auto& part : parts) {
    part.offset = skipLines(part.name, part.file->bytes(), part.offset, h.lineSkip);
    if (h.encoding == NrrdHeader::Encoding::Raw) {
      const std::size_t size = part.file->size();
      if (h.byteSkip == -1) {
        if (size < part.offset + partBytes) {
          throwBadInput(part.name, "data", std::to_string(partBytes) + " bytes of raw voxels",
                        std::to_string(size - std::min(size, part.offset)) + " bytes");
        }
        part.offset = size - partBytes;
      } else {
        part.offset += std::size_t(h.byteSkip);
      }
      const uint64_t have = part.offset <= size ? size - part.offset : 0;
      if (have < partBytes) {
        throwBadInput(part.name, "data",
                      std::to_string(partBytes) + " bytes of raw voxels (sizes " +
                          std::to_string(spec.geometry.dims.x) + "x" +
                          std::to_string(spec.geometry.dims.y) + "x" +
                          std::to_string(spec.geometry.dims.z) + " " +
                          std::string(storedName(spec.stored)) + ")",
                      std::to_string(have) + " bytes (truncated or a header lying about size)");
      }
      available += (long double)have;
    } else if (h.encoding == NrrdHeader::Encoding::Gzip && h.byteSkip == -1) {
      throwBadInput(ctx.path, "byte skip", "a count >= 0 with gzip encoding", "-1");
    } else {
      available += (long double)(part.file->size() - std::min(part.file->size(), part.offset));
    }
  }
  switch (h.encoding) {
    case NrrdHeader::Encoding::Raw:
      spec.maxDecodedBytes = available;
      spec.dataWhat = "raw data";
      break;
    case NrrdHeader::Encoding::Gzip:
      spec.maxDecodedBytes = available * kMaxDeflateRatio;
      spec.dataWhat = "gzip data";
      break;
    case NrrdHeader::Encoding::Ascii:
      spec.maxDecodedBytes = (available / 2 + 1) * vs;
      spec.dataWhat = "ASCII data";
      break;
    case NrrdHeader::Encoding::Hex:
      spec.maxDecodedBytes = available / 2;
      spec.dataWhat = "hex data";
      break;
  }

  if (parts.size() == 1 && h.encoding == NrrdHeader::Encoding::Raw) {
    if (auto v = tryWrapMapped(spec, parts[0].file, parts[0].offset, ctx)) return std::move(*v);
  }
  VolumeBuilder builder(spec, ctx);
  Progress progress = ctx.progress(filesSize(parts));
  uint64_t progressBase = 0;
  for (const auto& part : parts) {
    const auto data = part.file->bytes().subspan(part.offset);
    switch (h.encoding) {
      case NrrdHeader::Encoding::Raw: {
        SpanReader r(data);
        pumpVoxels(r, builder.writer(), partBytes, part.name, "data", &progress, progressBase);
        break;
      }
      case NrrdHeader::Encoding::Gzip: {
        InflateReader r(data, part.name, "gzip data");
        r.skip(uint64_t(h.byteSkip), part.name, "byte skip");
        pumpVoxels(r, builder.writer(), partBytes, part.name, "gzip data", &progress, progressBase);
        break;
      }
      case NrrdHeader::Encoding::Ascii: {
        AsciiNumbers numbers({reinterpret_cast<const char*>(data.data()), data.size()}, part.name,
                             "ascii data");
        pumpAscii(numbers, builder.writer(), partBytes / vs, part.name, "ascii data");
        break;
      }
      case NrrdHeader::Encoding::Hex: {
        std::vector<std::byte> buf;
        buf.reserve(std::size_t(std::min<uint64_t>(partBytes, 1 << 20)));
        uint64_t left = partBytes;
        std::size_t pos = 0;
        int hi = -1;
        while (left > 0 && pos < data.size()) {
          const char c = char(data[pos++]);
          int v = -1;
          if (c >= '0' && c <= '9') v = c - '0';
          if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
          if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
          if (v < 0) {
            if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
            throwBadInput(part.name, "hex data", "hexadecimal digits",
                          quote(std::string_view(&c, 1)));
          }
          if (hi < 0) {
            hi = v;
            continue;
          }
          buf.push_back(std::byte(hi * 16 + v));
          hi = -1;
          --left;
          if (buf.size() == buf.capacity() || left == 0) {
            builder.writer().push(buf);
            buf.clear();
          }
        }
        if (left > 0) {
          throwBadInput(part.name, "hex data", std::to_string(partBytes) + " bytes",
                        std::to_string(partBytes - left) + " (the data ends early)");
        }
        break;
      }
    }
    progressBase += part.file->size();
  }
  return builder.finish();
}

namespace {

// Where raw voxels of `bytes` bytes start in the data file: after the attached header, or at
// byte skip (-1: they end the file).
uint64_t dataOffset(const NrrdHeader& h, const std::string& path, const std::string& dataPath,
                    uint64_t bytes) {
  uint64_t offset = h.detached ? 0 : uint64_t(h.headerEnd);
  if (!h.detached && !h.blankLineFound) {
    throwBadInput(path, "header", "a blank line before the attached data",
                  "the file ending in the header");
  }
  if (h.byteSkip >= 0) return offset + uint64_t(h.byteSkip);
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(dataPath, ec);
  if (ec || size < bytes) {
    throwBadInput(dataPath, "file size", "at least " + std::to_string(bytes) + " bytes",
                  ec ? ec.message() : std::to_string(size));
  }
  return size - bytes;
}

}  // namespace

InPlaceVoxels nrrdInPlace(const std::string& path, bool allowReorient) {
  const SilentContext silent(path);
  const LoadContext& ctx = silent.ctx;
  const auto head = MappedFile::openPrefix(path, kMaxHeaderBytes);
  const NrrdHeader h = parseNrrdHeader(asText(head->bytes()), path);
  const NrrdLayout layout = layoutOf(h, path);
  if (layout.steps > 1) {
    throwBadInput(path, "sizes", "one 3-D volume (to map in place)",
                  std::to_string(layout.steps) + " time steps");
  }
  if (h.encoding != NrrdHeader::Encoding::Raw) {
    throwBadInput(path, "encoding", "raw (to map in place; load other encodings normally)",
                  h.encoding == NrrdHeader::Encoding::Gzip ? "gzip" : "text");
  }
  const VolumeSpec spec = specOf(h, layout, path);
  const auto [type, pl] =
      checkInPlace(spec, path, {"type", "endian", "space directions", layout.geometry.spacingField},
                   allowReorient);
  if (h.lineSkip != 0) {
    throwBadInput(path, "line skip", "0 (to map in place)", std::to_string(h.lineSkip));
  }
  if (h.dataFiles.size() > 1) {
    throwBadInput(path, "data file", "a single file (to map in place)",
                  std::to_string(h.dataFiles.size()) + " files");
  }
  const Dims& d = spec.geometry.dims;
  const int64_t dims[3] = {d.x, d.y, d.z};
  checkDims(path, "sizes", dims, 3);
  const std::string dataPath = h.detached ? ctx.resolve(h.dataFiles[0], "data file") : path;
  const uint64_t bytes = uint64_t(d.count()) * voxelSize(type);
  return InPlaceVoxels{dataPath, dataOffset(h, path, dataPath, bytes), d, type, pl};
}

std::optional<TimeStepLayout> probeNrrdSteps(std::span<const std::byte> header, uint64_t fileSize,
                                             const LoadContext& ctx) {
  const auto parsed = parseHeaderPrefix(header, fileSize, ctx.path, parseNrrdHeader);
  if (!parsed) return std::nullopt;
  const NrrdHeader& h = *parsed;
  const NrrdLayout layout = layoutOf(h, ctx.path);
  if (layout.steps <= 1) return std::nullopt;
  if (!layout.note.empty()) ctx.note(layout.note);
  TimeStepLayout t;
  t.format = "nrrd";
  t.steps = layout.steps;
  t.spec = specOf(h, layout, ctx.path);
  const bool gzip = h.encoding == NrrdHeader::Encoding::Gzip;
  if (!gzip && h.encoding != NrrdHeader::Encoding::Raw) {
    throwBadInput(ctx.path, "encoding", "raw or gzip in a 4-D file (read a step at a time)",
                  h.encoding == NrrdHeader::Encoding::Ascii ? "ascii" : "hex");
  }
  if (h.lineSkip > 0) {
    throwBadInput(ctx.path, "line skip", "0 in a 4-D file", std::to_string(h.lineSkip));
  }
  if (gzip && h.byteSkip == -1) {
    throwBadInput(ctx.path, "byte skip", "a count >= 0 with gzip encoding", "-1");
  }
  t.deflated = gzip;
  if (h.detached) {
    for (const auto& name : h.dataFiles)
      t.parts.push_back({ctx.resolve(name, "data file"), 0});
  } else {
    if (!h.blankLineFound) {
      throwBadInput(ctx.path, "header", "a blank line before the attached data",
                    "the file ending in the header");
    }
    t.parts.push_back({ctx.path, h.headerEnd});
  }
  for (auto& part : t.parts) {
    if (gzip) {
      t.skipDecoded = uint64_t(h.byteSkip);
    } else if (h.byteSkip == -1) {  // the data ends the file
      const uint64_t size = inputFileSize(part.path, "data file");
      part.offset = size - std::min(size, t.partBytes());
    } else {
      part.offset += uint64_t(h.byteSkip);
    }
  }
  checkTimeStepLayout(t, ctx.path);
  return t;
}

}  // namespace volcast::io
