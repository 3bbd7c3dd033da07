// DICOM series through GDCM (any transfer syntax GDCM decodes, JPEG 2000 lossless included):
// a folder, one file of a series (its folder's series is read), or a .zip. Slices are sorted by
// ImagePositionPatient along the slice normal; the slice spacing is the mean step of those
// positions (never SliceThickness; rounded positions are fine, with a note); Rescale
// Slope/Intercept are applied (CT in HU). A missing slice, a duplicate position, or a slice of
// another size/orientation/type is an error naming the files.
#include <gdcmAttribute.h>
#include <gdcmImage.h>
#include <gdcmImageHelper.h>
#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <tuple>
#include <vector>

#include "io/readers.h"
#include "io/stored_type.h"
#include "io/volume_builder.h"
#include "io/zip_archive.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast::io {

namespace {

namespace fs = std::filesystem;

// Where a slice's bytes come from: a file, or a member of a zip.
struct SliceSource {
  std::string path;    // file path (or the zip's)
  int zipMember = -1;  // index into the archive's members
  std::string label;   // for messages
};

struct SliceInfo {
  SliceSource source;
  unsigned rows = 0, cols = 0, frames = 1;
  unsigned bitsAllocated = 0, bitsStored = 0, samples = 1;
  bool isSigned = false;
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};
  std::array<double, 3> spacing{1, 1, 1};
  double slope = 1, intercept = 0;
  std::string series, photometric;
  bool compressed = false;
  uint64_t fileBytes = 0;
  double along = 0;  // position along the slice normal
};

// A zip member is expanded only as far as needed: its first 132 bytes must hold the DICOM
// preamble's "DICM", its header must lie in the first kZipHeaderBytes, and a whole member is
// expanded (one at a time) only when its declared size fits the slice it must hold. A zip bomb
// is refused after a few bytes, not after expanding it.
constexpr uint64_t kZipHeaderBytes = uint64_t(8) << 20;
constexpr uint64_t kZipHeaderSlack = uint64_t(16) << 20;  // a member beyond its pixels

// GDCM's warnings and errors (OpenJPEG's included) go to a buffer while a series is read, not
// to stderr: the user sees one message, ours, with GDCM's first complaint as its reason.
class GdcmMessages {
 public:
  GdcmMessages() : previous_(gdcm::Trace::GetStream()) { gdcm::Trace::SetStream(buffer_); }
  ~GdcmMessages() { gdcm::Trace::SetStream(previous_); }
  GdcmMessages(const GdcmMessages&) = delete;
  GdcmMessages& operator=(const GdcmMessages&) = delete;
  void clear() { buffer_.str(""); }
  // The first message line GDCM wrote since clear() (its "In FILE, line N" lines left out).
  std::string first() const {
    std::istringstream in(buffer_.str());
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line.rfind("Warning: In ", 0) == 0 || line.rfind("Error: In ", 0) == 0)
        continue;
      return line;
    }
    return "";
  }
  // "GDCM could not WHAT (its first complaint)".
  std::string reason(const std::string& what) const {
    const std::string f = first();
    return "GDCM could not " + what + (f.empty() ? "" : " (" + f + ")");
  }

 private:
  std::ostream& previous_;
  std::ostringstream buffer_;
};

class SeriesSource {
 public:
  explicit SeriesSource(const ZipArchive* zip) : zip_(zip) {}
  // Opens the bytes of a slice for GDCM: a file name, or an in-memory stream of the member's
  // first headerBytes (0: all of it, at most maxBytes).
  template <class R>
  void open(R& reader, const SliceSource& s, std::string& memory,
            std::unique_ptr<std::istringstream>& stream, uint64_t headerBytes,
            uint64_t maxBytes = 0) const {
    if (s.zipMember < 0) {
      requireInputFile(s.path);  // a regular file, recorded as an input
      reader.SetFileName(s.path.c_str());
      return;
    }
    const ZipMember& m = zip_->members()[std::size_t(s.zipMember)];
    memory = headerBytes > 0 ? zip_->extractPrefix(m, headerBytes) : zip_->extract(m, maxBytes);
    stream = std::make_unique<std::istringstream>(memory);
    reader.SetStream(*stream);
  }
  // Whether a member starts like a DICOM file (its preamble and "DICM"), from 132 bytes.
  bool looksLikeDicom(const SliceSource& s) const {
    if (s.zipMember < 0) return true;
    const std::string head = zip_->extractPrefix(zip_->members()[std::size_t(s.zipMember)], 132);
    return head.size() == 132 && head.compare(128, 4, "DICM") == 0;
  }

 private:
  const ZipArchive* zip_;
};

std::optional<SliceInfo> readSliceHeader(const SliceSource& src, const SeriesSource& series,
                                         uint64_t fileBytes) {
  if (!series.looksLikeDicom(src)) return std::nullopt;
  gdcm::Reader reader;
  std::string memory;
  std::unique_ptr<std::istringstream> stream;
  series.open(reader, src, memory, stream, kZipHeaderBytes);
  std::set<gdcm::Tag> skip;
  if (!reader.ReadUpToTag(gdcm::Tag(0x7fe0, 0x0010), skip)) return std::nullopt;
  const gdcm::File& file = reader.GetFile();
  const gdcm::DataSet& ds = file.GetDataSet();
  if (!ds.FindDataElement(gdcm::Tag(0x0028, 0x0010))) return std::nullopt;  // no image
  SliceInfo s;
  s.source = src;
  s.fileBytes = fileBytes;
  const std::vector<unsigned> dims = gdcm::ImageHelper::GetDimensionsValue(file);
  if (dims.size() < 2) return std::nullopt;
  s.cols = dims[0];
  s.rows = dims[1];
  s.frames = dims.size() > 2 && dims[2] > 0 ? dims[2] : 1;
  const gdcm::PixelFormat pf = gdcm::ImageHelper::GetPixelFormatValue(file);
  s.bitsAllocated = pf.GetBitsAllocated();
  s.bitsStored = pf.GetBitsStored();
  s.samples = pf.GetSamplesPerPixel();
  s.isSigned = pf.GetPixelRepresentation() == 1;
  const std::vector<double> origin = gdcm::ImageHelper::GetOriginValue(file);
  for (std::size_t i = 0; i < 3 && i < origin.size(); ++i)
    s.position[i] = origin[i];
  const std::vector<double> dir = gdcm::ImageHelper::GetDirectionCosinesValue(file);
  for (std::size_t i = 0; i < 6 && i < dir.size(); ++i)
    s.orientation[i] = dir[i];
  const std::vector<double> sp = gdcm::ImageHelper::GetSpacingValue(file);
  for (std::size_t i = 0; i < 3 && i < sp.size(); ++i)
    s.spacing[i] = sp[i];
  const std::vector<double> rescale = gdcm::ImageHelper::GetRescaleInterceptSlopeValue(file);
  if (rescale.size() >= 2) {
    s.intercept = rescale[0];
    s.slope = rescale[1];
  }
  gdcm::Attribute<0x0020, 0x000e> seriesUid;
  if (ds.FindDataElement(seriesUid.GetTag())) {
    seriesUid.SetFromDataElement(ds.GetDataElement(seriesUid.GetTag()));
    s.series = seriesUid.GetValue();
  }
  gdcm::Attribute<0x0028, 0x0004> photometric;
  if (ds.FindDataElement(photometric.GetTag())) {
    photometric.SetFromDataElement(ds.GetDataElement(photometric.GetTag()));
    s.photometric = photometric.GetValue();
    while (!s.photometric.empty() && s.photometric.back() == ' ')
      s.photometric.pop_back();
  }
  const gdcm::TransferSyntax ts = file.GetHeader().GetDataSetTransferSyntax();
  s.compressed = ts.IsEncapsulated();
  return s;
}

std::string vecText(const double* v, int n) {
  std::string s = "(";
  for (int i = 0; i < n; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%g", i ? "," : "", v[i]);
    s += buf;
  }
  return s + ")";
}

// The step between sorted slices: the mean of their position steps. Scanners that round
// ImagePositionPatient (to 0.1 mm, say) give steps that vary by a few per cent; those load with a
// note naming the largest deviation (as ITK and Slicer do). A step beyond 1.5x the median (a
// missing slice), below 0.5x (an extra or interleaved one) or zero (a duplicate) is refused,
// naming the two files.
double sliceStep(const std::vector<SliceInfo>& slices, const LoadContext& ctx) {
  std::vector<double> gaps;
  for (std::size_t i = 1; i < slices.size(); ++i)
    gaps.push_back(slices[i].along - slices[i - 1].along);
  std::vector<double> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const auto between = [&](std::size_t i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g mm", gaps[i]);
    return std::string(buf) + " between " + slices[i].source.label + " and " +
           slices[i + 1].source.label;
  };
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    if (gaps[i] < 1e-4) {
      throwBadInput(slices[i + 1].source.label, "ImagePositionPatient",
                    "a position distinct from every other slice",
                    "the same as " + slices[i].source.label + " (a duplicate slice)");
    }
    if (gaps[i] > 1.5 * median || gaps[i] < 0.5 * median) {
      throwBadInput(ctx.path, "slice spacing (ImagePositionPatient)",
                    "steps near the median " + std::to_string(median) + " mm",
                    between(i) + (gaps[i] > 1.5 * median ? " (a missing slice?)"
                                                         : " (an extra or interleaved slice?)"));
    }
  }
  const double mean = (slices.back().along - slices.front().along) / double(gaps.size());
  std::size_t worst = 0;
  for (std::size_t i = 1; i < gaps.size(); ++i)
    if (std::fabs(gaps[i] - mean) > std::fabs(gaps[worst] - mean)) worst = i;
  const double deviation = std::fabs(gaps[worst] - mean);
  if (deviation > std::max(1e-4 * mean, 1e-5)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "slice positions are not evenly spaced: using their mean step %.6g mm; the "
                  "largest deviation is %.3g mm (%.2g%%), ",
                  mean, deviation, 100.0 * deviation / mean);
    ctx.note(buf + between(worst));
  }
  return mean;
}

Volume readSeries(std::vector<SliceInfo> slices, const SeriesSource& source,
                  const LoadContext& ctx) {
  const std::string& where = ctx.path;
  if (slices.empty()) throwBadInput(where, "DICOM series", "at least one image slice", "none");
  // One series: the one of the given file, else the largest.
  std::map<std::string, std::size_t> counts;
  for (const auto& s : slices)
    ++counts[s.series];
  std::string chosen = slices[0].series;
  if (counts.size() > 1) {
    std::size_t best = 0;
    for (const auto& [uid, n] : counts) {
      if (n > best) best = n, chosen = uid;
    }
    ctx.note(std::to_string(counts.size()) + " series found; reading the largest (" +
             std::to_string(best) + " slices, SeriesInstanceUID " + chosen + ")");
    std::erase_if(slices, [&](const SliceInfo& s) { return s.series != chosen; });
  }
  // The reference slice has the most common size and pixel format, so that a message names
  // the odd one out.
  std::map<std::tuple<unsigned, unsigned, unsigned, bool>, std::size_t> shapes;
  for (const auto& s : slices)
    ++shapes[{s.rows, s.cols, s.bitsAllocated, s.isSigned}];
  std::size_t refIndex = 0, refCount = 0;
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const std::size_t n =
        shapes[{slices[i].rows, slices[i].cols, slices[i].bitsAllocated, slices[i].isSigned}];
    if (n > refCount) refCount = n, refIndex = i;
  }
  const SliceInfo ref = slices[refIndex];
  if (ref.samples != 1) {
    throwBadInput(ref.source.label, "SamplesPerPixel", "1 (grey-scale)",
                  std::to_string(ref.samples));
  }
  if (ref.bitsAllocated != 8 && ref.bitsAllocated != 16 && ref.bitsAllocated != 32) {
    throwBadInput(ref.source.label, "BitsAllocated", "8, 16 or 32",
                  std::to_string(ref.bitsAllocated));
  }
  if (ref.bitsStored == 0 || ref.bitsStored > ref.bitsAllocated) {
    throwBadInput(ref.source.label, "BitsStored", "1 to BitsAllocated",
                  std::to_string(ref.bitsStored));
  }
  const double* row = ref.orientation.data();
  const double* col = ref.orientation.data() + 3;
  const std::array<double, 3> normal{row[1] * col[2] - row[2] * col[1],
                                     row[2] * col[0] - row[0] * col[2],
                                     row[0] * col[1] - row[1] * col[0]};
  for (auto& s : slices) {
    const auto mismatch = [&](const char* field, const std::string& want,
                              const std::string& found) {
      throwBadInput(s.source.label, field, want + " (as the series' " + ref.source.label + ")",
                    found + " (a mismatched slice)");
    };
    if (s.rows != ref.rows || s.cols != ref.cols) {
      mismatch("Rows/Columns", std::to_string(ref.cols) + "x" + std::to_string(ref.rows),
               std::to_string(s.cols) + "x" + std::to_string(s.rows));
    }
    if (s.bitsAllocated != ref.bitsAllocated || s.isSigned != ref.isSigned ||
        s.samples != ref.samples) {
      mismatch(
          "pixel format",
          std::to_string(ref.bitsAllocated) + " bits " + (ref.isSigned ? "signed" : "unsigned"),
          std::to_string(s.bitsAllocated) + " bits " + (s.isSigned ? "signed" : "unsigned"));
    }
    for (int i = 0; i < 6; ++i) {
      if (std::fabs(s.orientation[i] - ref.orientation[i]) > 1e-3) {
        mismatch("ImageOrientationPatient", vecText(ref.orientation.data(), 6),
                 vecText(s.orientation.data(), 6));
      }
    }
    if (std::fabs(s.spacing[0] - ref.spacing[0]) > 1e-4 ||
        std::fabs(s.spacing[1] - ref.spacing[1]) > 1e-4) {
      mismatch("PixelSpacing", vecText(ref.spacing.data(), 2), vecText(s.spacing.data(), 2));
    }
    s.along = s.position[0] * normal[0] + s.position[1] * normal[1] + s.position[2] * normal[2];
  }
  std::sort(slices.begin(), slices.end(),
            [](const SliceInfo& a, const SliceInfo& b) { return a.along < b.along; });
  double dz = ref.spacing[2] > 0 ? ref.spacing[2] : 1.0;
  const bool multiFrame = slices.size() == 1 && ref.frames > 1;
  if (slices.size() > 1) {
    for (const auto& s : slices) {
      if (s.frames != 1) {
        throwBadInput(s.source.label, "NumberOfFrames", "1 in a series of slices",
                      std::to_string(s.frames));
      }
    }
    dz = sliceStep(slices, ctx);
  }
  bool uniformRescale = true;
  for (const auto& s : slices)
    uniformRescale = uniformRescale && s.slope == ref.slope && s.intercept == ref.intercept;

  VolumeSpec spec;
  const int bytes = int(ref.bitsAllocated / 8);
  spec.stored = bytes == 1   ? (ref.isSigned ? StoredType::I8 : StoredType::U8)
                : bytes == 2 ? (ref.isSigned ? StoredType::I16 : StoredType::U16)
                             : (ref.isSigned ? StoredType::I32 : StoredType::U32);
  if (ref.isSigned) {
    spec.storedRange = {-std::ldexp(1.0, int(ref.bitsStored) - 1),
                        std::ldexp(1.0, int(ref.bitsStored) - 1) - 1};
  } else {
    spec.storedRange = {0.0, std::ldexp(1.0, int(ref.bitsStored)) - 1};
  }
  if (uniformRescale) {
    spec.scaling = {ref.slope, ref.intercept};
  } else {
    spec.scaling = {ref.slope, ref.intercept};
    spec.forceFloat = true;  // each slice sets its own scaling below
    ctx.note("Rescale Slope/Intercept differ between slices: values stored as f32");
  }
  FileGeometry& g = spec.geometry;
  const int64_t nz = multiFrame ? int64_t(ref.frames) : int64_t(slices.size());
  g.dims = {int64_t(ref.cols), int64_t(ref.rows), nz};
  g.spacing = {ref.spacing[0], ref.spacing[1], dz};
  g.spacingField = "PixelSpacing / ImagePositionPatient steps";
  g.origin = slices[0].position;
  for (int r = 0; r < 3; ++r) {
    g.direction[r * 3 + 0] = row[r];
    g.direction[r * 3 + 1] = col[r];
    g.direction[r * 3 + 2] = normal[r];
  }
  spec.dimsField = "Rows/Columns";
  long double fileBytes = 0;
  for (const auto& s : slices)
    fileBytes += (long double)s.fileBytes;
  // Encapsulated (JPEG, JPEG 2000, RLE) slices can compress blank areas very far.
  spec.maxDecodedBytes = fileBytes * (ref.compressed ? 4096.0 : 1.0);
  spec.dataWhat = ref.compressed ? "compressed pixel data" : "pixel data";
  if (ref.photometric == "MONOCHROME1") {
    ctx.note("MONOCHROME1 (white is low): stored values are kept, not inverted");
  }
  VolumeBuilder builder(spec, ctx);
  const uint64_t sliceBytes =
      uint64_t(ref.rows) * ref.cols * uint64_t(bytes) * (multiFrame ? ref.frames : 1);
  std::vector<char> buf;
  GdcmMessages messages;
  Progress progress = ctx.progress(slices.size());
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const SliceInfo& s = slices[i];
    gdcm::ImageReader reader;
    std::string memory;
    std::unique_ptr<std::istringstream> stream;
    messages.clear();
    source.open(reader, s.source, memory, stream, 0, sliceBytes + kZipHeaderSlack);
    if (!reader.Read()) {
      throwBadInput(s.source.label, "DICOM file", "a readable image", messages.reason("read it"));
    }
    // A truncated or broken fragment of encapsulated pixels: refused before a codec sees it.
    if (const std::string f = messages.first(); f.find("Fragment") != std::string::npos) {
      throwBadInput(s.source.label, "pixel data", "complete encapsulated pixel data",
                    "a broken fragment (GDCM: " + f + ")");
    }
    const gdcm::Image& image = reader.GetImage();
    if (image.GetBufferLength() != sliceBytes) {
      throwBadInput(s.source.label, "pixel data", std::to_string(sliceBytes) + " bytes",
                    std::to_string(image.GetBufferLength()));
    }
    buf.resize(std::size_t(sliceBytes));
    if (!image.GetBuffer(buf.data())) {
      throwBadInput(s.source.label, "pixel data",
                    "decodable pixels (transfer syntax " +
                        std::string(gdcm::TransferSyntax::GetTSString(image.GetTransferSyntax())) +
                        ")",
                    messages.reason("decode them"));
    }
    // Only BitsStored bits are the value (the rest may hold overlays): mask, sign-extend.
    if (ref.bitsStored < ref.bitsAllocated && bytes == 2) {
      auto* p = reinterpret_cast<uint16_t*>(buf.data());
      const unsigned bs = ref.bitsStored;
      const uint16_t mask = uint16_t((1u << bs) - 1);
      for (std::size_t k = 0; k < buf.size() / 2; ++k) {
        uint16_t v = p[k] & mask;
        if (ref.isSigned && (v >> (bs - 1)) & 1) v = uint16_t(v | ~mask);
        p[k] = v;
      }
    }
    if (!uniformRescale) builder.writer().setScaling({s.slope, s.intercept});
    builder.writer().push(std::as_bytes(std::span<const char>(buf)));
    progress.update(i + 1);
  }
  return builder.finish();
}

bool looksLikeCandidate(const fs::directory_entry& e) {
  const std::string n = e.path().filename().string();
  if (n.empty() || n[0] == '.') return false;
  std::string ext = e.path().extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  static const char* kNot[] = {".txt", ".csv", ".json", ".md", ".zip",
                               ".xml", ".png", ".jpg",  ".pdf"};
  for (const char* x : kNot)
    if (ext == x) return false;
  return true;
}

}  // namespace

Volume readDicom(const std::string& path, const LoadContext& ctx) {
  const GdcmMessages messages;  // headers of files that are not DICOM: skipped quietly
  fs::path dir = path;
  std::string onlySeries;
  const SeriesSource source(nullptr);
  std::vector<SliceInfo> slices;
  if (!fs::is_directory(path)) {
    // One file: read the series it belongs to from its folder.
    SliceSource self{path, -1, path};
    const auto info = readSliceHeader(self, source, fs::file_size(path));
    if (!info)
      throwBadInput(path, "DICOM file", "a readable DICOM image", messages.reason("read it"));
    onlySeries = info->series;
    dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && looksLikeCandidate(e)) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    SliceSource s{f.string(), -1, f.string()};
    auto info = readSliceHeader(s, source, fs::file_size(f));
    if (!info) continue;  // not DICOM (or no image): skip
    if (!onlySeries.empty() && info->series != onlySeries) continue;
    slices.push_back(std::move(*info));
  }
  if (slices.empty() && onlySeries.empty()) {
    // A folder holding just a zip of the series (vtk-data's DICOM_Stack ships that way).
    std::vector<fs::path> zips;
    for (const auto& e : fs::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (e.is_regular_file() && ext == ".zip") zips.push_back(e.path());
    }
    if (zips.size() == 1) {
      LoadContext zipCtx(ctx.options, zips[0].string());
      zipCtx.maxBytes = ctx.maxBytes;
      return readDicomZip(zipCtx.open(zips[0].string(), "file"), zipCtx);
    }
  }
  if (slices.empty()) {
    throwBadInput(path, "DICOM series", "DICOM image files in " + dir.string(), "none");
  }
  return readSeries(std::move(slices), source, ctx);
}

Volume readDicomZip(const std::shared_ptr<MappedFile>& zipFile, const LoadContext& ctx) {
  const GdcmMessages messages;
  const ZipArchive zip(zipFile->bytes(), ctx.path);
  const SeriesSource source(&zip);
  std::vector<SliceInfo> slices;
  const auto& members = zip.members();
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (members[i].isDirectory() || members[i].size < 132) continue;
    SliceSource s{ctx.path, int(i), ctx.path + ":" + members[i].name};
    auto info = readSliceHeader(s, source, members[i].size);
    if (info) slices.push_back(std::move(*info));
  }
  if (slices.empty()) throwBadInput(ctx.path, "zip", "DICOM image members", "none");
  return readSeries(std::move(slices), source, ctx);
}

}  // namespace volcast::io
