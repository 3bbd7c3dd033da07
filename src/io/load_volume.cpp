// Format dispatch: by --format, else by extension, else by magic bytes.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <new>
#include <utility>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/time_steps.h"
#include "volcast/error.h"
#include "volcast/input_file.h"
#include "volcast/io.h"

namespace volcast {

namespace {

namespace fs = std::filesystem;

#ifdef VOLCAST_WITH_NIFTI
constexpr bool kHaveNifti = true;
#else
constexpr bool kHaveNifti = false;
#endif
#ifdef VOLCAST_WITH_DICOM
constexpr bool kHaveDicom = true;
#else
constexpr bool kHaveDicom = false;
#endif
#ifdef VOLCAST_WITH_TIFF
constexpr bool kHaveTiff = true;
#else
constexpr bool kHaveTiff = false;
#endif
#ifdef VOLCAST_WITH_VDB
constexpr bool kHaveVdb = true;
#else
constexpr bool kHaveVdb = false;
#endif

// --format aliases to the canonical names.
std::string canonicalFormat(const std::string& f) {
  const std::string s = io::toLower(f);
  if (s == "nrrd" || s == "nhdr") return "nrrd";
  if (s == "metaimage" || s == "mhd" || s == "mha" || s == "meta") return "metaimage";
  if (s == "nifti" || s == "nii" || s == "nifti1" || s == "nifti2" || s == "analyze")
    return "nifti";
  if (s == "mgh" || s == "mgz" || s == "freesurfer") return "mgh";
  if (s == "dicom" || s == "dcm") return "dicom";
  if (s == "vtk" || s == "vtk-legacy") return "vtk";
  if (s == "vti" || s == "vtk-xml") return "vti";
  if (s == "slc" || s == "volvis") return "slc";
  if (s == "tiff" || s == "tif") return "tiff";
  if (s == "vdb" || s == "openvdb") return "vdb";
  if (s == "vtkjs" || s == "vtk.js" || s == "httpdataset") return "vtkjs";
  if (s == "raw" || s == "bin") return "raw";
  if (s == "zip") return "dicom";
  return "";
}

std::string lowerName(const std::string& path) {
  return io::toLower(fs::path(path).filename().string());
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string formatByExtension(const std::string& path) {
  const std::string n = lowerName(path);
  struct Ext {
    const char* suffix;
    const char* format;
  };
  static const Ext kExts[] = {
      {".nrrd", "nrrd"}, {".nhdr", "nrrd"},    {".mhd", "metaimage"}, {".mha", "metaimage"},
      {".nii", "nifti"}, {".nii.gz", "nifti"}, {".hdr", "nifti"},     {".img", "nifti"},
      {".mgh", "mgh"},   {".mgz", "mgh"},      {".mgh.gz", "mgh"},    {".dcm", "dicom"},
      {".zip", "dicom"}, {".vtk", "vtk"},      {".vti", "vti"},       {".slc", "slc"},
      {".tif", "tiff"},  {".tiff", "tiff"},    {".vdb", "vdb"},       {".raw", "raw"},
      {".bin", "raw"},   {".json", "vtkjs"},
  };
  for (const Ext& e : kExts)
    if (endsWith(n, e.suffix)) return e.format;
  return "";
}

bool isNiftiHeader(const unsigned char* p, std::size_t n) {
  if (n < 348) return false;
  int32_t size = 0;
  std::memcpy(&size, p, 4);
  const int32_t swapped = int32_t(__builtin_bswap32(uint32_t(size)));
  if ((size == 348 || swapped == 348) &&
      (std::memcmp(p + 344, "n+1", 4) == 0 || std::memcmp(p + 344, "ni1", 4) == 0))
    return true;
  if ((size == 540 || swapped == 540) && n >= 540 &&
      (std::memcmp(p + 4, "n+2", 3) == 0 || std::memcmp(p + 4, "ni2", 3) == 0))
    return true;
  return false;
}

std::string formatByMagic(std::span<const std::byte> bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size();
  const std::string_view head(reinterpret_cast<const char*>(p), std::min<std::size_t>(n, 256));
  if (io::startsWith(head, "NRRD000")) return "nrrd";
  if (io::startsWith(head, "# vtk DataFile")) return "vtk";
  if (head.find("<VTKFile") != std::string_view::npos) return "vti";
  if (io::startsWith(head, "ObjectType") || io::startsWith(head, "NDims")) return "metaimage";
  if (n >= 132 && std::memcmp(p + 128, "DICM", 4) == 0) return "dicom";
  if (n >= 4 && std::memcmp(p, "PK\x03\x04", 4) == 0) return "dicom";  // a zip of a series
  if (n >= 4 && (std::memcmp(p, "II*\0", 4) == 0 || std::memcmp(p, "MM\0*", 4) == 0)) return "tiff";
  if (n >= 8 && std::memcmp(p, " BDV", 4) == 0) return "vdb";  // 0x56444220 little-endian
  if (io::startsWith(head, "11111")) return "slc";
  if (isNiftiHeader(p, n)) return "nifti";
  if (n >= 2 && p[0] == 0x1f && p[1] == 0x8b) {
    // Peek into the gzip stream: NIfTI or MGH.
    try {
      io::InflateReader r(bytes, "", "");
      unsigned char buf[540];
      const std::size_t got = r.read(reinterpret_cast<std::byte*>(buf), sizeof buf);
      if (isNiftiHeader(buf, got)) return "nifti";
      if (got >= 28 && buf[0] == 0 && buf[1] == 0 && buf[2] == 0 && buf[3] == 1) return "mgh";
    } catch (const Error&) {
    }
    return "";
  }
  if (n >= 28 && p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 1) return "mgh";
  return "";
}

[[noreturn]] void notBuiltIn(const std::string& path, const std::string& format,
                             const std::string& package) {
  throw Error(ErrorKind::Runtime, path + ": format " + format + ": volcast was built without " +
                                      package + " (install it and reconfigure)");
}

Volume readFile(const std::string& format, const std::string& path,
                const std::shared_ptr<io::MappedFile>& file, const io::LoadContext& ctx) {
  if (format == "nrrd") return io::readNrrd(file, ctx);
  if (format == "metaimage") return io::readMetaImage(file, ctx);
  if (format == "vtk") return io::readVtkLegacy(file, ctx);
  if (format == "vti") return io::readVti(file, ctx);
  if (format == "slc") return io::readSlc(file, ctx);
  if (format == "mgh") return io::readMgh(file, ctx);
  if (format == "vtkjs") return io::readVtkJs(file, ctx);
#ifdef VOLCAST_WITH_NIFTI
  if (format == "nifti") return io::readNifti(file, ctx);
#endif
#ifdef VOLCAST_WITH_VDB
  if (format == "vdb") return io::readVdb(file, ctx);
#endif
#ifdef VOLCAST_WITH_DICOM
  if (format == "dicom") {
    if (file->size() >= 4 && std::memcmp(file->bytes().data(), "PK\x03\x04", 4) == 0) {
      return io::readDicomZip(file, ctx);
    }
    if (path.empty()) return io::readDicomZip(file, ctx);  // memory input: zip only
    return io::readDicom(path, ctx);
  }
#endif
  // Formats that need a library this build was configured without (the ones above are built).
  const std::pair<const char*, const char*> kOptional[] = {{"nifti", "nifticlib (libnifti2-dev)"},
                                                           {"vdb", "OpenVDB (libopenvdb-dev)"},
                                                           {"dicom", "GDCM (libgdcm-dev)"}};
  for (const auto& [name, package] : kOptional) {
    if (format == name) notBuiltIn(path, format, package);
  }
  throwBadInput(path, "format", "a supported volume format", "'" + format + "'");
}

}  // namespace

std::string detectVolumeFormat(const std::string& path, const LoadOptions& options) {
  if (options.format && !options.format->empty()) return canonicalFormat(*options.format);
  if (fs::is_directory(path)) {
    return fs::exists(fs::path(path) / "index.json") ? "vtkjs" : "dicom";
  }
  if (options.raw) return "raw";
  std::string f = formatByExtension(path);
  if (f == "vtkjs" && lowerName(path) != "index.json") f.clear();
  if (!f.empty() && f != "raw") return f;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    try {
      const auto m = io::MappedFile::openPrefix(path, 1 << 16);
      const std::string byMagic = formatByMagic(m->bytes());
      if (!byMagic.empty()) return byMagic;
    } catch (const Error&) {
    }
  }
  return f;  // "raw" or empty
}

std::vector<FormatSupport> volumeFormats() {
  return {
      {"raw", ".raw .bin (+ --dims/--type, FILE.json, or dims in the name)", true, ""},
      {"nrrd", ".nrrd .nhdr", true, ""},
      {"metaimage", ".mhd .mha", true, ""},
      {"nifti", ".nii .nii.gz .hdr/.img", kHaveNifti, "nifticlib"},
      {"mgh", ".mgh .mgz", true, ""},
      {"dicom", "folder, one slice of a series, or .zip", kHaveDicom, "GDCM"},
      {"vtk", ".vtk (legacy STRUCTURED_POINTS)", true, ""},
      {"vti", ".vti (VTK XML ImageData)", true, ""},
      {"slc", ".slc (VolVis)", true, ""},
      {"tiff", ".tif .tiff (multi-page)", kHaveTiff, "libtiff"},
      {"vdb", ".vdb (float grid, active bbox)", kHaveVdb, "OpenVDB"},
      {"vtkjs", "folder with index.json (vtk.js HttpDataSetReader)", true, ""},
  };
}

Volume loadVolume(const std::string& path, const LoadOptions& options) {
  requireExistingPath(path, "file");  // a missing file or a symlink loop: exit 2
  std::string format = detectVolumeFormat(path, options);
  if (options.format && !options.format->empty() && format.empty()) {
    throw Error(ErrorKind::Usage,
                "--format: expected one of raw, nrrd, metaimage, nifti, mgh, "
                "dicom, vtk, vti, slc, tiff, vdb, vtkjs; found '" +
                    *options.format + "'");
  }
  io::LoadContext ctx(options, path);
  try {
    if (format == "raw") {
      if (options.raw) return io::readRawWith(ctx.open(path, "file"), *options.raw, ctx);
      return io::readRawDescribed(path, ctx);
    }
    if (fs::is_directory(path)) {
      if (format == "vtkjs") {
        const std::string index = (fs::path(path) / "index.json").string();
        io::LoadContext dirCtx(options, index);
        dirCtx.baseDir = path;
        return io::readVtkJs(dirCtx.open(index, "file"), dirCtx);
      }
      if (format == "dicom") {
#ifdef VOLCAST_WITH_DICOM
        return io::readDicom(path, ctx);
#else
        notBuiltIn(path, format, "GDCM (libgdcm-dev)");
#endif
      }
      throwBadInput(path, "file", "a volume file (folders: DICOM series or vtk.js)", "a folder");
    }
    if (format == "tiff") {
#ifdef VOLCAST_WITH_TIFF
      return io::readTiff(path, ctx);
#else
      notBuiltIn(path, format, "libtiff (libtiff-dev)");
#endif
    }
    if (auto steps = io::probeTimeSteps(path, format, ctx)) {
      // A 4-D file: one step, read alone.
      if (!options.timeStep) {
        ctx.note(std::to_string(steps->steps) +
                 " time steps: step 0 is read (volcast render --time T picks another)");
      }
      return io::readTimeStep(*steps, options.timeStep.value_or(0), ctx);
    }
    if (format.empty()) {
      throwBadInput(path, "format",
                    "a supported volume format (see `volcast info --formats`; raw needs "
                    "--dims/--type)",
                    "an unrecognised file");
    }
    return readFile(format, path, ctx.open(path, "file"), ctx);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // A library's own exception while reading is a file it could not read.
    throwBadInput(path, format, "a readable " + format + " file", e.what());
  }
}

namespace io {

std::string formatOfExtension(const std::string& path) {
  return formatByExtension(path);
}

Volume readFromMemory(const std::string& format, std::span<const std::byte> bytes,
                      const LoadOptions& options, const std::string& name) {
  LoadOptions o = options;
  o.progress = false;
  LoadContext ctx(o, name);
  ctx.allowExternalFiles = false;
  const std::string f = canonicalFormat(format);
  try {
    return readFile(f, "", MappedFile::fromBytes(bytes, name), ctx);
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throwBadInput(name, f, "a readable " + f + " file", e.what());
  }
}

}  // namespace io

}  // namespace volcast
