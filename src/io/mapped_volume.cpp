// Read-only memory-mapped raw and NRRD volumes (include/volcast/mapped_volume.h).
#include "volcast/mapped_volume.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "io/mapped_file.h"
#include "io/mapping_guard.h"
#include "io/placement.h"
#include "io/readers.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast {

namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

// The mapping, owned by the volumes that wrap it; guarded against the file shrinking.
struct Mapping {
  void* base = MAP_FAILED;
  std::size_t size = 0;
  int guard = -1;
  ~Mapping() {
    io::unguardMapping(guard);
    if (base != MAP_FAILED) ::munmap(base, size);
  }
};

std::shared_ptr<Mapping> mapFile(const std::string& path, uint64_t* size) {
  const InputFile in(path);  // a regular file, recorded as an input
  if (in.size() == 0) throwBadInput(path, "file", "a non-empty file to memory-map", "0 bytes");
  auto m = std::make_shared<Mapping>();
  m->size = std::size_t(in.size());
  m->base = ::mmap(nullptr, m->size, PROT_READ, MAP_SHARED, in.fd(), 0);
  if (m->base == MAP_FAILED) {
    throwBadInput(path, "file", "a mappable file", std::strerror(errno));
  }
  m->guard = io::guardMapping(m->base, m->size, path);
  *size = in.size();
  return m;
}

Volume wrapMapped(const std::string& path, const std::shared_ptr<Mapping>& m, uint64_t offset,
                  Dims dims, VoxelType type, const std::array<float, 3>& spacing,
                  const std::array<float, 3>& origin) {
  const std::size_t vs = voxelSize(type);
  if (offset % vs != 0) {
    throwBadInput(path, "data offset",
                  "a multiple of the voxel size " + std::to_string(vs) +
                      " to be mapped in place (detach the header, or load without mapping)",
                  std::to_string(offset));
  }
  auto* data = static_cast<std::byte*>(m->base) + offset;
  Volume v = Volume::wrap(dims, type, m, data);
  v.spacing = spacing;
  v.origin = origin;
  v.source = path;
  return v;
}

void checkDims(const std::string& path, const std::string& field, Dims d) {
  constexpr int64_t kMaxSide = 1 << 20;
  for (const int64_t n : {d.x, d.y, d.z}) {
    if (n < 1 || n > kMaxSide) {
      throwBadInput(path, field, "three sizes in 1.." + std::to_string(kMaxSide),
                    std::to_string(d.x) + " " + std::to_string(d.y) + " " + std::to_string(d.z));
    }
  }
}

std::string lower(std::string s) {
  for (char& c : s)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::optional<VoxelType> nrrdType(const std::string& t) {
  const std::string s = lower(t);
  if (s == "uchar" || s == "unsigned char" || s == "uint8" || s == "uint8_t") return VoxelType::U8;
  if (s == "ushort" || s == "unsigned short" || s == "unsigned short int" || s == "uint16" ||
      s == "uint16_t") {
    return VoxelType::U16;
  }
  if (s == "short" || s == "short int" || s == "signed short" || s == "signed short int" ||
      s == "int16" || s == "int16_t") {
    return VoxelType::I16;
  }
  if (s == "float") return VoxelType::F32;
  return std::nullopt;
}

std::vector<double> numbers(const std::string& path, const std::string& field,
                            const std::string& text, size_t count) {
  std::string t = text;
  for (char& c : t) {
    if (c == '(' || c == ')' || c == ',') c = ' ';
  }
  std::istringstream in(t);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    try {
      size_t used = 0;
      out.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (...) {
      throwBadInput(path, field, std::to_string(count) + " numbers", "'" + text + "'");
    }
  }
  if (out.size() != count) {
    throwBadInput(path, field, std::to_string(count) + " numbers", "'" + text + "'");
  }
  return out;
}

}  // namespace

Volume mapRawVolume(const std::string& path, const RawParams& p) {
  checkDims(path, "dims", p.dims);
  io::checkSpacing(path, "--spacing", {p.spacing[0], p.spacing[1], p.spacing[2]}, p.dims);
  uint64_t size = 0;
  auto m = mapFile(path, &size);
  const long double need = (long double)p.dims.x * p.dims.y * p.dims.z * voxelSize(p.type);
  if (need + (long double)p.headerBytes != (long double)size) {
    throwBadInput(path, "file size",
                  std::to_string(p.headerBytes) + " + " + std::to_string(p.dims.x) + "x" +
                      std::to_string(p.dims.y) + "x" + std::to_string(p.dims.z) + " x " +
                      std::to_string(voxelSize(p.type)) + " bytes (" +
                      std::string(toString(p.type)) + ")",
                  std::to_string(size) + " bytes");
  }
  if (p.endian == Endian::Big && voxelSize(p.type) > 1) {
    throwBadInput(path, "endian",
                  "little (big-endian data needs a byte swap: load it without mapping)", "big");
  }
  return wrapMapped(path, m, p.headerBytes, p.dims, p.type, p.spacing, {0, 0, 0});
}

Volume mapNrrdVolume(const std::string& path) {
  // The header, read (not mapped) from the first bytes of the file.
  const auto head = io::MappedFile::openPrefix(path, kMaxHeaderBytes);
  std::istringstream in(
      std::string(reinterpret_cast<const char*>(head->bytes().data()), head->size()));
  std::string line;
  if (!std::getline(in, line) || line.rfind("NRRD000", 0) != 0) {
    throwBadInput(path, "magic", "NRRD0001..NRRD0005", "'" + line.substr(0, 16) + "'");
  }
  std::optional<VoxelType> type;
  std::string typeText, encoding = "raw", endian, dataFile;
  int dimension = 0;
  std::vector<double> sizes, spacings, origin{0, 0, 0};
  std::vector<double> directions;
  int64_t byteSkip = 0, lineSkip = 0;
  uint64_t headerEnd = 0;
  bool blank = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      blank = true;
      break;
    }
    if (line[0] == '#') continue;
    size_t colon = line.find(":=");
    if (colon != std::string::npos) continue;  // key/value pairs: ignored
    colon = line.find(':');
    if (colon == std::string::npos) throwBadInput(path, "header line", "'field: value'", line);
    const std::string key = lower(trim(line.substr(0, colon)));
    const std::string value = trim(line.substr(colon + 1));
    if (key == "type") {
      typeText = value;
      type = nrrdType(value);
      if (!type) {
        throwBadInput(path, "type", "uchar, ushort, short or float (to map in place)",
                      "'" + value + "'");
      }
    } else if (key == "dimension") {
      dimension = std::atoi(value.c_str());
    } else if (key == "sizes") {
      sizes = numbers(path, "sizes", value, 3);
    } else if (key == "encoding") {
      encoding = lower(value);
    } else if (key == "endian") {
      endian = lower(value);
    } else if (key == "spacings") {
      spacings = numbers(path, "spacings", value, 3);
    } else if (key == "space directions") {
      directions = numbers(path, "space directions", value, 9);
    } else if (key == "space origin") {
      origin = numbers(path, "space origin", value, 3);
    } else if (key == "data file" || key == "datafile") {
      dataFile = value;
    } else if (key == "byte skip") {
      byteSkip = std::atoll(value.c_str());
    } else if (key == "line skip") {
      lineSkip = std::atoll(value.c_str());
    }
  }
  if (blank) headerEnd = uint64_t(in.tellg());
  if (dimension != 3) throwBadInput(path, "dimension", "3", std::to_string(dimension));
  if (!type) throwBadInput(path, "type", "a type field", "none");
  if (sizes.size() != 3) throwBadInput(path, "sizes", "3 sizes", "none");
  if (encoding != "raw") {
    throwBadInput(path, "encoding", "raw (to map in place; load other encodings normally)",
                  encoding);
  }
  if (voxelSize(*type) > 1 && endian == "big") {
    throwBadInput(path, "endian",
                  "little (big-endian data needs a byte swap: load it without mapping)", "big");
  }
  if (lineSkip != 0) {
    throwBadInput(path, "line skip", "0 (to map in place)", std::to_string(lineSkip));
  }
  std::array<double, 3> spacing{1, 1, 1};
  std::string spacingField = "spacings";
  if (!directions.empty()) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const double v = directions[size_t(r * 3 + c)];
        if ((r == c && !(v > 0)) || (r != c && v != 0)) {
          throwBadInput(path, "space directions",
                        "axis-aligned positive directions (to map in place)",
                        "a rotated or flipped frame");
        }
      }
      spacing[size_t(r)] = directions[size_t(r * 4)];
    }
    spacingField = "space directions";
  } else if (!spacings.empty()) {
    for (int a = 0; a < 3; ++a)  // NaN: NRRD's "not known", taken as 1 (as the loader does)
      spacing[size_t(a)] = std::isnan(spacings[size_t(a)]) ? 1.0 : spacings[size_t(a)];
  }
  const Dims dims{int64_t(sizes[0]), int64_t(sizes[1]), int64_t(sizes[2])};
  checkDims(path, "sizes", dims);
  io::checkSpacing(path, spacingField, spacing, dims);
  const uint64_t dataBytes = uint64_t(dims.count()) * voxelSize(*type);
  std::string dataPath = path;
  uint64_t offset = 0;
  if (!dataFile.empty()) {
    if (lower(dataFile).rfind("list", 0) == 0 || dataFile.find('%') != std::string::npos) {
      throwBadInput(path, "data file", "a single file (to map in place)", "'" + dataFile + "'");
    }
    const std::filesystem::path p(dataFile);
    dataPath =
        p.is_absolute() ? dataFile : (std::filesystem::path(path).parent_path() / p).string();
  } else {
    if (!blank) throwBadInput(path, "header", "a blank line before the data", "end of file");
    offset = headerEnd;
  }
  uint64_t size = 0;
  auto m = mapFile(dataPath, &size);
  if (byteSkip < 0) {
    if (size < dataBytes) {
      throwBadInput(dataPath, "file size", "at least " + std::to_string(dataBytes) + " bytes",
                    std::to_string(size));
    }
    offset = size - dataBytes;
  } else {
    offset += uint64_t(byteSkip);
  }
  if (offset + dataBytes > size) {
    throwBadInput(dataPath, "file size",
                  std::to_string(offset) + " + " + std::to_string(dataBytes) + " bytes (" +
                      typeText + " " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                      std::to_string(dims.z) + ")",
                  std::to_string(size) + " bytes");
  }
  return wrapMapped(path, m, offset, dims, *type,
                    {float(spacing[0]), float(spacing[1]), float(spacing[2])},
                    {float(origin[0]), float(origin[1]), float(origin[2])});
}

namespace {

// The .nii mapped where it lies; allowFlips: also a file the loader flips (niftiInPlace).
FlippedView mapNifti(const std::string& path, bool allowFlips) {
#ifdef VOLCAST_WITH_NIFTI
  const io::InPlaceVoxels in = io::niftiInPlace(path, allowFlips);
  uint64_t size = 0;
  auto m = mapFile(path, &size);
  const uint64_t dataBytes = uint64_t(in.dims.count()) * voxelSize(in.type);
  if (in.offset + dataBytes > size) {
    throwBadInput(path, "file size",
                  std::to_string(in.offset) + " + " + std::to_string(dataBytes) + " bytes (" +
                      std::string(toString(in.type)) + " " + std::to_string(in.dims.x) + "x" +
                      std::to_string(in.dims.y) + "x" + std::to_string(in.dims.z) + ")",
                  std::to_string(size) + " bytes");
  }
  Volume v = wrapMapped(path, m, in.offset, in.dims, in.type, in.spacing, in.origin);
  v.direction = in.direction;
  return FlippedView{std::move(v), in.flip};
#else
  (void)allowFlips;
  throwBadInput(path, "format", "a build with NIfTI (libnifti2-dev) to map it", "NIfTI");
#endif
}

}  // namespace

FlippedView mapNiftiFlipped(const std::string& path) {
  return mapNifti(path, true);
}

Volume mapNiftiVolume(const std::string& path) {
  return std::move(mapNifti(path, false).voxels);
}

Volume mapVolumeFile(const std::string& path, const std::optional<RawParams>& raw) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".nrrd" || ext == ".nhdr") return mapNrrdVolume(path);
  if (ext == ".nii" && !raw) return mapNiftiVolume(path);
  if (!raw) {
    throwBadInput(path, "format",
                  "a .nrrd/.nhdr or .nii file, or raw parameters (--dims, --type) to map it", ext);
  }
  return mapRawVolume(path, *raw);
}

}  // namespace volcast
