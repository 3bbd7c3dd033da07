// NRRD output: `volcast convert` normalises any input to raw or gzip NRRD (attached .nrrd, or a
// .nhdr header with a detached data file), streaming the voxels with no extra copy.
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

const char* nrrdTypeName(VoxelType t) {
  switch (t) {
    case VoxelType::U8:
      return "uint8";
    case VoxelType::U16:
      return "uint16";
    case VoxelType::I16:
      return "int16";
    case VoxelType::F32:
      return "float";
  }
  return "uint8";
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string header(const Volume& v, NrrdEncoding enc, const std::string& dataFile) {
  const Dims d = v.dims();
  std::string h = "NRRD0004\n# written by volcast\n";
  h += std::string("type: ") + nrrdTypeName(v.type()) + "\n";
  h += "dimension: 3\nspace: left-posterior-superior\n";
  h += "sizes: " + std::to_string(d.x) + " " + std::to_string(d.y) + " " + std::to_string(d.z) +
       "\n";
  h += "space directions:";
  for (int a = 0; a < 3; ++a) {
    h += " (";
    for (int r = 0; r < 3; ++r) {
      if (r) h += ',';
      h += num(double(v.direction[r * 3 + a]) * double(v.spacing[a]));
    }
    h += ")";
  }
  h += "\nkinds: domain domain domain\n";
  if (voxelSize(v.type()) > 1) h += "endian: little\n";
  h += std::string("encoding: ") + (enc == NrrdEncoding::Gzip ? "gzip" : "raw") + "\n";
  h += "space origin: (" + num(v.origin[0]) + "," + num(v.origin[1]) + "," + num(v.origin[2]) +
       ")\n";
  if (!dataFile.empty()) h += "data file: " + dataFile + "\n";
  return h + "\n";
}

void writeAll(std::FILE* f, const void* p, std::size_t n, const std::string& path) {
  if (n > 0 && std::fwrite(p, 1, n, f) != n) {
    throw Error(ErrorKind::Runtime, path + ": write failed (disk full?)");
  }
}

// Voxels are little-endian in memory on every host volcast runs on (x86-64, aarch64).
void writeVoxels(std::FILE* f, const Volume& v, NrrdEncoding enc, const std::string& path) {
  const auto* data = reinterpret_cast<const unsigned char*>(v.data());
  const uint64_t total = v.byteSize();
  if (enc == NrrdEncoding::Raw) {
    writeAll(f, data, std::size_t(total), path);
    return;
  }
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw Error(ErrorKind::Runtime, path + ": zlib could not start");
  }
  std::vector<unsigned char> out(1 << 20);
  uint64_t pos = 0;
  int flush = Z_NO_FLUSH;
  do {
    const uint64_t chunk = std::min<uint64_t>(total - pos, 1u << 26);
    z.next_in = const_cast<unsigned char*>(data + pos);
    z.avail_in = uInt(chunk);
    pos += chunk;
    flush = pos == total ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = out.data();
      z.avail_out = uInt(out.size());
      if (deflate(&z, flush) == Z_STREAM_ERROR) {
        deflateEnd(&z);
        throw Error(ErrorKind::Runtime, path + ": gzip compression failed");
      }
      try {
        writeAll(f, out.data(), out.size() - z.avail_out, path);
      } catch (...) {
        deflateEnd(&z);
        throw;
      }
    } while (z.avail_out == 0);
  } while (flush != Z_FINISH);
  deflateEnd(&z);
}

FilePtr openForWriting(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "wb"));
  if (!f) throw Error(ErrorKind::Runtime, path + ": cannot open for writing");
  return f;
}

void closeChecked(FilePtr f, const std::string& path) {
  if (std::fclose(f.release()) != 0) throw Error(ErrorKind::Runtime, path + ": write failed");
}

}  // namespace

void writeNrrd(const std::string& path, const Volume& v, NrrdEncoding enc) {
  if (v.empty()) throw Error(ErrorKind::Usage, path + ": cannot write an empty volume");
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".nhdr") {
    // Detached: the data goes next to the header, named after it.
    const std::filesystem::path p(path);
    const std::string dataName =
        p.stem().string() + (enc == NrrdEncoding::Gzip ? ".raw.gz" : ".raw");
    const std::string dataPath = (p.parent_path() / dataName).string();
    FilePtr data = openForWriting(dataPath);
    writeVoxels(data.get(), v, enc, dataPath);
    closeChecked(std::move(data), dataPath);
    FilePtr h = openForWriting(path);
    const std::string text = header(v, enc, dataName);
    writeAll(h.get(), text.data(), text.size(), path);
    closeChecked(std::move(h), path);
    return;
  }
  FilePtr f = openForWriting(path);
  const std::string text = header(v, enc, "");
  writeAll(f.get(), text.data(), text.size(), path);
  writeVoxels(f.get(), v, enc, path);
  closeChecked(std::move(f), path);
}

}  // namespace volcast
