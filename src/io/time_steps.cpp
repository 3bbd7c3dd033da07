// Reading one step of a 4-D file (time_steps.h): the probes of the three formats give the
// layout, this file checks it and reads a step's byte range part by part.
#include "io/time_steps.h"

#include <algorithm>
#include <vector>

#include "io/mapped_file.h"
#include "io/streams.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast::io {

uint64_t TimeStepLayout::stepBytes() const noexcept {
  return uint64_t(spec.geometry.dims.count()) * storedSize(spec.stored);
}

uint64_t TimeStepLayout::partBytes() const noexcept {
  return parts.empty() ? 0 : stepBytes() * uint64_t(steps) / parts.size();
}

uint64_t inputFileSize(const std::string& path, const std::string& field) {
  return InputFile(path, field).size();
}

namespace {

std::string dimsText(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

}  // namespace

void checkTimeStepLayout(const TimeStepLayout& t, const std::string& header) {
  const Dims& d = t.spec.geometry.dims;
  const int64_t dims[4] = {d.x, d.y, d.z, t.steps};
  checkDims(header, t.spec.dimsField, dims, 4);  // positive, below 2^31, at most 2^56 voxels
  const uint64_t voxels = uint64_t(d.count()) * uint64_t(t.steps);
  if (t.parts.empty() || voxels % t.parts.size() != 0) {
    throwBadInput(header, "data file",
                  "a number of files dividing the " + std::to_string(voxels) + " voxels",
                  std::to_string(t.parts.size()) + " files");
  }
  const std::string what = std::to_string(t.steps) + " steps of " + dimsText(d) + " " +
                           std::string(storedName(t.spec.stored));
  long double available = 0;
  for (const auto& part : t.parts) {
    const uint64_t size = inputFileSize(part.path, "data file");
    const uint64_t have = part.offset <= size ? size - part.offset : 0;
    if (!t.deflated && have < t.partBytes()) {
      throwBadInput(part.path, "data",
                    std::to_string(t.partBytes()) + " bytes of voxels (" + what + ")",
                    std::to_string(have) + " bytes (truncated or a header lying about size)");
    }
    available += (long double)have;
  }
  const long double need = (long double)t.stepBytes() * (long double)t.steps;
  checkPlausibleSize(header, t.spec.dimsField, need, available, t.deflated ? kMaxDeflateRatio : 1.0,
                     t.deflated ? "gzip data" : "raw data");
}

std::optional<TimeStepLayout> probeTimeSteps(const std::string& path, const std::string& format,
                                             const LoadContext& ctx) {
  const bool nifti = format == "nifti";
#ifndef VOLCAST_WITH_NIFTI
  if (nifti) return std::nullopt;  // the reader says it is not built in
#endif
  if (!nifti && format != "nrrd" && format != "metaimage") return std::nullopt;
  const auto prefix = MappedFile::openPrefix(path, kMaxHeaderBytes);
  const uint64_t size = inputFileSize(path, "file");
  if (format == "nrrd") return probeNrrdSteps(prefix->bytes(), size, ctx);
  if (format == "metaimage") return probeMetaImageSteps(prefix->bytes(), size, ctx);
#ifdef VOLCAST_WITH_NIFTI
  return probeNiftiSteps(prefix->bytes(), size, ctx);
#else
  return std::nullopt;
#endif
}

namespace {

// Raw bytes [lo, lo + n) of a part, in bounded chunks.
void pumpRaw(const TimeStepLayout::Part& part, uint64_t lo, uint64_t n, VoxelWriter& writer,
             ProgressBar& progress, uint64_t& done) {
  const InputFile in(part.path, "data file");
  constexpr uint64_t kChunk = uint64_t(4) << 20;
  std::vector<std::byte> buf(std::size_t(std::min(n, kChunk)));
  for (uint64_t at = 0; at < n;) {
    const uint64_t take = std::min(n - at, kChunk);
    in.readExactly(buf.data(), take, part.offset + lo + at);
    writer.push({buf.data(), std::size_t(take)});
    at += take;
    done += take;
    progress.update(done);
  }
}

// Decoded bytes [lo, lo + n) of a deflated part: inflated from its start (the compressed file
// is read whole, within the memory ceiling).
void pumpDeflated(const TimeStepLayout& t, const TimeStepLayout::Part& part, uint64_t lo,
                  uint64_t n, VoxelWriter& writer, const LoadContext& ctx) {
  const auto file = ctx.open(part.path, "data file");
  const auto bytes = file->bytes();
  InflateReader reader(bytes.subspan(std::min<std::size_t>(part.offset, bytes.size())), part.path,
                       "gzip data");
  reader.skip(t.skipDecoded + lo, part.path, "gzip data");
  pumpVoxels(reader, writer, n, part.path, "gzip data");
}

}  // namespace

Volume readTimeStep(const TimeStepLayout& t, int64_t step, const LoadContext& ctx) {
  if (step < 0 || step >= t.steps) {
    throwBadInput(ctx.path, "time step", "0 to " + std::to_string(t.steps - 1),
                  std::to_string(step));
  }
  VolumeSpec spec = t.spec;
  spec.maxDecodedBytes = (long double)t.stepBytes();  // the series was checked by the probe
  spec.dataWhat = t.deflated ? "gzip data" : "raw data";
  VolumeBuilder builder(spec, ctx);
  const uint64_t stepBytes = t.stepBytes(), partBytes = t.partBytes();
  const uint64_t begin = uint64_t(step) * stepBytes, end = begin + stepBytes;
  ProgressBar progress = ctx.progress(stepBytes);
  uint64_t done = 0;
  for (std::size_t i = std::size_t(begin / partBytes); i < t.parts.size() && i * partBytes < end;
       ++i) {
    const uint64_t partBegin = i * partBytes;
    const uint64_t lo = std::max(begin, partBegin) - partBegin;
    const uint64_t hi = std::min(end, partBegin + partBytes) - partBegin;
    if (t.deflated) {
      pumpDeflated(t, t.parts[i], lo, hi - lo, builder.writer(), ctx);
      done += hi - lo;
      progress.update(done);
    } else {
      pumpRaw(t.parts[i], lo, hi - lo, builder.writer(), progress, done);
    }
  }
  return builder.finish();
}

}  // namespace volcast::io
