// Read-only memory-mapped raw and NRRD volumes (include/volcast/mapped_volume.h).
#include "volcast/mapped_volume.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "io/mapping_guard.h"
#include "io/placement.h"
#include "io/readers.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast {

namespace {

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

namespace {

// The voxels niftiInPlace or nrrdInPlace found, mapped where they lie.
OrientedView mapInPlace(const io::InPlaceVoxels& in) {
  uint64_t size = 0;
  auto m = mapFile(in.dataPath, &size);
  const Dims& d = in.stored;
  const uint64_t dataBytes = uint64_t(d.count()) * voxelSize(in.type);
  if (in.offset > size || dataBytes > size - in.offset) {
    throwBadInput(in.dataPath, "file size",
                  std::to_string(in.offset) + " + " + std::to_string(dataBytes) + " bytes (" +
                      std::string(toString(in.type)) + " " + std::to_string(d.x) + "x" +
                      std::to_string(d.y) + "x" + std::to_string(d.z) + ")",
                  std::to_string(size) + " bytes");
  }
  const io::Placement& pl = in.placement;
  OrientedView view(wrapMapped(in.dataPath, m, in.offset, d, in.type, pl.spacing, pl.origin));
  view.voxels.direction = pl.direction;
  view.loadedAxis = pl.map.outAxis;
  view.flip = pl.map.flip;
  return view;
}

OrientedView mapNifti(const std::string& path, bool allowReorient) {
#ifdef VOLCAST_WITH_NIFTI
  return mapInPlace(io::niftiInPlace(path, allowReorient));
#else
  (void)allowReorient;
  throwBadInput(path, "format", "a build with NIfTI (libnifti2-dev) to map it", "NIfTI");
#endif
}

}  // namespace

Dims OrientedView::loadedDims() const noexcept {
  const Dims s = voxels.dims();
  const int64_t stored[3] = {s.x, s.y, s.z};
  int64_t loaded[3] = {1, 1, 1};
  for (int a = 0; a < 3; ++a)
    loaded[loadedAxis[size_t(a)]] = stored[a];
  return {loaded[0], loaded[1], loaded[2]};
}

Volume mapNrrdVolume(const std::string& path) {
  return std::move(mapInPlace(io::nrrdInPlace(path, false)).voxels);
}

OrientedView mapNrrdOriented(const std::string& path) {
  return mapInPlace(io::nrrdInPlace(path, true));
}

OrientedView mapNiftiOriented(const std::string& path) {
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
