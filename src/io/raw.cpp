// Headerless raw volumes: dims, type, spacing and byte order come from the caller.
#include <filesystem>
#include <fstream>

#include "io/byte_order.h"
#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {

Volume loadRaw(const std::string& path, const RawParams& p) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throwBadInput(path, "file", "a readable raw volume", ec.message());
  // Check dims (and refuse absurd ones) before comparing sizes or allocating.
  Volume v = [&] {
    const long double need = (long double)p.dims.x * p.dims.y * p.dims.z * voxelSize(p.type);
    if (p.dims.x > 0 && p.dims.y > 0 && p.dims.z > 0 &&
        need + (long double)p.headerBytes != (long double)size) {
      throwBadInput(path, "file size",
                    std::to_string(p.headerBytes) + " + " + std::to_string(p.dims.x) + "x" +
                        std::to_string(p.dims.y) + "x" + std::to_string(p.dims.z) + " x " +
                        std::to_string(voxelSize(p.type)) + " bytes (" +
                        std::string(toString(p.type)) + ")",
                    std::to_string(size) + " bytes");
    }
    return Volume::allocate(p.dims, p.type, path);
  }();
  std::ifstream in(path, std::ios::binary);
  if (!in) throwBadInput(path, "file", "a readable raw volume", "cannot open");
  in.seekg(std::streamoff(p.headerBytes));
  in.read(reinterpret_cast<char*>(v.mutableData()), std::streamsize(v.byteSize()));
  if (!in) throwBadInput(path, "data", std::to_string(v.byteSize()) + " bytes", "a short read");
  if (p.endian == Endian::Big) io::swapToNative(v.mutableData(), v.voxelCount(), voxelSize(p.type));
  v.spacing = p.spacing;
  v.source = path;
  return v;
}

}  // namespace volcast
