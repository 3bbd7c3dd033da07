// NIfTI-1 / NIfTI-2 (.nii, .nii.gz, .hdr/.img) through nifticlib: the header is checked field by
// field here (clear messages), nifticlib turns it into a nifti_image (byte order, qform/sform
// matrices), and the voxels stream from the (gzip'd) file into the volume with no extra copy.
// scl_slope/scl_inter are applied; sform wins over qform; RAS becomes LPS.
#include <nifti/nifti2_io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <utility>
#include <vector>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/time_steps.h"
#include "io/volume_builder.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

struct NimDeleter {
  void operator()(nifti_image* n) const {
    if (n) nifti_image_free(n);
  }
};
using NimPtr = std::unique_ptr<nifti_image, NimDeleter>;

std::optional<StoredType> niftiType(int dt) {
  constexpr std::pair<int, StoredType> kTypes[] = {
      {DT_UINT8, StoredType::U8},   {DT_INT8, StoredType::I8},    {DT_INT16, StoredType::I16},
      {DT_UINT16, StoredType::U16}, {DT_INT32, StoredType::I32},  {DT_UINT32, StoredType::U32},
      {DT_INT64, StoredType::I64},  {DT_UINT64, StoredType::U64}, {DT_FLOAT32, StoredType::F32},
      {DT_FLOAT64, StoredType::F64}};
  for (const auto& [code, type] : kTypes) {
    if (code == dt) return type;
  }
  return std::nullopt;
}

template <class T>
T get(const unsigned char* h, std::size_t off, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, h + off, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

bool endsWithLower(const std::string& s, const char* suffix) {
  const std::string l = toLower(s);
  const std::size_t n = std::strlen(suffix);
  return l.size() >= n && l.compare(l.size() - n, n, suffix) == 0;
}

// The checks nifticlib makes silently (or with stderr chatter), as messages naming the field.
struct CheckedHeader {
  int version;  // 1 or 2 (Analyze 7.5 counts as 1 without a magic)
  bool swap;
  int64_t dims[8];
  double pixdim[8];  // as stored (nifticlib quietly turns 0 and Inf into 1)
  StoredType stored;
  int64_t voxOffset;
};

CheckedHeader checkHeader(const unsigned char* h, std::size_t n, const std::string& file) {
  CheckedHeader c{};
  if (n < 348)
    throwBadInput(file, "header", "a 348-byte NIfTI-1 or 540-byte NIfTI-2 header",
                  std::to_string(n) + " bytes");
  const int32_t size = get<int32_t>(h, 0, false);
  const int32_t sizeSwapped = get<int32_t>(h, 0, true);
  if (size == 348 || sizeSwapped == 348) {
    c.version = 1;
    c.swap = size != 348;
  } else if (size == 540 || sizeSwapped == 540) {
    c.version = 2;
    c.swap = size != 540;
    if (n < 540) throwBadInput(file, "header", "540 bytes (NIfTI-2)", std::to_string(n));
  } else {
    throwBadInput(file, "sizeof_hdr", "348 (NIfTI-1) or 540 (NIfTI-2)", std::to_string(size));
  }
  // The magic must agree with the header size: nifticlib trusts the magic's version digit and
  // would treat a 348-byte header as a 540-byte one (a stack overflow found by fuzzing).
  if (c.version == 1) {
    const bool nifti1 =
        std::memcmp(h + 344, "n+1\0", 4) == 0 || std::memcmp(h + 344, "ni1\0", 4) == 0;
    const bool versioned = h[344] == 'n' && h[347] == 0 && (h[345] == 'i' || h[345] == '+') &&
                           h[346] >= '1' && h[346] <= '9';
    if (versioned && !nifti1) {
      throwBadInput(file, "magic", "'n+1' or 'ni1' in a 348-byte header",
                    quote(std::string_view(reinterpret_cast<const char*>(h + 344), 3)));
    }
  } else if (std::memcmp(h + 4, "n+2\0", 4) != 0 && std::memcmp(h + 4, "ni2\0", 4) != 0) {
    throwBadInput(file, "magic", "'n+2' or 'ni2' in a 540-byte header",
                  quote(std::string_view(reinterpret_cast<const char*>(h + 4), 3)));
  }
  int dt;
  if (c.version == 1) {
    for (int i = 0; i < 8; ++i)
      c.dims[i] = get<int16_t>(h, 40 + 2 * i, c.swap);
    dt = get<int16_t>(h, 70, c.swap);
    for (int i = 0; i < 8; ++i)
      c.pixdim[i] = get<float>(h, 76 + 4 * i, c.swap);
    const float off = get<float>(h, 108, c.swap);
    if (!std::isfinite(off) || off < 0 || off > 1e12f) {
      throwBadInput(file, "vox_offset", "a byte offset >= 0", std::to_string(off));
    }
    c.voxOffset = int64_t(off);
  } else {
    for (int i = 0; i < 8; ++i)
      c.dims[i] = get<int64_t>(h, 16 + 8 * i, c.swap);
    dt = get<int16_t>(h, 12, c.swap);
    for (int i = 0; i < 8; ++i)
      c.pixdim[i] = get<double>(h, 104 + 8 * i, c.swap);
    c.voxOffset = get<int64_t>(h, 168, c.swap);
    if (c.voxOffset < 0)
      throwBadInput(file, "vox_offset", "a byte offset >= 0", std::to_string(c.voxOffset));
  }
  auto dimText = [&] {
    std::string s;
    for (int i = 0; i < 8; ++i) {
      if (i) s += ' ';
      s += std::to_string(c.dims[i]);
    }
    return s;
  };
  if (c.dims[0] < 1 || c.dims[0] > 7) throwBadInput(file, "dim[0]", "1 to 7", dimText());
  for (int i = 4; i <= c.dims[0]; ++i) {
    if (c.dims[i] <= 0) c.dims[i] = 1;  // unused time/extra axes: nifticlib reads them as 1 too
  }
  for (int i = 1; i <= c.dims[0]; ++i) {
    if (c.dims[i] <= 0) throwBadInput(file, "dim", "positive sizes dim[1..dim[0]]", dimText());
    if (c.dims[i] >= (int64_t(1) << 31)) throwBadInput(file, "dim", "sizes below 2^31", dimText());
  }
  const auto t = niftiType(dt);
  if (!t) {
    throwBadInput(file, "datatype", "a scalar type (uint8, int16, float32, ...)",
                  std::to_string(dt) + (dt == DT_RGB24 || dt == DT_RGBA32 ? " (RGB)" : "") +
                      (dt == DT_COMPLEX64 || dt == DT_COMPLEX128 ? " (complex)" : ""));
  }
  c.stored = *t;
  checkDims(file, "dim", c.dims + 1, int(c.dims[0]));
  return c;
}

// A checked header, nifticlib's view of it and one 3-D volume's spec (geometry, type, scaling).
struct NiftiParsed {
  CheckedHeader c;
  NimPtr nim;
  VolumeSpec spec;
  int64_t extra = 1;  // volumes beyond the first three axes: dim[4] x ... x dim[dim[0]]
};

NiftiParsed parseNifti(const unsigned char* h, std::size_t got, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  NiftiParsed p;
  p.c = checkHeader(h, got, file);
  const CheckedHeader& c2 = p.c;
  nifti_set_debug_level(0);  // our own messages instead of nifticlib's stderr
  NimPtr& nim = p.nim;
  if (c2.version == 1) {
    nifti_1_header n1;
    std::memcpy(&n1, h, sizeof n1);
    nim.reset(nifti_convert_n1hdr2nim(n1, nullptr));
  } else {
    nifti_2_header n2;
    std::memcpy(&n2, h, sizeof n2);
    nim.reset(nifti_convert_n2hdr2nim(n2, nullptr));
  }
  if (!nim) throwBadInput(file, "header", "a header nifticlib accepts", "one it rejects");

  VolumeSpec& spec = p.spec;
  spec.stored = c2.stored;
  spec.dimsField = "dim";
  spec.endian = c2.swap ? Endian::Big : Endian::Little;  // relative to this little-endian host
  FileGeometry& g = spec.geometry;
  g.dims = {nim->nx, c2.dims[0] >= 2 ? nim->ny : 1, c2.dims[0] >= 3 ? nim->nz : 1};
  for (int i = 4; i <= c2.dims[0]; ++i)
    p.extra *= c2.dims[i];
  const nifti_dmat44* m = nim->sform_code > 0   ? &nim->sto_xyz
                          : nim->qform_code > 0 ? &nim->qto_xyz
                                                : nullptr;
  if (m) {
    Mat3 ras{};
    std::array<double, 3> origin{};
    for (int r = 0; r < 3; ++r) {
      for (int a = 0; a < 3; ++a)
        ras[r * 3 + a] = m->m[r][a];
      origin[r] = m->m[r][3];
    }
    for (int a = 0; a < 3; ++a) {
      const double len =
          std::sqrt(ras[a] * ras[a] + ras[3 + a] * ras[3 + a] + ras[6 + a] * ras[6 + a]);
      if (!(len > 0) || !std::isfinite(len)) {
        throwBadInput(file, nim->sform_code > 0 ? "srow" : "quatern/pixdim",
                      "a non-degenerate voxel-to-world matrix",
                      "axis " + std::to_string(a) + " of length " + std::to_string(len));
      }
      g.spacing[a] = len;
      g.spacingField = nim->sform_code > 0 ? "srow" : "quatern/pixdim";
      for (int r = 0; r < 3; ++r)
        ras[r * 3 + a] /= len;
    }
    g.direction = flipXY(ras);
    g.origin = flipXY(origin);
  } else {
    for (int a = 0; a < 3; ++a) {
      // As stored (checked with every reader's spacing); an axis the file lacks (2D) is 1.
      g.spacing[a] = a < c2.dims[0] ? c2.pixdim[a + 1] : 1.0;
    }
    g.spacingField = "pixdim";
    ctx.note("no qform or sform (Analyze-style): axes taken as they are, spacing from pixdim");
  }
  if (std::isfinite(nim->scl_slope) && nim->scl_slope != 0 && std::isfinite(nim->scl_inter)) {
    spec.scaling = {nim->scl_slope, nim->scl_inter};
  }
  return p;
}

// Reads the header (348 bytes, or 540 for NIfTI-2) from the start of a file's (inflated) bytes.
std::size_t readHeaderBytes(ByteReader& reader, unsigned char (&h)[540]) {
  std::size_t got = reader.read(reinterpret_cast<std::byte*>(h), 348);
  if (got == 348) {
    int32_t size;
    std::memcpy(&size, h, 4);
    if (size == 540 || int32_t(__builtin_bswap32(uint32_t(size))) == 540) {
      got += reader.read(reinterpret_cast<std::byte*>(h) + 348, 540 - 348);  // NIfTI-2
    }
  }
  return got;
}

bool isGzip(std::span<const std::byte> b) {
  return b.size() >= 2 && b[0] == std::byte{0x1f} && b[1] == std::byte{0x8b};
}

// The .img next to a .hdr (or .hdr.gz); empty when the file holds its own voxels.
std::string pairedImage(const LoadContext& ctx) {
  const std::string& file = ctx.path;
  if (!ctx.allowExternalFiles || !(endsWithLower(file, ".hdr") || endsWithLower(file, ".hdr.gz")))
    return "";
  const std::string img = file.substr(0, file.size() - (endsWithLower(file, ".gz") ? 7 : 4));
  for (const char* ext : {".img", ".img.gz", ".IMG"}) {
    if (std::filesystem::exists(img + ext)) return img + ext;
  }
  throwBadInput(file, "image file", "a " + img + ".img next to the header", "none");
}

}  // namespace

Volume readNifti(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  const auto bytes = f->bytes();
  const bool gz = isGzip(bytes);
  unsigned char h[540]{};
  std::unique_ptr<ByteReader> reader;
  if (gz) {
    reader = std::make_unique<InflateReader>(bytes, file, "gzip data");
  } else {
    reader = std::make_unique<SpanReader>(bytes);
  }
  const std::size_t got = readHeaderBytes(*reader, h);
  NiftiParsed parsed = parseNifti(h, got, ctx);
  const CheckedHeader& c2 = parsed.c;
  VolumeSpec spec = parsed.spec;
  const FileGeometry& g = spec.geometry;
  if (parsed.extra > 1) {
    ctx.note(std::to_string(parsed.extra) + " volumes (dim[4..]): the first one is read");
  }

  // Where the voxels are: this file after vox_offset, or the .img next to a .hdr.
  std::shared_ptr<MappedFile> dataFile = f;
  std::unique_ptr<ByteReader> dataReader;
  bool dataGz = gz;
  const std::string image = pairedImage(ctx);
  const bool pair = !image.empty();
  uint64_t skip = uint64_t(c2.voxOffset);
  if (pair) {
    dataFile = ctx.open(image, "image file");
    dataGz = isGzip(dataFile->bytes());
  } else if (c2.voxOffset < (c2.version == 1 ? 348 : 540)) {
    throwBadInput(file, "vox_offset", "at least the header size in a single-file NIfTI",
                  std::to_string(c2.voxOffset));
  }
  const auto db = dataFile->bytes();
  const std::size_t vs = storedSize(spec.stored);
  const uint64_t need = uint64_t(g.dims.count()) * vs;
  if (!dataGz) {
    if (pair) skip = uint64_t(c2.voxOffset);
    const uint64_t have = skip <= db.size() ? db.size() - skip : 0;
    if (have < need) {
      throwBadInput(dataFile->name(), "data",
                    std::to_string(need) + " bytes of voxels (dim " + std::to_string(g.dims.x) +
                        "x" + std::to_string(g.dims.y) + "x" + std::to_string(g.dims.z) + " " +
                        std::string(storedName(spec.stored)) + ")",
                    std::to_string(have) + " bytes (truncated or a header lying about size)");
    }
    spec.maxDecodedBytes = (long double)have;
    spec.dataWhat = "raw data";
    if (auto v = tryWrapMapped(spec, dataFile, skip, ctx)) return std::move(*v);
    dataReader = std::make_unique<SpanReader>(db.subspan(std::size_t(skip)));
    skip = 0;
  } else {
    spec.maxDecodedBytes = (long double)db.size() * kMaxDeflateRatio;
    spec.dataWhat = "gzip data";
    if (pair) {
      dataReader = std::make_unique<InflateReader>(db, dataFile->name(), "gzip data");
    } else {
      dataReader = std::move(reader);  // already past the header
      skip -= got;
    }
  }
  VolumeBuilder b(spec, ctx);
  dataReader->skip(skip, dataFile->name(), "vox_offset");
  Progress progress = ctx.progress(db.size());
  pumpVoxels(*dataReader, b.writer(), need, dataFile->name(), dataGz ? "gzip data" : "data",
             &progress);
  return b.finish();
}

InPlaceVoxels niftiInPlace(const std::string& path, bool allowReorient) {
  const SilentContext silent(path);
  const LoadContext& ctx = silent.ctx;
  const auto head = MappedFile::openPrefix(path, 540);
  if (isGzip(head->bytes())) {
    throwBadInput(path, "encoding", "uncompressed .nii (to map in place; load .nii.gz normally)",
                  "gzip");
  }
  SpanReader reader(head->bytes());
  unsigned char h[540]{};
  const std::size_t got = readHeaderBytes(reader, h);
  const NiftiParsed p = parseNifti(h, got, ctx);
  const VolumeSpec& spec = p.spec;
  if (p.extra > 1) {
    throwBadInput(path, "dim", "one 3-D volume (to map in place)",
                  std::to_string(p.extra) + " volumes in dim[4..]");
  }
  if (p.c.voxOffset < (p.c.version == 1 ? 348 : 540)) {
    throwBadInput(path, "vox_offset", "at least the header size in a single-file NIfTI",
                  std::to_string(p.c.voxOffset));
  }
  if (!spec.scaling.identity()) {
    throwBadInput(path, "scl_slope", "none (to map in place; scaled voxels are loaded)",
                  std::to_string(spec.scaling.slope) + ", scl_inter " +
                      std::to_string(spec.scaling.intercept));
  }
  const auto [type, pl] = checkInPlace(
      spec, path, {"datatype", "byte order", "orientation", "direction"}, allowReorient);
  return InPlaceVoxels{path, uint64_t(p.c.voxOffset), spec.geometry.dims, type, pl};
}

std::optional<TimeStepLayout> probeNiftiSteps(std::span<const std::byte> header, uint64_t,
                                              const LoadContext& ctx) {
  const bool gz = isGzip(header);
  std::unique_ptr<ByteReader> reader;
  if (gz) {
    reader = std::make_unique<InflateReader>(header, ctx.path, "gzip data");
  } else {
    reader = std::make_unique<SpanReader>(header);
  }
  unsigned char h[540]{};
  const std::size_t got = readHeaderBytes(*reader, h);
  const CheckedHeader c = checkHeader(h, got, ctx.path);
  // A time series: dim[4] > 1 and nothing beyond (dim[5..7] are vector components and the like,
  // whose first volume the 3-D reader takes).
  if (c.dims[0] < 4 || c.dims[4] <= 1) return std::nullopt;
  for (int i = 5; i <= c.dims[0]; ++i)
    if (c.dims[i] > 1) return std::nullopt;
  NiftiParsed parsed = parseNifti(h, got, ctx);
  TimeStepLayout t;
  t.format = "nifti";
  t.steps = c.dims[4];
  t.spec = parsed.spec;
  const std::string image = pairedImage(ctx);
  if (image.empty() && c.voxOffset < (c.version == 1 ? 348 : 540)) {
    throwBadInput(ctx.path, "vox_offset", "at least the header size in a single-file NIfTI",
                  std::to_string(c.voxOffset));
  }
  const std::string data = image.empty() ? ctx.path : image;
  t.deflated = image.empty() ? gz : isGzip(MappedFile::openPrefix(image, 2)->bytes());
  if (t.deflated) {
    t.parts.push_back({data, 0});
    t.skipDecoded = uint64_t(c.voxOffset);
  } else {
    t.parts.push_back({data, uint64_t(c.voxOffset)});
  }
  checkTimeStepLayout(t, ctx.path);
  return t;
}

}  // namespace volcast::io
