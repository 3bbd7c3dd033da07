// Multi-page TIFF stacks through libtiff: one grey-scale page per slice (8-64 bit integer or
// float, strips or tiles, any compression libtiff decodes). Spacing from an ImageJ description
// (spacing=) and the resolution tags; libtiff's messages are captured into our errors.
#include <tiffio.h>

#include <cmath>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <vector>

#include "io/readers.h"
#include "io/streams.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast::io {

namespace {

thread_local std::string tiffMessage;

void captureError(const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  tiffMessage = std::string(module ? module : "libtiff") + ": " + buf;
}
void ignoreWarning(const char*, const char*, va_list) {}

struct TiffCloser {
  void operator()(TIFF* t) const {
    if (t) TIFFClose(t);
  }
};

struct Page {
  uint32_t width = 0, height = 0;
  uint16_t bits = 0, format = SAMPLEFORMAT_UINT, samples = 1, planar = PLANARCONFIG_CONTIG;
  uint16_t compression = COMPRESSION_NONE;
  bool tiled = false;
};

Page pageOf(TIFF* t) {
  Page p;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &p.width);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &p.height);
  TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &p.bits);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &p.format);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &p.samples);
  TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &p.planar);
  TIFFGetFieldDefaulted(t, TIFFTAG_COMPRESSION, &p.compression);
  p.tiled = TIFFIsTiled(t);
  return p;
}

std::optional<StoredType> tiffType(const Page& p) {
  const bool sgn = p.format == SAMPLEFORMAT_INT, flt = p.format == SAMPLEFORMAT_IEEEFP;
  if (p.format != SAMPLEFORMAT_UINT && !sgn && !flt) return std::nullopt;
  switch (p.bits) {
    case 8:
      return flt ? std::nullopt : std::optional(sgn ? StoredType::I8 : StoredType::U8);
    case 16:
      return flt ? std::nullopt : std::optional(sgn ? StoredType::I16 : StoredType::U16);
    case 32:
      return flt ? StoredType::F32 : (sgn ? StoredType::I32 : StoredType::U32);
    case 64:
      return flt ? StoredType::F64 : (sgn ? StoredType::I64 : StoredType::U64);
    default:
      return std::nullopt;
  }
}

double resolutionToMm(float res, uint16_t unit) {
  if (!(res > 0) || !std::isfinite(res)) return 1.0;
  if (unit == RESUNIT_CENTIMETER) return 10.0 / res;
  if (unit == RESUNIT_INCH) return 25.4 / res;
  return 1.0 / res;
}

}  // namespace

Volume readTiff(const std::string& path, const LoadContext& ctx) {
  static std::once_flag handlers;
  std::call_once(handlers, [] {
    TIFFSetErrorHandler(captureError);
    TIFFSetWarningHandler(ignoreWarning);
  });
  tiffMessage.clear();
  requireInputFile(path);
  // "m": read, not memory-mapped (a file truncated meanwhile is an error, not a SIGBUS).
  std::unique_ptr<TIFF, TiffCloser> t(TIFFOpen(path.c_str(), "rm"));
  if (!t)
    throwBadInput(path, "TIFF header", "a readable TIFF file",
                  tiffMessage.empty() ? "libtiff refused it" : tiffMessage);
  // Every page must be a grey-scale slice like the first.
  const Page first = pageOf(t.get());
  if (first.samples != 1) {
    throwBadInput(path, "SamplesPerPixel", "1 (grey-scale pages)", std::to_string(first.samples));
  }
  const auto type = tiffType(first);
  if (!type) {
    throwBadInput(path, "BitsPerSample/SampleFormat", "8/16/32/64-bit integer or 32/64-bit float",
                  std::to_string(first.bits) + " bits, format " + std::to_string(first.format));
  }
  int64_t pages = 0;
  do {
    const Page p = pageOf(t.get());
    if (p.width != first.width || p.height != first.height || p.bits != first.bits ||
        p.format != first.format || p.samples != first.samples) {
      throwBadInput(path, "page " + std::to_string(pages),
                    std::to_string(first.width) + "x" + std::to_string(first.height) + " " +
                        std::to_string(first.bits) + "-bit like page 0",
                    std::to_string(p.width) + "x" + std::to_string(p.height) + " " +
                        std::to_string(p.bits) + "-bit");
    }
    if (++pages > 1000000) throwBadInput(path, "pages", "at most 10^6", "more");
  } while (TIFFReadDirectory(t.get()));
  VolumeSpec spec;
  spec.geometry.dims = {int64_t(first.width), int64_t(first.height), pages};
  spec.stored = *type;
  spec.dimsField = "ImageWidth/ImageLength/pages";
  // Voxels are handed to the writer in native order (libtiff swaps), so Little is right here.
  spec.endian = Endian::Little;
  std::error_code ec;
  const long double fileBytes = (long double)std::filesystem::file_size(path, ec);
  spec.maxDecodedBytes =
      fileBytes * (first.compression == COMPRESSION_NONE ? 1.0 : kMaxDeflateRatio);
  spec.dataWhat = first.compression == COMPRESSION_NONE ? "strips" : "compressed strips";
  TIFFSetDirectory(t.get(), 0);
  float xres = 0, yres = 0;
  uint16_t unit = RESUNIT_NONE;
  char* description = nullptr;
  const bool haveRes = TIFFGetField(t.get(), TIFFTAG_XRESOLUTION, &xres) &&
                       TIFFGetField(t.get(), TIFFTAG_YRESOLUTION, &yres);
  TIFFGetFieldDefaulted(t.get(), TIFFTAG_RESOLUTIONUNIT, &unit);
  std::string desc;
  if (TIFFGetField(t.get(), TIFFTAG_IMAGEDESCRIPTION, &description) && description)
    desc = description;
  const bool imagej = desc.find("ImageJ=") != std::string::npos;
  spec.geometry.spacingField = "XResolution/YResolution (spacing=)";
  if (haveRes && (imagej || unit != RESUNIT_NONE)) {
    spec.geometry.spacing[0] = imagej ? 1.0 / xres : resolutionToMm(xres, unit);
    spec.geometry.spacing[1] = imagej ? 1.0 / yres : resolutionToMm(yres, unit);
    if (!std::isfinite(spec.geometry.spacing[0])) spec.geometry.spacing[0] = 1;
    if (!std::isfinite(spec.geometry.spacing[1])) spec.geometry.spacing[1] = 1;
  }
  if (const auto at = desc.find("spacing="); imagej && at != std::string::npos) {
    const auto end = desc.find_first_of("\n\r ", at);
    if (const auto z =
            parseDouble(desc.substr(at + 8, end == std::string::npos ? end : end - at - 8));
        z && *z > 0 && std::isfinite(*z)) {
      spec.geometry.spacing[2] = *z;
    }
  }
  VolumeBuilder b(spec, ctx);
  const std::size_t vs = storedSize(*type);
  const std::size_t rowBytes = std::size_t(first.width) * vs;
  std::vector<std::byte> slice(rowBytes * first.height);
  Progress progress = ctx.progress(uint64_t(pages));
  for (int64_t z = 0; z < pages; ++z) {
    if (!TIFFSetDirectory(t.get(), tdir_t(z))) {
      throwBadInput(path, "page " + std::to_string(z), "a readable page", tiffMessage);
    }
    if (TIFFIsTiled(t.get())) {
      uint32_t tw = 0, th = 0;
      TIFFGetField(t.get(), TIFFTAG_TILEWIDTH, &tw);
      TIFFGetField(t.get(), TIFFTAG_TILELENGTH, &th);
      if (tw == 0 || th == 0 || tw > 65536 || th > 65536) {
        throwBadInput(path, "TileWidth/TileLength", "1..65536",
                      std::to_string(tw) + "x" + std::to_string(th));
      }
      std::vector<std::byte> tile(std::size_t(TIFFTileSize(t.get())));
      if (tile.size() < std::size_t(tw) * th * vs) {
        throwBadInput(path, "tile size", std::to_string(std::size_t(tw) * th * vs) + " bytes",
                      std::to_string(tile.size()));
      }
      for (uint32_t y0 = 0; y0 < first.height; y0 += th) {
        for (uint32_t x0 = 0; x0 < first.width; x0 += tw) {
          if (TIFFReadTile(t.get(), tile.data(), x0, y0, 0, 0) < 0) {
            throwBadInput(path, "page " + std::to_string(z) + " tile", "decodable tiles",
                          tiffMessage);
          }
          const uint32_t w = std::min(tw, first.width - x0), hh = std::min(th, first.height - y0);
          for (uint32_t y = 0; y < hh; ++y)
            std::memcpy(slice.data() + (std::size_t(y0 + y) * first.width + x0) * vs,
                        tile.data() + std::size_t(y) * tw * vs, std::size_t(w) * vs);
        }
      }
    } else {
      if (std::size_t(TIFFScanlineSize(t.get())) < rowBytes) {
        throwBadInput(path, "page " + std::to_string(z) + " scanline",
                      std::to_string(rowBytes) + " bytes",
                      std::to_string(TIFFScanlineSize(t.get())));
      }
      std::vector<std::byte> line(std::size_t(TIFFScanlineSize(t.get())));
      for (uint32_t y = 0; y < first.height; ++y) {
        if (TIFFReadScanline(t.get(), line.data(), y, 0) < 0) {
          throwBadInput(path, "page " + std::to_string(z) + " row " + std::to_string(y),
                        "decodable strips", tiffMessage.empty() ? "a read error" : tiffMessage);
        }
        std::memcpy(slice.data() + std::size_t(y) * rowBytes, line.data(), rowBytes);
      }
    }
    b.writer().push(slice);
    progress.update(uint64_t(z + 1));
  }
  return b.finish();
}

}  // namespace volcast::io
