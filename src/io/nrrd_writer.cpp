// NRRD output: `volcast convert` normalises any input to raw or gzip NRRD (attached .nrrd, or a
// .nhdr header with a detached data file), streaming the voxels with no extra copy.
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "model/enum_names.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/output_file.h"
#include "volcast/progress.h"

namespace volcast {

namespace {

constexpr EnumName<VoxelType> kNrrdTypes[] = {{VoxelType::U8, "uint8"},
                                              {VoxelType::U16, "uint16"},
                                              {VoxelType::I16, "int16"},
                                              {VoxelType::F32, "float"}};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string headerText(const Volume& v, NrrdEncoding enc, const std::string& dataFile) {
  const Dims d = v.dims();
  std::string h = "NRRD0004\n# written by volcast\n";
  h += "type: " + std::string(nameOf(kNrrdTypes, v.type(), "uint8")) + "\n";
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

// Voxels are little-endian in memory on every host volcast runs on (x86-64, aarch64).
void writeVoxels(AtomicOutput& out, const Volume& v, NrrdEncoding enc, bool showProgress) {
  const auto* data = reinterpret_cast<const unsigned char*>(v.data());
  const uint64_t total = v.byteSize();
  ProgressBar progress = ProgressBar::onStderr(
      "writing " + std::filesystem::path(out.path()).filename().string(), total, showProgress);
  if (enc == NrrdEncoding::Raw) {
    for (uint64_t pos = 0; pos < total;) {
      const uint64_t chunk = std::min<uint64_t>(total - pos, 1u << 26);
      out.write(data + pos, std::size_t(chunk));
      pos += chunk;
      progress.update(pos);
    }
    return;
  }
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw Error(ErrorKind::Runtime, out.path() + ": zlib could not start");
  }
  std::vector<unsigned char> buf(1 << 20);
  uint64_t pos = 0;
  int flush = Z_NO_FLUSH;
  do {
    progress.update(pos);
    const uint64_t chunk = std::min<uint64_t>(total - pos, 1u << 22);
    z.next_in = const_cast<unsigned char*>(data + pos);
    z.avail_in = uInt(chunk);
    pos += chunk;
    flush = pos == total ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = buf.data();
      z.avail_out = uInt(buf.size());
      if (deflate(&z, flush) == Z_STREAM_ERROR) {
        deflateEnd(&z);
        throw Error(ErrorKind::Runtime, out.path() + ": gzip compression failed");
      }
      try {
        out.write(buf.data(), buf.size() - z.avail_out);
      } catch (...) {
        deflateEnd(&z);
        throw;
      }
    } while (z.avail_out == 0);
  } while (flush != Z_FINISH);
  deflateEnd(&z);
}

// The detached data file a .nhdr header names: next to it, named after it.
std::string detachedName(const std::string& path, NrrdEncoding enc) {
  return std::filesystem::path(path).stem().string() +
         (enc == NrrdEncoding::Gzip ? ".raw.gz" : ".raw");
}

}  // namespace

std::vector<std::string> nrrdOutputFiles(const std::string& path, NrrdEncoding enc) {
  if (outputExtension(path) != ".nhdr") return {path};
  return {path, (std::filesystem::path(path).parent_path() / detachedName(path, enc)).string()};
}

void writeNrrd(const std::string& path, const Volume& v, NrrdEncoding enc, bool progress) {
  if (v.empty()) throw Error(ErrorKind::Usage, path + ": cannot write an empty volume");
  const std::vector<std::string> files = nrrdOutputFiles(path, enc);
  AtomicOutput header(files[0], "output");
  if (files.size() == 1) {
    const std::string text = headerText(v, enc, "");
    header.write(text.data(), text.size());
    writeVoxels(header, v, enc, progress);
    header.commit();
    return;
  }
  AtomicOutput data(files[1], "output data file");
  writeVoxels(data, v, enc, progress);
  const std::string text = headerText(v, enc, detachedName(path, enc));
  header.write(text.data(), text.size());
  data.commit();
  header.commit();
}

}  // namespace volcast
